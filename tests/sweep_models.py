"""A model for tests/test_sweep.py that runs in worker processes (importable by name from the tests folder).

``slow_angle`` is the Peach-Koehler estimate of the opening angle (eq. opening angle) after a pause, so that
a sweep of it can be interrupted half way; each call appends its process id to ``$SWEEP_TEST_PIDS`` (if set).
"""

import os
import time

from softridge import nonlinear_approx as na


def slow_angle(scene):
    path = os.environ.get("SWEEP_TEST_PIDS")
    if path:
        with open(path, "a") as fh:
            fh.write(f"{os.getpid()}\n")
    time.sleep(float(os.environ.get("SWEEP_TEST_DELAY", "0.05")))
    return na.opening_angle(scene)


def two_columns(scene, scale=1.0):
    """A ColumnsTask function: two named values per point (the Peach-Koehler angle and gamma_l x scale), and
    the native thread counts of the process (OpenBLAS copies loaded, via their getters); NaN for q > 0.6."""
    q = scene.gamma_l / (2 * scene.gamma_s)
    return {"angle": na.opening_angle(scene), "scaled": scene.gamma_l * scale if q <= 0.6 else float("nan"),
            "blas_threads": float(max(_blas_threads() or [0]))}


def _blas_threads():
    import ctypes

    out = []
    with open("/proc/self/maps") as fh:
        libs = {line.split()[-1] for line in fh if "openblas" in line.lower() and ".so" in line}
    for lib in libs:
        h = ctypes.CDLL(lib)
        for sym in ("scipy_openblas_get_num_threads64_", "scipy_openblas_get_num_threads", "openblas_get_num_threads",
                    "openblas_get_num_threads64_"):
            f = getattr(h, sym, None)
            if f is not None:
                out.append(f())
                break
    return out
