"""The FEM profile extrapolated to zero load, for the tests against the incremental theory (eq. solution)."""

from softridge.fem import solve


def zero_load_response(base, refinement):
    """(zeta / gamma_l at zero load, the second solve): two one-step FEM solves of ``base`` at
    gamma_l / 2 gamma_s = 0.001 and 0.002, linearly extrapolated to zero load (the response is smooth in the
    load, so the extrapolation removes its O(load) nonlinearity)."""
    ratios = []
    for eps in (0.001, 0.002):
        s = base.replace(gamma_l=2 * base.gamma_s * eps)
        res = solve(s, refinement=refinement, initial_step=1.0, max_step=1.0)
        ratios.append(res.zeta / s.gamma_l)
    return 2 * ratios[0] - ratios[1], res
