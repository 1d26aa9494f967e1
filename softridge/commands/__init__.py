"""The commands of the ``softridge`` command line, one module each (attached to the app in ``softridge.cli``).

Every command module imports only :mod:`softridge.commands._support` (shared options, scene building,
output, errors) and the library; none imports ``softridge.cli`` or another command module.  Heavy
libraries (numba, scipy, the FEM, matplotlib) are imported inside the command functions only.
"""
