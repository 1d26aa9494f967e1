"""Data files shipped with the package: fast_nonlinear.npz, the FEM table of softridge.fast_nonlinear."""
