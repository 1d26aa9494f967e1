"""The package's public surface (softridge/__init__.py) and its import cost."""

import subprocess
import sys

import softridge


def test_every_public_name_exists():
    """Everything in ``softridge.__all__`` is importable from the package root."""
    missing = [name for name in softridge.__all__ if not hasattr(softridge, name)]
    assert not missing


def test_import_is_light():
    """``import softridge`` (a fresh process) loads neither Numba, scipy, matplotlib nor the FEM."""
    code = ("import sys, softridge; heavy = [m for m in ('numba', 'scipy', 'matplotlib', 'softridge.fem') "
            "if m in sys.modules]; print(','.join(heavy))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == ""
