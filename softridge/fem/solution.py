""":func:`solve`: one FEM solution of the full nonlinear problem, its options and its result.

Axisymmetric, in the prestretched coordinates (r', z') in [0, L] x [0, h] (PHYSICS.md, "The full
nonlinear problem"): stationary points of eq. (1) with Taylor-Hood P2/P1 triangles, the solid surface
energy gamma_s per current area on the whole free surface, the ring force and the Laplace pressure
2 gamma_l sin(alpha)/rho as dead loads, base bonded, u_r = 0 on the axis and at r' = L; or the
plane-strain local model of the contact line (``softridge.fem.geometry``).  The two solid surfaces take
their own gamma0 (``Scene.gamma_sl`` under the drop, ``Scene.gamma_s`` outside) and the scene's surface law
(``Scene.shuttleworth``, ``softridge.fem.surface``); with k1 = 0 and gamma_sl = gamma_s the constant-gamma
forms are used unchanged.

The tip (contact line).  Default ``tip="sliding"``: the net horizontal surface-tension force on the tip
node (the kink force, the gamma_s terms of eq. BCTL2) is NOT applied to the material; the contact line is
free to slide horizontally over the material, so its horizontal balance BCTL2 is configurational and the
kink force is reported (``kink_force``), not applied as a point load on one material point (which is
log-divergent in the continuum).  ``tip="material"`` keeps the plain energy minimisation (the kink force
acts on the tip node); see ``benchmarks/fem_convergence.py`` (tip study) for what it does under refinement.
The ring's horizontal component -gamma_l cos(alpha) is withheld too (it is part of BCTL2).  Vertically both
models are the same: the ring force on the tip node balances the surface tensions.

The solve is nested (``FemOptions.nested``, :func:`_nested`): the load continuation runs on the coarsest
mesh level, and every finer level, up to the requested refinement, starts from the coarser level's solution
at the full load.  On the paper's scene this gives the same values as the continuation on the requested level
alone, in a fraction of the time (benchmarks/README.md, FEM section).
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from .assembly import TIP_MODELS, Assembler, fixed_dofs
from .geometry import KINEMATICS
from .estimate import transfer
from .mesh import MESHES, Mesh, build_mesh, level_options
from .post import angle_at as _angle_at
from .post import height as _height
from .post import kink_force as _kink_force
from .post import surface as _surface
from .post import tip_face_angles, vertical_force_balance
from .solver import CAUTIOUS, FemConvergenceError, NewtonOptions, _Stats, continuation, pardiso_available
from .surface import tip_surface_state
from ..surface_law import law_of

__all__ = ["solve", "FemResult", "FemOptions", "DEFAULT_REFINEMENT"]

DEFAULT_REFINEMENT = 3
COARSE_H_MIN = 3.0
"""Ratio of the smallest edges of two consecutive levels of the nested continuation: level k of a solve whose finest
level r has ``h_min`` has h_min COARSE_H_MIN^(r - k) (level 0 a further ``LEVEL0_H_MIN``); the parent mesh of the
error estimate is level r - 1.  The tip angle's discretisation error is first order in the smallest edge
(benchmarks/fem_tip_limit.py) and the finest level alone sets it, so only that level needs the small tip
elements, and one Newton solve at the full load from the coarser level's state costs about as much with them;
the coarser levels carry the continuation, and larger tip elements invert less often there (benchmarks/README.md,
"The tip angle converges in h_min; the smallest edges of the levels (session 8)")."""
LEVEL0_H_MIN = 3.0
"""Extra factor on level 0's smallest edge (one row of 4 divisions; the load continuation runs on it) where level 0
is not the error estimate's parent (refinement >= 2)."""
COARSE_RESTART = True
"""A coarser level that makes no step past the stall of the level below it in either tip treatment continues (once)
from that level's converged state at or below 0.8 times the stall (from zero without one) instead of handing the
stall on: handed on, the same state met a tip mode on every finer level and the solve fell back to a 3x larger
h_min (benchmarks/README.md, session 8)."""
_H_MIN_FALLBACK = (1e-4, 3e-4, 1e-3)
"""Default smallest edges tried, in units of l_s = gamma_s / (2 mu), times 1 / COARSE_H_MIN (the finest level's;
the next coarser level has these)."""


def _level_h_min(h_min, level, finest, small_tip=True):
    """Smallest edge of mesh level ``level`` of a nested solve whose finest level ``finest`` has ``h_min``
    (``COARSE_H_MIN``); ``small_tip=False``: the finest level with the next coarser level's."""
    if level == finest and small_tip:
        return h_min
    extra = LEVEL0_H_MIN if level == 0 and finest >= 2 else 1.0  # not on the estimate's parent (finest - 1)
    return h_min * COARSE_H_MIN ** max(finest - level, 1) * extra


FULL_LOAD_CHORD = True
"""Newton at the full load from a coarser level's state (the finer levels of the nested continuation) runs
with chord steps also for the untied tip, whose continuation runs without them (``solver.CAUTIOUS``):
measured on the paper's scene, 1-2 instead of 3-4 factorisations on the finest level, the same values
(benchmarks/README.md)."""
KRYLOV_MIN_DOFS = 8000
"""Newton at the full load from a coarser level's state on a level with at least this many free unknowns solves
each new tangent by GMRES preconditioned with the level's latest factorisation (``NewtonOptions.krylov``) and
factorises it only when GMRES does not converge: measured on the paper's scene at refinement 3, one
factorisation on each of levels 2 and 3 instead of 1-2 (0.35 s each on level 3), the same values to the Newton
tolerance.  Below, a factorisation costs about as much as the GMRES iterations that would replace it, and on the
continuation of level 0 the inexact steps change the path (stalls and tip switches move), so both keep the
factorisations (benchmarks/README.md, "FEM speed (session 6)")."""
TIED_FIRST_STEP = 0.125
"""The tied tip's continuation from the base state starts with this fraction of ``FemOptions.initial_step``
(then grows with the Newton work, ``solver.continuation``): measured on level 0 of the paper's scene, 53 / 99
factorisations at lam = 1.5 / 2 against 72 / 166 with the full initial step of 0.125 (whose first step fails
at lam = 2); the untied tip keeps the full step (1/8 of it costs 1.3-7x more at lam 0.75-1; benchmarks/README.md,
"Level-0 continuation (session 6)")."""
COARSE_CUTS = 3
"""A coarse level of the nested continuation hands over after this many consecutive step cuts (measured on
the paper's scene: 1 and 2 hand over too early at lam = 0.75 and 1, where the finest level then runs most of
the continuation, 3-8x slower; benchmarks/README.md)."""
HAND_OVER_NEAR = 0.98
"""A coarse level with the tied tip hands over at its first element inversion once past this load fraction
(gamma_l/2gamma_s = 0.9, lam = 2: level 1 from 0.985 on made 4 failed attempts and one short step, 16
factorisations, where level 2 needs one step; at every inversion instead, the early ones at lam = 1.25 and
1.75 hand over far too soon; benchmarks/README.md, "q = 0.9 at lam 2 (session 6)")."""
EARLIER_STATE = True
"""A coarse level whose start, the stalled tied level below's last converged state transferred to it, inverts
its elements (no admissible starting point) starts instead from that level's converged state before it
(gamma_l/2gamma_s = 0.9, lam = 1.625: level 0 stalls at 0.9527, level 1 goes from 0.9481 to the full load with
13 factorisations of 4.4k unknowns, where level 2 (15k) otherwise continued from 0.9527 with 11;
benchmarks/README.md, "FEM speed (session 7)")."""
OTHER_TIE_FIRST = True
"""A tied coarse level that makes no step past the stall below it (below ``HAND_OVER_NEAR``) retries with the
untied tip first: the tied attempt it would repeat is the one that just failed (gamma_l/2gamma_s = 0.9,
lam = 1.125: 6 factorisations of level 1 less, the same path from there; benchmarks/README.md)."""
DETOUR = 1.25
"""On a coarse level, an untied tip that stalls at load fraction t continues tied only to DETOUR * t, then
untied again (gamma_l/2gamma_s = 0.9, lam = 0.75: level 0 166 factorisations, 162 / 208 with 1.1 / 1.5, 289
with the tied tip run on to its own stall near 0.69; benchmarks/README.md, "q = 0.9 (session 6)")."""


@dataclass(frozen=True)
class FemOptions:
    """Discretisation and solver options of :func:`solve` (all optional keyword arguments of it).

    Attributes
    ----------
    refinement : int
        Mesh level >= 1: n = 4 * 2**refinement divisions per half-ring around the tip, ring ratio
        ~ 1 + 4/n, n/4 rows over the thickness far from the tip.
    h_min : float or None
        Smallest edge of the finest mesh (m); each coarser level of the nested continuation has ``COARSE_H_MIN``
        (3) times the next finer one's.  Default (None): gamma_s / (2 mu) / 3e4; should every tip variant
        stall there (see ``tip_tie``), the solve is repeated with 3 and then 10 times it and the result says
        so in ``notes``.  theta seen at >= 10 nm and the height do not depend on h_min
        (benchmarks/fem_convergence.py); the tip angle converges to first order in it (``FemResult.theta``).
    tip_tie : bool or None
        Sliding tip only: tie the tip node's horizontal displacement to its two surface neighbours
        (``softridge.fem.assembly``).  Default (None): start tied for lam > 1.1, untied otherwise, and,
        on a stall, switch the tie and continue from a converged state before the stall (``notes`` say so; ``FemResult.tip_tie`` is the
        treatment at the full load).  With prestretch the untied tip region can shear sideways on nm elements
        (a stall near gamma_l/2gamma_s = 0.6 at lam = 1.5), the tied one can stall elsewhere (near 0.8 at
        lam = 0.75); where both converge (lam = 1.5, gamma_l/2gamma_s = 0.3, tests/test_fem_core.py) they
        differ by < 1e-6 deg in every angle and 1.4e-8 in the height.
    far_gap : float or None
        L - rho (m); default 40 h (h the prestretched thickness).
    tip : {"sliding", "material"}
        Tip model (module docstring).
    geometry : {"axi", "plane"}
        "plane": the plane-strain local model of ``softridge.fem.geometry`` (straight contact line,
        x' in [-far_gap, far_gap], results per unit length of contact line).
    rtol : float
        Newton tolerance on the normalised residuals (solver module docstring).
    laplace_pressure : bool
        Apply the Laplace pressure (True: the physical drop).
    initial_step, min_step, max_step : float
        Continuation steps in the load fraction gamma_l / gamma_l(scene).
    max_iter : int
        Newton iterations per load step.
    error_estimate : bool
        Estimate the discretisation error (``FemResult.error``, ``angle_error``) from the parent mesh
        (``softridge.fem.estimate``): with ``nested`` the parent level is solved on the way (no extra cost
        unless it stalled), otherwise a Newton solve on the parent mesh.
    linear_solver : {"superlu", "pardiso"}
        Sparse direct solver of the Newton systems: SuperLU (scipy, default) or PARDISO (the optional
        ``pypardiso``, analysis of the fixed pattern reused; benchmarks/fem_solvers.py and benchmarks/README.md
        measure both).  "pardiso" without pypardiso installed falls back to SuperLU with a note.
    nested : bool
        Solve the levels 0, 1, ..., ``refinement`` in turn, each from the coarser one's solution (the load
        continuation runs on the cheap level-0 mesh, the finer levels need one Newton solve each at the full
        load; the level below is then the error estimate's parent, :func:`_nested`).  False: the load
        continuation on the requested level only.  Both give the same solution where it is unique.
    mesh : {"wide", "narrow"}
        Mesh family of the levels (``softridge.fem.mesh.level_options``): "wide" caps the columns of the
        structured blocks at 1.5 h instead of 1.5 row heights from level 3 on (levels 0-2 are the narrow
        meshes, which "narrow" uses on every level).  Refinement 3 with "wide", the default, meets theta(1 um)
        within 0.05 deg, the tip angle within 0.1 deg and the height within 0.05 % of refinement 4 on the
        paper's scene at lam 0.75-2 with 26-28k unknowns (benchmarks/README.md); the fast nonlinear table
        is built on the narrow refinement 2.
    max_time : float or None
        Time budget of the solve (s); beyond it :class:`FemConvergenceError` (reason "time") is raised.
        Default (None): 120 s plus 1 ms per unknown of the finest mesh (147 s at the default refinement 3,
        213 s at 4; reported in ``FemResult.timings["max_time"]``).
    """

    refinement: int = DEFAULT_REFINEMENT
    h_min: float | None = None
    far_gap: float | None = None
    tip: str = "sliding"
    tip_tie: bool | None = None
    geometry: str = "axi"
    rtol: float = 1e-9
    laplace_pressure: bool = True
    initial_step: float = 0.125
    min_step: float = 1e-4
    max_step: float = 0.5
    max_iter: int = 25
    max_time: float | None = None
    error_estimate: bool = True
    linear_solver: str = "superlu"
    nested: bool = True
    mesh: str = "wide"


@dataclass(eq=False)
class FemResult:
    """A converged FEM solution.

    Attributes
    ----------
    scene : Scene
    options : FemOptions
    mesh : Mesh
        The P2 mesh (prestretched coordinates; see ``softridge.fem.mesh.Mesh``).
    u : ndarray (n_nodes, 2)
        Displacement from the prestretched state at every P2 node, (u_r, u_z), m.
    p : ndarray (n_vertices,)
        Pressure P (Lagrange multiplier of det F = 1) at the vertices, Pa (P1).
    r, zeta : ndarray
        Free-surface nodes (vertices and mid nodes), prestretched r' (m) sorted, and u_z (m).  The tip is at
        r' = rho in both geometries (plane: r' = rho + x', x' the distance from the contact line).
    r_current, z_current : ndarray
        Their current positions (m), in the same frame (``mesh.nodes`` of the plane model are not shifted).
    theta, theta_minus, theta_plus : float
        Opening angle at the tip pi - theta_minus - theta_plus and the two face angles from the horizontal
        (rad), from the P2 tangents at the tip (scale: the smallest element, ``h_min``).  The converged tip
        angle is the limit h_min -> 0; theta approaches it to first order in h_min, and that limit is the
        Neumann angle of the tip's force balance (``softridge.fem.estimate``, "The tip angle").
    height : float
        zeta(tip) - zeta(L), m.
    kink_force : float
        gamma_s (cos theta+ - cos theta-), N/m (per unit length of contact line, +e_r); with a surface law or
        gamma_sl != gamma_s, Upsilon+ cos theta+ - Upsilon- cos theta- (the tip surface stresses).
    kink_force_total : float
        2 pi r_tip kink_force, N.
    tip_surface_force : ndarray (2,)
        Discrete surface-energy gradient at the tip node (r, z), N (the surface tensions pull the tip with
        minus this).
    tip_force_withheld : float
        Horizontal force (N, +e_r) the sliding tip does not apply to the material: the surface tensions'
        pull on the tip node plus the ring's 2 pi rho (-gamma_l cos alpha); 0 for ``tip="material"``.
        Its continuum counterpart is 2 pi rho (kink_force - gamma_l cos alpha).
    force_balance : dict
        ``reaction_z`` (base on the layer, N), ``applied_z`` (drop loads, N), ``residual_z`` =
        reaction + applied, ``scale`` = 2 pi rho gamma_l sin(alpha).
    min_angle_deg, h_min : float
        Mesh quality: smallest triangle angle (deg), smallest edge (m).
    tip_tie : bool
        Whether the sliding tip's horizontal displacement was tied to its neighbours (FemOptions.tip_tie).
    ndofs : int
        Total number of unknowns (2 per P2 node + 1 per vertex), before Dirichlet conditions.
    newton_history : list of list of float
        Per converged continuation step, the normalised residual after each Newton iteration.
    steps : list of dict
        Per converged step: ``load_fraction``, ``iterations``, ``residuals``, ``level`` (the mesh level of the
        nested continuation it ran on).
    attempts : list of dict
        Every Newton attempt including failed (cut) steps, with its ``reason``.
    notes : list of str
        Events worth knowing (e.g. the default h_min fallback, see FemOptions.h_min).
    error : dict
        Estimated discretisation errors ``theta`` (rad, tip angle), ``height`` (m), ``theta_1um`` (rad,
        :meth:`angle_at` at 1 um) from the parent mesh (``softridge.fem.estimate``); NaN when
        ``error_estimate`` is off or the parent solve failed.
    timings : dict
        Seconds: ``mesh``, ``assembly``, ``solve`` (factorisation + triangular solves), ``estimate`` (the
        parent solve when the nested continuation did not provide it), ``total``, ``max_time`` (the budget);
        counts ``n_assembly``, ``n_factor``, ``newton_iterations`` (with a fresh tangent),
        ``chord_iterations`` (reused factorisation), ``krylov_iterations`` (a fresh tangent solved by GMRES
        with an older factorisation, ``KRYLOV_MIN_DOFS``) and ``krylov_steps`` (their GMRES iterations), all
        summed over the levels; ``levels``: per level attempted, ``level``, ``ndofs``, ``from`` / ``to`` (load
        fractions), ``factorisations``, ``newton_iterations``, ``krylov_iterations``, ``time`` (s).
    tip_surface : dict
        The two solid surfaces at the tip (minus: r' < rho, wet; plus: dry): ``J_minus``, ``J_plus`` (area
        stretches from the unstretched state, lam^2 in the flat prestretched state), ``stress_minus``,
        ``stress_plus`` (surface stresses Upsilon of ``softridge.surface_law``, N/m), ``gamma0_minus``,
        ``gamma0_plus``; ``neumann_residual_z`` = gamma_l sin(alpha) - Upsilon- sin(theta-) -
        Upsilon+ sin(theta+) (N/m, the vertical Neumann balance at the tip) and ``neumann_residual_z_rel``
        (divided by gamma_l sin(alpha)); ``neumann_residual_r`` =
        -gamma_l cos(alpha) - Upsilon- cos(theta-) + Upsilon+ cos(theta+) (N/m, what the sliding tip withholds
        per unit length: the kink left after Young).
    """

    scene: object
    options: FemOptions
    mesh: Mesh
    u: np.ndarray
    p: np.ndarray
    r: np.ndarray
    zeta: np.ndarray
    r_current: np.ndarray
    z_current: np.ndarray
    theta: float
    theta_minus: float
    theta_plus: float
    height: float
    kink_force: float
    kink_force_total: float
    tip_surface_force: np.ndarray
    tip_force_withheld: float
    force_balance: dict
    min_angle_deg: float
    h_min: float
    tip_tie: bool
    ndofs: int
    newton_history: list
    steps: list
    attempts: list
    timings: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    error: dict = field(default_factory=dict)
    tip_surface: dict = field(default_factory=dict)
    _parent: object = field(default=None, repr=False)

    def _errors(self) -> dict:
        if self._parent is None:
            return {"theta": math.nan, "height": math.nan, "theta_1um": math.nan}
        from .estimate import C_TIP_BALANCE

        pm, pu = self._parent
        tm, tp = tip_face_angles(pm, pu)
        return {"theta": C_TIP_BALANCE * abs(self.tip_balance_gap()) + abs(math.pi - tm - tp - self.theta),
                "height": abs(_height(pm, pu) - self.height), "theta_1um": self.angle_error(1e-6)}

    def tip_balance_gap(self) -> float:
        """theta_N - theta (rad): the change of the tip angle that makes the surface stresses alone balance the
        applied vertical ring force (Neumann; ``softridge.fem.estimate.tip_balance_gap``).  The ring force is a
        dead load on the prestretched contact line, so per unit current length it is gamma_l sin(alpha)
        rho' / r_c (1 in the plane model)."""
        from .estimate import tip_balance_gap

        m, s, ts = self.mesh, self.scene, self.tip_surface
        r0 = m.nodes[m.tip, 0]
        to_current = 1.0 if getattr(self.options, "geometry", "axi") == "plane" else r0 / (r0 + self.u[m.tip, 0])
        return tip_balance_gap(self.theta_minus, self.theta_plus, ts["stress_minus"], ts["stress_plus"],
                               s.gamma_l * math.sin(s.contact_angle) * to_current)

    def angle_error(self, delta: float) -> float:
        """Estimated discretisation error (rad) of :meth:`angle_at` ``(delta)``: the difference to the same
        angle on the parent mesh (``softridge.fem.estimate``); NaN without an estimate."""
        if self._parent is None:
            return math.nan
        pm, pu = self._parent
        return abs(_angle_at(pm, pu, delta) - self.angle_at(delta))

    @property
    def cost(self) -> dict:
        """Wall time (s, error estimate included), unknowns, Newton and chord iterations, factorisations."""
        t = self.timings
        return {"wall_time": t.get("total", math.nan), "ndofs": self.ndofs,
                "newton_iterations": t.get("newton_iterations", 0), "chord_iterations": t.get("chord_iterations", 0),
                "factorisations": t.get("n_factor", 0), "load_steps": len(self.steps),
                "estimate_time": t.get("estimate", 0.0)}

    def angle_at(self, delta: float) -> float:
        """Opening angle (rad) seen at Euclidean distance ``delta`` (m) from the deformed tip (chords to the
        deformed surface points at that distance, one on each side, current configuration)."""
        return _angle_at(self.mesh, self.u, delta)

    def theta_profile(self, deltas) -> np.ndarray:
        """``angle_at`` over an array of observation distances (m)."""
        return np.array([self.angle_at(d) for d in np.atleast_1d(deltas)])

    def eshelby_force(self, radii=None):
        """Eshelby force f^E (eq. eshelby) by the equivalent domain integral over several domains, N/m
        (``softridge.fem.eshelby``: values, mean, spread = path-independence error)."""
        from .eshelby import result_eshelby_force

        return result_eshelby_force(self, radii)

    def tip_balances(self) -> dict:
        """Terms and residuals of BCTL2, BCTL1 and the global vertical balance (``softridge.fem.balance``)."""
        from .balance import tip_balances

        return tip_balances(self)

    def summary(self) -> dict:
        """Scalars, JSON-friendly (SI, angles in rad)."""
        return {"theta": self.theta, "theta_minus": self.theta_minus, "theta_plus": self.theta_plus,
                "height": self.height, "kink_force": self.kink_force, "kink_force_total": self.kink_force_total,
                "tip_force_withheld": self.tip_force_withheld,
                "min_angle_deg": self.min_angle_deg, "h_min": self.h_min, "tip_tie": self.tip_tie,
                "ndofs": self.ndofs,
                **{f"tip_{k}": v for k, v in self.tip_surface.items()},
                "n_steps": len(self.steps), "newton_iterations": sum(s["iterations"] for s in self.steps),
                "force_balance_residual": self.force_balance["residual_z"] / self.force_balance["scale"]
                if self.force_balance["scale"] else self.force_balance["residual_z"],
                "timings": dict(self.timings), "error": dict(self.error), "cost": self.cost}


def _options(kwargs) -> FemOptions:
    known = set(FemOptions.__dataclass_fields__)
    unknown = set(kwargs) - known
    if unknown:
        raise ValueError(f"unknown FEM option(s): {', '.join(sorted(unknown))} (known: {', '.join(sorted(known))})")
    o = FemOptions(**kwargs)
    if isinstance(o.refinement, bool) or not isinstance(o.refinement, int) or not 1 <= o.refinement <= 6:
        raise ValueError(f"refinement must be an integer in [1, 6], got {o.refinement!r}")
    if o.tip not in TIP_MODELS:
        raise ValueError(f"tip must be one of {TIP_MODELS}, got {o.tip!r}")
    if o.tip_tie and o.tip != "sliding":
        raise ValueError("tip_tie applies to tip='sliding' only")
    if o.geometry not in KINEMATICS:
        raise ValueError(f"geometry must be 'axi' or 'plane', got {o.geometry!r}")
    if o.mesh not in MESHES:
        raise ValueError(f"mesh must be one of {MESHES}, got {o.mesh!r}")
    if o.linear_solver not in ("superlu", "pardiso"):
        raise ValueError(f"linear_solver must be 'superlu' or 'pardiso', got {o.linear_solver!r}")
    if not (o.rtol > 0 and o.rtol < 1e-3):
        raise ValueError(f"rtol must be in (0, 1e-3), got {o.rtol!r}")
    for name in ("h_min", "far_gap", "max_time"):
        v = getattr(o, name)
        if v is not None and not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be finite and > 0, got {v!r}")
    if not (0 < o.min_step <= o.initial_step <= 1 and o.initial_step <= o.max_step <= 1):
        raise ValueError("steps must satisfy 0 < min_step <= initial_step <= max_step <= 1")
    return o


def _max_time(o, n_unknowns: int) -> float:
    """The time budget (s): ``max_time`` or, by default, 120 s plus 1 ms per unknown of the finest mesh
    (1.5 times the slowest converging scene of benchmarks/fem_hard_cases.py, q = 0.99, at refinement 3)."""
    return o.max_time if o.max_time is not None else 120.0 + 1e-3 * n_unknowns


def _assembler(scene, mesh, o, tie) -> Assembler:
    """The assembler of ``scene`` on ``mesh`` with the options ``o`` and the tip treatment ``tie``."""
    return Assembler(mesh, scene.shear_modulus, scene.stretch, scene.gamma_s, scene.contact_angle,
                     geometry=o.geometry, drop_radius=scene.drop_radius, tip=o.tip, tip_tie=tie,
                     laplace_pressure=o.laplace_pressure, gamma_sl=scene.gamma_sl, surface_law=law_of(scene))


def _continuation_with_tip_treatment(scene, mesh, o, nopts, f_ref, progress, notes, *, tie, x0=None, t0=0.0,
                                     coarse=False, tried=False):
    """Continuation to the full load on ``mesh`` from ``x0`` at load fraction ``t0`` (default: the base state
    at 0), the sliding tip starting with ``tie``.

    Default (tip_tie None, sliding tip): on a stall, switch the tie and continue from the last converged state
    at <= 0.8 times the stall load (same mesh, same unknowns).
    Both treatments give the same solution (angles within 1e-6 deg, FemOptions.tip_tie).  A stall that the
    switch does not move past is diagnosed as a tip mode; the :class:`FemConvergenceError` then carries
    ``tip_tie`` (the treatment of its ``state``).  ``coarse``: a coarse level of :func:`_nested`: every
    attempt gives up after ``COARSE_CUTS`` consecutive cuts; a level that starts untied switches to the tied
    tip up to ``DETOUR`` times the stall load and then back to the untied one (tests/test_fem_nested.py:
    gamma_l/2gamma_s = 0.9 at lam = 1 without the tangent predictor, where the untied tip then reaches the full
    load on level 0), or, should the untied tip make no step from there, on with the tied one;
    any other stall hands the furthest converged state of the level's attempts over to the next level (a
    small drop, rho = h/1.5 at gamma_l/2gamma_s = 0.5, whose switch back stalled earlier than the tied tip:
    tests/test_fem_small_drop.py).  ``tried``: the treatment ``tie`` has just made no step from ``x0`` (the
    same attempt on a coarse level, ``OTHER_TIE_FIRST``): go on as after its stall, with the other treatment.
    Returns (x, assembler, stats, steps).
    """
    def run(asm, **kw):
        full_load = kw.get("t0", 0.0) >= 1.0
        opts = nopts if asm.tip_tie or (full_load and FULL_LOAD_CHORD) else dataclasses.replace(nopts, **CAUTIOUS)
        if asm.tip_tie and kw.get("x0") is None:  # from the base state: a shorter first step (TIED_FIRST_STEP)
            opts = dataclasses.replace(opts, initial_step=max(opts.min_step, TIED_FIRST_STEP * opts.initial_step))
        if full_load and asm.nfree >= KRYLOV_MIN_DOFS:
            opts = dataclasses.replace(opts, krylov=True)
        return continuation(asm, scene.gamma_l, opts, f_ref=f_ref, progress=progress, stats=stats,
                            inversion_stop=HAND_OVER_NEAR if coarse and asm.tip_tie else None, **kw)

    def assembler(tie, timings=None):
        a = _assembler(scene, mesh, o, tie)
        if timings is not None:  # a switched tip treatment: the same level's timings go on
            a.timings = timings
        return a

    switch = o.tip_tie is None and o.tip == "sliding"
    asm = assembler(tie)
    stats = _Stats()
    if not switch:
        try:
            x, stats, steps = run(asm, x0=x0, t0=t0, max_cuts=COARSE_CUTS if coarse else None)
        except FemConvergenceError as exc:
            exc.tip_tie, exc.stats, exc.asm_timings = tie, stats, asm.timings
            raise
        return x, asm, stats, steps
    steps_done, stalls = [], []
    final = False
    if tried:  # as after a stall of ``tie`` at t0 (below) without a converged step
        stalls.append(t0)
        notes.append(f"{'tied' if tie else 'untied'} tip stalled at gamma_l fraction {t0:.4g}; continued "
                     f"{'untied' if tie else 'tied'} from there")
        tie = not tie
        asm = assembler(tie, asm.timings)
    t_end, detour = 1.0, None  # the tied tip's detour past an untied stall on a coarse level (DETOUR)
    furthest = None  # the attempt that reached the highest load: what a coarse level hands over
    while True:
        try:
            # a switchable attempt gives up after 3 consecutive cuts; the final one only below min_step
            x, stats, steps = run(asm, x0=x0, t0=t0, max_cuts=COARSE_CUTS if coarse or not final else None,
                                  t_end=t_end)
            if t_end >= 1.0:
                return x, asm, stats, steps_done + steps
            # the tied detour past the untied stall is done: back to the untied tip from there
            notes.append(f"tied tip continued to gamma_l fraction {t_end:.4g}; continued untied from there")
            steps_done += steps
            stalls.append(t_end)
            detour = (t_end, x)
            x0, t0, t_end = x, t_end, 1.0
            tie = not tie
            asm = assembler(tie, asm.timings)
            continue
        except FemConvergenceError as exc:
            exc.tip_tie, exc.stats, exc.asm_timings = tie, stats, asm.timings
            if furthest is None or exc.load_fraction > furthest.load_fraction:
                furthest = exc
            if exc.reason == "time":
                raise
            if detour is not None and not tie and exc.load_fraction <= detour[0] + 1e-9:
                # no untied step past the detour: the tied tip continues from its end after all
                notes.append(f"untied tip stalled at gamma_l fraction {exc.load_fraction:.4g} ({exc.reason}); "
                             f"continued tied from there")
                (t0, x0), detour, tie = detour, None, True
                stalls.pop()
                asm = assembler(tie, asm.timings)
                continue
            if coarse and ((tie and not stalls) or len(stalls) >= 2):
                # a coarse level switches from untied to tied and back, at most; then it hands its furthest
                # state over (_nested): a switch back that stalls earlier must not move the hand-over back
                raise furthest
            if final:
                exc.reason = (f"tip mode: untied and tied tip both stall at gamma_l fraction "
                              f"{exc.load_fraction:.4g} (last failure: {exc.reason})")
                raise
            final = bool(stalls) and exc.load_fraction <= stalls[-1] + 1e-9
            stalls.append(exc.load_fraction)
            steps_done += [{"load_fraction": h["load_fraction"], "iterations": len(h["residuals"]) - 1,
                            "residuals": h["residuals"], "predictor": "", "tip_tie": tie}
                           for h in exc.history[exc.history_start:] if h.get("kind") == "converged"]
            notes.append(f"{'tied' if tie else 'untied'} tip stalled at gamma_l fraction {exc.load_fraction:.4g} "
                         f"({exc.reason}); continued {'untied' if tie else 'tied'} from there")
            # restart from a converged state well before the stall (the state at the stall may already
            # carry the tip mode the other treatment cannot undo), never from the start unless nothing converged
            back = [(t, xs) for t, xs in stats.checkpoints if t <= 0.8 * exc.load_fraction]
            if back:
                t0, x0 = back[-1]
            steps_done = [s_ for s_ in steps_done if s_["load_fraction"] <= t0]
            if coarse and not tie and len(stalls) == 1:
                t_end = min(1.0, DETOUR * exc.load_fraction)
            tie = not tie
            asm = assembler(tie, asm.timings)


def _nested(scene, o, mesh_of, nopts, f_ref, progress, notes):
    """Continuation on the coarsest level first, then each finer level from the coarser level's solution.

    Levels 0, 1, ..., ``o.refinement`` (``nested``; only the last otherwise) on the meshes ``mesh_of(level,
    small_tip)`` (smallest edges ``_level_h_min``: 3x per level coarser).  Level k + 1 starts from level k's
    solution transferred to its nodes (``estimate.transfer``) and needs one Newton solve at the full load (1-4
    factorisations on the paper's scene).  A coarse level that stalls (its tip elements invert near the full
    load) hands its last converged state and load fraction on after ``COARSE_CUTS`` consecutive step cuts (an
    untied tip first switches to the tied one and back, :func:`_continuation_with_tip_treatment`), and the next
    level continues from there, its first load step the stalled level's last converged one (benchmarks/README.md,
    "Level-0 continuation (session 6)").  A level that makes no step past the coarser level's stall switches the
    tip treatment itself (``FemOptions.tip_tie``, ``OTHER_TIE_FIRST``), or, should that state invert its
    elements, starts from the coarser level's converged state before it (``EARLIER_STATE``); should it still
    make no step, it continues from the coarser level's converged state at or below 0.8 times the stall
    (``COARSE_RESTART``).  Should the finest level meet a tip mode from a coarser level's state, it goes on with
    the next coarser level's smallest edge (``small_tip=False``); should it stall there
    other than in a tip mode, it runs its own continuation from zero (the plain, unnested solve); after a tip mode
    (both tip treatments stall) :func:`solve` goes on to the next h_min.  Returns (x, assembler, totals, steps,
    levels) with ``levels`` = {level: (mesh, u, p)} of the levels solved to the full load.
    """
    first = 0 if o.nested and scene.gamma_l != 0.0 else o.refinement  # no load: the exact base state
    # up front: tied under tension (lam > 1.1), untied otherwise (the default sliding tip)
    tie0 = bool(o.tip_tie) if (o.tip_tie is not None or o.tip != "sliding") else scene.stretch > 1.1
    tie = tie0
    state = None  # (mesh, x-vector of that mesh's assembler, load fraction)
    step0 = nopts.initial_step  # first load step of the next level (the last converged step of a stalled one)
    totals = {"factor": 0, "newton": 0, "chord": 0, "krylov": 0, "krylov_steps": 0, "solve": 0.0, "assembly": 0.0,
              "n_assembly": 0, "history": [], "levels": []}
    steps_all, levels = [], {}

    def account(stats, asm_timings, level, t_from, t_to, t_wall):
        totals["levels"].append({"level": level, "ndofs": mesh.n_dofs, "from": t_from,
                                 "to": t_to, "factorisations": stats.factor_count,
                                 "newton_iterations": stats.newton_iterations,
                                 "krylov_iterations": stats.krylov_iterations, "time": t_wall})
        totals["factor"] += stats.factor_count
        totals["newton"] += stats.newton_iterations
        totals["chord"] += stats.chord_iterations
        totals["krylov"] += stats.krylov_iterations
        totals["krylov_steps"] += stats.krylov_steps
        totals["solve"] += stats.solve
        totals["assembly"] += asm_timings["assembly"]
        totals["n_assembly"] += asm_timings["n_assembly"]
        totals["history"] += stats.history

    earlier = None  # a stalled tied coarse level's converged (t, x) before the one it handed over
    back = None  # a stalled coarse level's converged (t, x) at or below 0.8 times its stall (COARSE_RESTART)

    def transferred(pmesh, px):
        n_u = 2 * pmesh.n_nodes
        x0 = transfer(pmesh, px[:n_u].reshape(-1, 2), px[n_u:], mesh)
        x0[fixed_dofs(mesh)] = 0.0
        return x0

    small_tip = True
    for level in range(first, o.refinement + 1):
        t_level = time.perf_counter()
        mesh = mesh_of(level, small_tip=small_tip)
        x0, t0, lopts = None, 0.0, nopts
        if state is not None:
            pmesh, px, t0 = state
            x0 = transferred(pmesh, px)
            if t0 < 1.0:
                lopts = dataclasses.replace(nopts, initial_step=step0)
        last, coarse, fail, tried, restarted = level == o.refinement, level < o.refinement, None, False, False
        while True:
            try:
                x, asm, stats, steps = _continuation_with_tip_treatment(scene, mesh, o, lopts, f_ref, progress,
                                                                        notes, tie=tie, x0=x0, t0=t0, coarse=coarse,
                                                                        tried=tried)
                break
            except FemConvergenceError as exc:
                account(exc.stats, exc.asm_timings, level, t0, exc.load_fraction, time.perf_counter() - t_level)
                small_tip_failed = last and small_tip and state is not None and exc.reason.startswith("tip mode")
                coarser_tip = mesh_of(level, small_tip=False) if small_tip_failed else mesh
                if coarser_tip is not mesh:
                    # the small tip elements of the finest level cannot start from the coarser level's state
                    # (it carries that level's 3x coarser tip): the finest level with the next coarser h_min
                    small_tip, mesh = False, coarser_tip
                    notes.append(f"level {level}: {exc.reason} with h_min / {COARSE_H_MIN:g}; continued from "
                                 f"gamma_l fraction {t0:.4g} with the coarser levels' h_min")
                    x0 = transferred(state[0], state[1])
                    continue
                if last and exc.reason != "time" and not exc.reason.startswith("tip mode") and x0 is not None:
                    # the coarse levels' path led the finest level into a stall: its own continuation from zero
                    # (not after a tip mode: both tip treatments stall there, from zero too, at this h_min)
                    notes.append(f"level {level} stalled at gamma_l fraction {exc.load_fraction:.4g} from the "
                                 f"coarser level's state ({exc.reason}); continued from zero on level {level}")
                    x0, t0, state, tie, lopts = None, 0.0, None, tie0, nopts
                    continue
                if exc.reason == "time" or last:
                    exc.history = totals["history"]
                    raise
                inverted = not any(h["residuals"] for h in exc.history)  # no admissible starting point at all
                if EARLIER_STATE and coarse and earlier is not None and exc.load_fraction <= t0 and inverted:
                    # the coarser level's last state inverts elements of this mesh: start from its converged
                    # state before that one
                    notes.append(f"level {level}: the state at gamma_l fraction {t0:.4g} of level {level - 1} inverts "
                                 f"its elements; continued from level {level - 1}'s at {earlier[0]:.4g}")
                    (t0, px), earlier = earlier, None
                    x0 = transferred(pmesh, px)
                    continue
                if coarse and state is not None and exc.load_fraction <= t0:
                    # no step past the coarser level's stall either: a tip mode, not the coarse mesh; this
                    # level tries the other tip treatment (cheaper here than on the finer levels), first the
                    # one it did not just try
                    coarse = False
                    tried = OTHER_TIE_FIRST and tie and t0 < HAND_OVER_NEAR
                    continue
                if (COARSE_RESTART and not last and state is not None and exc.load_fraction <= t0 < 1.0
                        and not restarted):
                    # no step past the stall below in either tip treatment: handed on, that stall would meet the
                    # same tip mode on every finer level; this level continues from the level below's converged
                    # state well before its stall (as a tip-treatment switch does), or from zero
                    restarted, earlier, coarse, tried, lopts, t_stall = True, None, True, False, nopts, t0
                    if back is not None:
                        (t0, px), state = back, (pmesh, back[1], back[0])
                        x0 = transferred(pmesh, px)
                    else:
                        x0, t0, state, tie = None, 0.0, None, tie0
                    notes.append(f"level {level}: no step past gamma_l fraction {t_stall:.4g} ({exc.reason}); "
                                 + (f"continued from level {level - 1}'s state at {t0:.4g}" if back is not None
                                    else "continued from zero"))
                    continue
                fail = exc
                break
        earlier = None
        if fail is not None:  # hand the last converged state over to the next level
            steps_all += [{"load_fraction": a["load_fraction"], "iterations": len(a["residuals"]) - 1,
                           "residuals": a["residuals"], "predictor": "", "level": level}
                          for a in fail.stats.history if a.get("kind") == "converged"]
            if fail.state is not None and fail.load_fraction > t0:
                if tie and fail.tip_tie:  # a tied coarse level hands its stall over at once, without a switch
                    before = [c for c in fail.stats.checkpoints if t0 < c[0] < fail.load_fraction]
                    earlier = before[-1] if before else None
                back = ([c for c in fail.stats.checkpoints if c[0] <= 0.8 * fail.load_fraction] or [None])[-1]
                state, tie = (mesh, fail.state, fail.load_fraction), fail.tip_tie
                done = [t for t, _ in fail.stats.checkpoints]
                if len(done) >= 2 and done[-1] > done[-2]:
                    step0 = min(nopts.initial_step, max(nopts.min_step, done[-1] - done[-2]))
            notes.append(f"level {level} stalled at gamma_l fraction {fail.load_fraction:.4g} ({fail.reason}); "
                         f"level {level + 1} continued from gamma_l fraction {state[2] if state else 0.0:.4g}")
            continue
        account(stats, asm.timings, level, t0, 1.0, time.perf_counter() - t_level)
        steps_all += [{**s_, "level": level} for s_ in steps]
        tie, back = asm.tip_tie, None
        state = (mesh, x, 1.0)
        levels[level] = (mesh, x[: asm.n_u].reshape(-1, 2).copy(), x[asm.n_u:].copy())
    return x, asm, totals, steps_all, levels


def solve(scene, *, progress=None, **options) -> FemResult:
    """Solve the full nonlinear problem (eq. 1) for ``scene`` (axisymmetric FEM).

    Parameters
    ----------
    scene : softridge.Scene
        Finite thickness required.
    progress : callable(step, n_steps, load_fraction), optional
        Called after every converged continuation step (n_steps is an estimate).
    **options
        Fields of :class:`FemOptions`.

    Returns
    -------
    FemResult

    Raises
    ------
    ValueError
        Bad scene (half-space) or options.
    FemConvergenceError
        If the continuation cannot reach the full load; carries ``history``.
    """
    o = _options(options)
    if scene.half_space:
        raise ValueError("thickness must be finite for the FEM, got inf")
    t_start = time.perf_counter()
    lam = scene.stretch
    h = scene.prestretched_thickness
    rho = scene.drop_radius
    ls = scene.elastocapillary_length
    sizes = [o.h_min] if o.h_min is not None else [f * ls / COARSE_H_MIN for f in _H_MIN_FALLBACK]
    far_gap = o.far_gap if o.far_gap is not None else 40.0 * h
    plane = o.geometry == "plane"
    m_tip = 1.0 if plane else 2.0 * math.pi * rho  # contact-line length (plane: per unit length)
    if not scene.gamma_sl > 0.0:
        raise ValueError(f"gamma_sl must be > 0 for the FEM, got {1e3 * scene.gamma_sl:.4g} mN/m (Young's gamma_sv - "
                         f"gamma_l cos(alpha))")
    meshes, t_mesh = {}, 0.0

    def mesh_of(level, h_min):
        nonlocal t_mesh
        if (level, h_min) not in meshes:
            t_m = time.perf_counter()
            meshes[(level, h_min)] = build_mesh(far_gap if plane else rho, h, (far_gap if plane else rho) + far_gap,
                                                refinement=level, h_min=h_min, **level_options(o.mesh, level))
            t_mesh += time.perf_counter() - t_m
        return meshes[(level, h_min)]

    max_time = _max_time(o, mesh_of(o.refinement, sizes[0]).n_dofs)
    notes = []
    backend = o.linear_solver
    if backend == "pardiso" and not pardiso_available():
        backend = "superlu"
        notes.append("linear_solver 'pardiso': pypardiso is not importable, SuperLU used")
    nopts = NewtonOptions(rtol=o.rtol, max_iter=o.max_iter, initial_step=o.initial_step, min_step=o.min_step,
                          max_step=o.max_step, deadline=t_start + max_time, linear_solver=backend)
    f_ref = m_tip * scene.gamma_s
    for i, h_min in enumerate(sizes):
        t_try = time.perf_counter()
        try:
            def levels_mesh(level, small_tip=True, h=h_min):
                h_level = _level_h_min(h, level, o.refinement, small_tip)
                while True:
                    try:
                        return mesh_of(level, h_level)
                    except ValueError:  # a coarse level's innermost rings must fit in a thin layer or small drop
                        if h_level <= h:
                            raise
                        h_level = max(h, h_level / COARSE_H_MIN)

            x, asm, totals, steps, levels = _nested(scene, o, levels_mesh, nopts, f_ref, progress, notes)
            break
        except FemConvergenceError as exc:
            if i == len(sizes) - 1 or exc.reason == "time":
                exc.args = (exc.args[0] + (f" [{exc.reason}; " if exc.reason else " [")
                            + f"{time.perf_counter() - t_start:.1f} s of max_time {max_time:g} s"
                            + ("; " + "; ".join(notes) if notes else "") + "]",)
                raise
            notes.append(f"h_min = {h_min / ls:.0e} l_s: continuation stalled at gamma_l fraction "
                         f"{exc.load_fraction:.4g} ({exc.reason}) after {time.perf_counter() - t_try:.1f} s; "
                         f"retried with h_min = {sizes[i + 1] / ls:.0e} l_s")
    mesh = asm.mesh
    load = scene.gamma_l
    R, _, parts = asm.evaluate(x, load, tangent=False)
    u = x[: asm.n_u].reshape(-1, 2).copy()
    p = x[asm.n_u:].copy()
    tm, tp = tip_face_angles(mesh, u)
    kf, kf_total = _kink_force(mesh, u, scene.gamma_s, tm, tp)
    law = law_of(scene)
    tip_surface = tip_surface_state(mesh, u, lam, not plane, law, asm.gamma_sl, asm.gamma_s)
    if not (law.constant and asm.gamma_sl == asm.gamma_s):  # the surface stresses of the two sides
        kf = tip_surface["stress_plus"] * math.cos(tp) - tip_surface["stress_minus"] * math.cos(tm)
        kf_total = 2.0 * math.pi * (mesh.nodes[mesh.tip, 0] + u[mesh.tip, 0]) * kf
    nz = (load * math.sin(scene.contact_angle) - tip_surface["stress_minus"] * math.sin(tm)
          - tip_surface["stress_plus"] * math.sin(tp))
    tip_surface["neumann_residual_z"] = nz
    tip_surface["neumann_residual_z_rel"] = nz / (load * math.sin(scene.contact_angle)) if load else nz
    tip_surface["neumann_residual_r"] = -load * math.cos(scene.contact_angle) + kf
    if plane:
        kf_total = kf
    reaction, applied = vertical_force_balance(mesh, parts["f_int"], load * asm.f_unit[1: asm.n_u: 2].sum())
    r, zeta, rc, zc = _surface(mesh, u)
    if plane:  # the plane model's mesh has its tip at x' = far_gap; report r' = rho + x' as the axi model does
        r, rc = r + (rho - far_gap), rc + (rho - far_gap)
    t_fine = time.perf_counter()
    parent = None
    if o.error_estimate:
        if o.refinement - 1 in levels:  # the nested continuation solved the parent level already
            parent = levels[o.refinement - 1][:2]
        else:
            parent = _parent_solve(scene, o, mesh, u, p, asm.tip_tie, rho if not plane else far_gap, h, far_gap,
                                   nopts, f_ref, notes)
    t_end = time.perf_counter()
    timings = {"mesh": t_mesh, "assembly": totals["assembly"], "solve": totals["solve"],
               "total": t_end - t_start, "n_assembly": totals["n_assembly"], "n_factor": totals["factor"],
               "newton_iterations": totals["newton"], "chord_iterations": totals["chord"],
               "krylov_iterations": totals["krylov"], "krylov_steps": totals["krylov_steps"],
               "max_time": max_time, "estimate": t_end - t_fine, "levels": totals["levels"]}
    res = FemResult(
        scene=scene, options=o, mesh=mesh, u=u, p=p, r=r, zeta=zeta, r_current=rc, z_current=zc,
        theta=math.pi - tm - tp, theta_minus=tm, theta_plus=tp, height=_height(mesh, u), kink_force=kf,
        kink_force_total=kf_total, tip_surface_force=parts["f_surf_tip"],
        tip_force_withheld=(float(-parts["f_surf_tip"][0] + load * asm.ring_r_unit) if o.tip == "sliding"
                            else 0.0),
        force_balance={"reaction_z": reaction, "applied_z": applied, "residual_z": reaction + applied,
                       "scale": m_tip * load * math.sin(scene.contact_angle)},
        min_angle_deg=mesh.min_angle_deg, h_min=mesh.h_min, tip_tie=asm.tip_tie, ndofs=asm.ndof,
        newton_history=[s["residuals"] for s in steps], steps=steps, attempts=totals["history"], timings=timings,
        notes=notes, tip_surface=tip_surface)
    res._parent = parent
    res.error = res._errors()
    return res


_PARENT_H_MIN = (1.0, 3.0, 10.0)
"""Smallest edges of the parent mesh tried, in units of that level's own in the nested continuation
(``_level_h_min``; softridge.fem.estimate)."""


def _parent_solve(scene, o, mesh, u, p, tie, tip_r, h, far_gap, nopts, f_ref, notes):
    """The solution on the parent mesh (level - 1) by Newton at full load from the transferred fine state,
    else by a continuation from zero (``softridge.fem.estimate``); first with that level's h_min in the nested
    continuation (``_level_h_min``), then, should the parent's tip elements invert, with 3x and 10x that.
    Returns (mesh, u) or None with a note saying why the estimate is unavailable."""
    from .estimate import transfer

    if not tie:
        nopts = dataclasses.replace(nopts, **CAUTIOUS)
    t0 = time.perf_counter()
    failures = []
    for factor in _PARENT_H_MIN:
        h_parent = factor * _level_h_min(mesh.h_min, o.refinement - 1, o.refinement)
        try:
            pmesh = build_mesh(tip_r, h, tip_r + far_gap, refinement=o.refinement - 1, h_min=h_parent,
                               **level_options(o.mesh, o.refinement - 1))
        except ValueError as exc:  # too large for a thin layer or a small drop
            failures.append(f"h_min x {factor:g}: {exc}")
            continue
        pasm = _assembler(scene, pmesh, o, tie)
        x0 = transfer(mesh, u, p, pmesh)
        x0[pasm.fixed] = 0.0
        for start in ("transferred state", "continuation from zero"):
            try:
                kw = {"x0": x0, "t0": 1.0} if start == "transferred state" else {}
                x, _, _ = continuation(pasm, scene.gamma_l, nopts, f_ref=f_ref, **kw)
            except FemConvergenceError as exc:
                failures.append(f"h_min x {factor:g}, {start}: {exc.reason}")
                continue
            if failures:
                notes.append(f"error estimate: parent mesh solved with h_min x {factor:g} by {start} in "
                             f"{time.perf_counter() - t0:.2f} s after: {'; '.join(failures)}")
            return pmesh, x[: pasm.n_u].reshape(-1, 2).copy()
    notes.append(f"error estimate unavailable: the parent mesh did not converge ({'; '.join(failures)})")
    return None
