"""Numba entry point of the package: ``njit`` and ``prange``, with a usable on-disk cache.

Every compiled function is ``cache=True``.  Numba writes its cache next to the source
(``__pycache__``); when the package directory is not writable (a read-only install) the cache goes to
``$NUMBA_CACHE_DIR`` if set, else to ``$XDG_CACHE_HOME/softridge/numba`` (default
``~/.cache/softridge/numba``).  If no cache directory is writable, a warning says that every process
recompiles (~15 s).
"""

from __future__ import annotations

import os
import tempfile
import warnings

import numba
from numba import njit, prange

__all__ = ["njit", "prange", "configure_cache", "user_cache_dir"]

_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))


def _writable(path: str) -> bool:
    """True if a file can be created in ``path`` (created if missing)."""
    try:
        os.makedirs(path, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError:
        return False
    return os.access(path, os.W_OK)


def user_cache_dir() -> str:
    """$XDG_CACHE_HOME/softridge/numba, default ~/.cache/softridge/numba."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "softridge", "numba")


def configure_cache(package_dir: str = _PACKAGE_DIR) -> str | None:
    """Point Numba's cache at a user directory when ``package_dir`` is not writable; return the
    directory used (None: Numba's default next to the sources)."""
    if numba.config.CACHE_DIR:
        return numba.config.CACHE_DIR
    if os.access(package_dir, os.W_OK) and _writable(os.path.join(package_dir, "__pycache__")):
        return None
    target = user_cache_dir()
    if _writable(target):
        numba.config.CACHE_DIR = target
        return target
    warnings.warn(f"softridge: neither {package_dir} nor {target} is writable, so Numba cannot cache the "
                  f"compiled kernels and every process recompiles them (~15 s); set NUMBA_CACHE_DIR to a "
                  f"writable directory", RuntimeWarning, stacklevel=2)
    return None


configure_cache()
