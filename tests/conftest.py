import mpmath
import pytest


@pytest.fixture(autouse=True)
def _restore_mpmath_precision():
    """mpmath's working precision is global: give it back after every test so tests stay independent."""
    dps = mpmath.mp.dps
    yield
    mpmath.mp.dps = dps
