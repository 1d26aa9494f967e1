"""Private quadrature of the incremental theory, eq. (solution) of the paper (public API:
:mod:`softridge.incremental`).

The integral
------------
With u = s rho, x = r'/rho, C = 2 mu g_inf rho / gamma_s (= rho / l_s at lam = 1), eta = h / rho and
G(u) = (2 mu rho / gamma_s) g(eta u, lam), eq. (solution) reads (rho J0 - 2 J1/s = -rho J2)

    zeta(r') = -(gamma_l sin(alpha) rho / gamma_s) Z(x),     Z(x) = int_0^inf J0(u x) J2(u) k(u) du,
    k(u) = 1 / (u + G(u)) = 1/u + Rh(u),     Rh(u) = -G / (u (u + G))   (no cancellation),

Two forms of the same integral, chosen by C:

* C >= C_FULL = 1 (every scene but soft ones near the Biot point): the whole kernel k is integrated.  Z
  is ~log(C)/C at the tip, and so is every term: no cancellation, whatever C (tested to C = 1e10).
* C < 1: Z = w1 + int J0(ux) J2(u) Rh(u) du, with the Weber-Schafheitlin closed form
  w1(x) = int J0(ux) J2(u)/u du = (1 - x^2)/2 (x < 1), 0 (x >= 1) (``closed_form``); Rh is then the
  small part.  (At large C this form cancels: Rh ~ -1/u up to u ~ C, and w1 + remainder ~ log(C)/C
  loses ~log10(C / log C) digits.)

Below, "the kernel" K is k or Rh accordingly.  The integral is split at U0:

* [0, U0] on the real axis (``panels``): composite Gauss-Legendre (32 points), panels graded
  geometrically from min(C, 1/(eta max(1, lam^3)), u_c)/2 near u = 0 (k's poles nearest the real axis:
  u = -C; Im u ~ pi/((1 + lam^3) eta) from the zeros of g's numerator; u_c exp(+-i pi/4), u_c =
  (1.5 C / (g_inf lam^4 eta^3))^(1/4), from u + G = 0 with the thin-layer G ~ u^-3 -- there exp(2 |Im u|)
  of J0 J2 multiplies the Gauss error of a panel that reaches too close), then of fixed length: the
  longest of PANEL_PERIODS periods of the fastest beat (frequency 1 + x_max per class of points) whose Gauss remainder bound
  meets the tolerance.  The nodes do not depend on x, so w_j J2(u_j) K(u_j) is computed once per class
  and each point costs one J0(u_j x) per node (``points``: plain 32-term panel sums, compensated across
  panels).
* [U0, inf) on the rotated line u = U0 + i t (``tail``): U0 is where g(eta u) = g_inf to rounding
  (g - g_inf ~ (eta u)^2 exp(-2 eta u min(1, lam^3))), lowered for the bulk of the points while a bound
  on the neglected g - g_inf stays below the tolerance, and >= max(U_MIN, min(2C, U_C_MAX)) (U_C_MAX =
  1e5 for Rh, U_FULL_MAX = 2e3 for k).  There K is rational, Rh = -C / (u (u + C)) or k = 1 / (u + C),
  and the integrand is Re[J0(ux) H2^(1)(u) K(u)] (x <= 1) or Re[H0^(1)(ux) J2(u) K(u)] (x > 1): both
  analytic and decaying in Im u > 0.  With Hankel's expansions the product splits into a fast part
  ~exp(-(1 + x) t) and a slow (beat) part ~exp(-|1 - x| t); each is integrated with Gauss-Legendre after
  t = L v / (1 - v), L its own decay length (the slow part's L is capped at U0).  Near the tip
  (|1 - x| U0 < SLOW_SCALE) the slow part's leading terms are removed from the integrand and added back
  in closed form, so the remainder decays like t^-4 at x = 1: -C e / (pi sqrt(x) z^3) for Rh
  (``closed_form.beat_lead``, cosine integral), -e (1/z^2 + (i beta - C)/z^3) / (pi sqrt x) for k
  (``closed_form.beat_lead_full``, sine and cosine integrals; beta from the first Hankel coefficients).
  For k with C > U0/2 the slow part has two scales (|z| ~ U0 and ~ C) and is integrated instead in
  s = log(1 + t/U0), where both poles of k / z are >= pi/4 from the real axis (``tail._log_slow``:
  unit panels, 32-point Gauss with the 16-point rule as check, a bound on the rest beyond the last
  panel).  Points with 3 < U0 x < 20 get U0 raised to 20/x so that J0(zx) is either
  Hankel's expansion or (U0 x <= 3) a short power series.  Where the slow part decays within U0
  (|1 - x| U0 >= SLOW_SCALE) it is integrated as it is, without the subtraction.
* The finite-thickness part is not rotated far: K(s) has poles in Re s > 0 near Re(h s) ~ log|h s|
  (zeros of the numerator of g), so in the real-axis mode only the half-space rational tail goes to the
  complex line.
* Thin layers (contour mode, ``thin``; U0 = x_h rho / h > U_THIN = 2e4 and T >= 150): the real axis stops
  at A = U_MIN = 30 and [A, inf) is integrated with the true kernel at complex u (``kernels.g_complex``,
  within 1.2e-14 of the appendix formula in mpmath on the strip used): each exponential part (fast, slow,
  or for A x < X_ASYM the product J0(zx) H2^(1)(z)) on the vertical leg u = A + i t, 0 <= t <= T, where it
  decays like exp(-w t).  T = T_z / eta with T_z = ``thin.pole_free_height`` = half the smallest of 0.15,
  0.7 (1.5 h/l_s)^(1/4) / lam (the thin-film poles u_c exp(i pi/4)) and 0.9 pi / (2 (1 + lam^3)) (poles on
  the imaginary axis, k being odd): no pole of k below 2 T in Re u >= 0 (argument principle on a grid of
  lam and h/l_s, tests/test_profile_thin.py).  Where w T < 45 (the slow part of points with
  |1 - x| < 45 / T, the tip itself) the slow part stays on the real axis [A, U0] (32-point panels of
  length <= min(u/2, T/6), the 16-point rule as check) and continues on U0 + i t with the half-space
  kernel (``tail.slow_tail``).  The whole kernel is integrated (G >> u up to u ~ u_c: w1 + Rh would
  cancel).  Cost independent of h: ~6 x_h / T_z slow panels, ~100-300 kernel evaluations per point.

Error estimate (per point, absolute, on Z; ``points._point``), meant as a bound:
* real axis: the Gauss-Legendre remainder bound for exp(i sigma t) at the largest panel frequency times
  the panel envelope of J2 K (``panels.real_nodes``);
* rotated tail: |I_n - I_(n/2)| of the mapped Gauss rules with n and n/2 points, the n-point value
  being used (its error is far below the n/2-point one), plus 1e-15 times the terms of the beat closed
  form;
* truncation: a bound on the neglected g - g_inf beyond U0 (``problem.Problem.trunc_bound``), with
  g - g_inf measured at x1 (where it is ~1e-12 g_inf) and bounded beyond by 2 d1 (x/x1)^2 exp(-2 m (x - x1))
  (g - g_inf is a sum of terms x^p exp(-2 m x), p <= 2; checked against the appendix formula at 80 digits,
  tests/test_profile_thin.py), not by the rounding noise of g(x) - g_inf; the tip's real axis runs to
  x_tip / eta, where that bound is 2e-7 rtol g_inf / max(1, C) (Z(1) >~ 1/C; at rtol 1e-12 ~10-50 %
  beyond x_h);
* rounding, bounded linearly: the plain panel sums (eps times the sum of the |partial sums|), products,
  J0 (5e-16 absolute) and F_j; the rounding of the node positions and of u x (random signs over
  1e3-1e6 nodes) as 10 times its root-sum-square (with |J0(y)| <= min(1, sqrt(2/(pi y))) and
  |J1(y)| <= 0.9/sqrt(y)); beyond X_ASYM the phase of J2(u_j) is formed from cos/sin of the exact panel
  mid and of hw t_k (``panels``), so the node term there scales with 1 + hw, not u (at the axis, x = 0,
  where u x vanishes, this was the floor of rtol);
* log-map slow tail (k, C > U0/2): |I_32 - I_16| per panel plus the bound on the rest;
* contour legs (thin layers): |I_n - I_(n/2)| as for the rotated tail, plus ten times the integrand at
  the cut t = T over its decay rate, plus 2e-14 of the sum of |terms| (accuracy of g at complex
  arguments); real-axis slow part: sum over panels of |I_32 - I_16| plus 1e-15 of the sum of |terms|;
* far points (x > 3 beyond the far-field start, ``problem._far_start``): the half-space asymptotic
  series with twice its next term as error; a finite layer's Z, which decays exponentially, as 0 with
  the bound of three sampled points.
Checked against the mpmath table, the gamma_s -> 0 closed form up to C = 1e10 (tests/test_profile.py)
and tighter runs on random scenes (tests/test_hard_cases.py, benchmarks/profile_error_bound.py).

Accuracy and cost: against the mpmath table (tests/data/profile_reference.json, 8 scenes, mu = 1e3-1e5
Pa) the deviations are <= 7e-11 of max|zeta|, at most 0.3 times the estimate.  2000 points at rtol 1e-9
take ~16 ms (paper scene, lam = 1) and ~17 ms (lam = 1.5) on 2 cores (benchmarks/profile_speed.py);
stiff layers cost more (U0 >= min(2C, 2e3)); thin ones (contour mode) cost about what the paper's scene costs.
Alternatives measured on the paper's scene: plain real-axis quadrature to where the s^-3 tail of Rh is
below 1e-9 needs u ~ 1e4 (thousands of oscillations per point); Sidi's mW on the J J +- Y Y splitting
needs Y0, Y1 and an extrapolation whose error is hard to bound, and its beat part at x -> 1 has
intervals of length pi/|1-x| -> inf.

Modules: ``bessel`` (J0, J1, J2, complex Hankel functions), ``closed_form`` (w1, the beat terms),
``panels`` (real-axis nodes), ``tail`` (rotated tail), ``points`` (per-point sums and tip slopes),
``thin`` (the contours of thin layers), ``problem`` (the dimensionless set-up and the driver), ``tip`` (ring / pressure / tangential parts of the
tip height and the plane-strain height), ``coupling`` (the tangential coupling chi).

Numba's cache (``cache=True``) is keyed on each function's own file: after editing ``bessel.py`` or
``softridge/kernels.py``, touch the files that call them (or delete their ``__pycache__/*.nb[ic]``).
"""
