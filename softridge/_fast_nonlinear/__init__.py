"""The table behind :mod:`softridge.fast_nonlinear`: its coordinates (``coords``), its interpolation
(``table``, pure numpy) and its build from FEM solves on the sweep machinery (``build``, imports the FEM)."""
