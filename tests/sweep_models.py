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
