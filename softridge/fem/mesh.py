"""Graded P2 triangle mesh of the prestretched layer [0, L] x [0, h], refined toward the contact line.

Construction (no mesh generator, every boundary tag set by construction, never from coordinates):

* the contact line ("tip") T = (rho, h) is a node;
* around it, nested half-squares in the L-infinity distance ("rings") of radius R_k, centred on T, each
  meeting the top surface z' = h at its two ends.  The innermost ring (scaled so that the shortest edge is ``h_min``) has 4
  divisions (a fan of 4 right-isosceles triangles around the tip); divisions double ring by ring (a
  transition strip of 3 triangles per coarse segment) up to ``n = 4 * 2**refinement``; after that all
  rings have n divisions and radii growing geometrically by q ~ 1 + 4/n (self-similar: every element has
  aspect ~ 1), the last ring having radius exactly h so that its bottom lies on the base z' = 0;
* outside the last ring, two structured blocks of vertical columns (n/4 uniform rows over the thickness)
  fill [0, rho - h] and [rho + h, L]; the column width grows geometrically away from the tip and is
  capped at ``COLUMN_CAP h * 4/n`` (1.5 row heights).  Corner quads are split by the diagonal through the corner, so no triangle
  has edges on two constrained sides.
* small drops.  rho <= h / CLIP_RATIO: the rings grow up to radius rho exactly (that ring's left side is a
  piece of the axis), and every ring beyond is clipped by the axis: it starts there, at (0, h - R), and
  the strip between two clipped rings is triangulated along their arc parameter (:func:`_zipper`); the
  last ring (radius h) reaches the base, and there is no left block.  h / CLIP_RATIO < rho < 2 h: the mesh
  is built with its contact line at rho_c = min(2 h, h + rho) and its wet side is then compressed toward
  the axis (:func:`_compress_left`; unchanged within rho/2 of the contact line and on the dry side,
  elements at most 4 times taller than wide beyond).

Node tags are bit masks (AXIS r'=0, BASE z'=0, FAR r'=L, TOP z'=h).  P2 mid-edge nodes carry the AND of
their end tags, which is exact because every boundary edge joins two consecutive boundary vertices.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Mesh", "build_mesh", "AXIS", "BASE", "FAR", "TOP", "divisions_for", "MESHES", "level_options"]

AXIS, BASE, FAR, TOP = 1, 2, 4, 8

COLUMN_CAP = 1.5
"""Largest column width of the structured blocks, in row heights.  A wider cap saves unknowns but is not
free: on the paper's scene (gamma_l/2gamma_s = 0.8) cap 2 instead of 1.5 changes the height by 3e-6
relative at lam = 1 (refinement 2; cap 3: 3e-6 too) but by 7e-4 at lam = 0.75 (the thick compressed layer), and it changes
which continuation steps the untied tip needs (refinement 1, lam = 0.75: 455 instead of 162
factorisations); the cap stays at 1.5."""

MESHES = ("narrow", "wide")
"""Mesh families of :func:`level_options` (``FemOptions.mesh``)."""
WIDE_COLUMNS = 1.5
"""Column cap of the "wide" family, in prestretched thicknesses h."""
WIDE_FROM = 3
"""First level of the "wide" family that differs from the default one."""


def level_options(mesh: str, level: int) -> dict:
    """Keyword arguments of :func:`build_mesh` for level ``level`` of the mesh family ``mesh``.

    "narrow": none (columns capped at :data:`COLUMN_CAP` row heights, h / (n/4) each).  "wide": the
    narrow meshes up to level 2 (the nested solve's continuation and its first full-load levels are the
    narrow ones, and the error estimate of level 3 has the narrow refinement-2 mesh as its parent); from
    level 3 on the columns of the structured blocks are capped at WIDE_COLUMNS h instead of 1.5 row heights
    (0.19 h at level 3).  Away from the contact line the field varies on the scale h along r', and the
    n/4 rows resolve its depth: on the paper's scene the wide level 3 is within 0.002 % in height and
    1e-4 deg in angle of the narrow level 3 at lam 0.75-2, with 35-58 % fewer unknowns
    (benchmarks/README.md, "Mesh sized for the target").  Only the columns change: a different ring ratio
    on the finest level alone (1 + 6/n) made its full-load Newton from level 2 stall at lam = 0.75.
    """
    if mesh not in MESHES:
        raise ValueError(f"mesh must be one of {MESHES}, got {mesh!r}")
    if mesh == "narrow" or level < WIDE_FROM:
        return {}
    return {"column_cap": WIDE_COLUMNS * divisions_for(level) / 4}


@dataclass(frozen=True, eq=False)
class Mesh:
    """P2 (6-node) triangle mesh in the prestretched coordinates (r', z').

    Attributes
    ----------
    nodes : ndarray (n_nodes, 2)
        Prestretched coordinates (r', z'), m.  Vertices come first (indices < ``n_vertices``), then the
        mid-edge nodes.
    n_vertices : int
        Number of vertices (the P1 pressure nodes are the vertices, same numbering).
    triangles : ndarray (n_elements, 6) int
        Counter-clockwise vertices v0, v1, v2, then the mid-edge nodes of edges (v0v1), (v1v2), (v2v0).
    tags : ndarray (n_nodes,) int
        Bit mask of AXIS, BASE, FAR, TOP.
    top_edges : ndarray (n_top, 3) int
        P2 edges of the free surface z' = h, as (left vertex, right vertex, mid node), sorted by r'.
    tip : int
        Node index of the contact line (rho, h).
    tip_edge : int
        Index in ``top_edges`` of the first edge to the right of the tip (edges ``< tip_edge`` are wet).
    length, thickness, drop_radius : float
        L, h, rho (m).
    divisions : int
        n, divisions per half-ring.
    ring_radii : ndarray
        Radii of all rings (m), innermost first.
    """

    nodes: np.ndarray
    n_vertices: int
    triangles: np.ndarray
    tags: np.ndarray
    top_edges: np.ndarray
    tip: int
    tip_edge: int
    length: float
    thickness: float
    drop_radius: float
    divisions: int
    ring_radii: np.ndarray = field(repr=False)

    @property
    def n_nodes(self) -> int:
        return len(self.nodes)

    @property
    def n_dofs(self) -> int:
        """Unknowns of the Taylor-Hood field on this mesh: 2 per P2 node, 1 per vertex (P1 pressure)."""
        return 2 * self.n_nodes + self.n_vertices

    @property
    def n_elements(self) -> int:
        return len(self.triangles)

    @property
    def top_nodes(self) -> np.ndarray:
        """Indices of all free-surface nodes (vertices and mid nodes) sorted by r'."""
        e = self.top_edges
        seq = np.empty(2 * len(e) + 1, dtype=np.int64)
        seq[0:-1:2] = e[:, 0]
        seq[1::2] = e[:, 2]
        seq[-1] = e[-1, 1]
        return seq

    def edge_lengths(self) -> np.ndarray:
        v = self.nodes[self.triangles[:, :3]]
        return np.linalg.norm(v[:, [1, 2, 0]] - v, axis=2)

    @property
    def h_min(self) -> float:
        """Shortest vertex-to-vertex edge, m."""
        return float(self.edge_lengths().min())

    @property
    def min_angle_deg(self) -> float:
        """Smallest interior angle over all triangles, degrees."""
        return float(np.degrees(triangle_angles(self.nodes[self.triangles[:, :3]]).min()))


def triangle_angles(v: np.ndarray) -> np.ndarray:
    """Interior angles (rad) of triangles ``v`` (n, 3, 2)."""
    out = np.empty(v.shape[:2])
    for i in range(3):
        a = v[:, (i + 1) % 3] - v[:, i]
        b = v[:, (i + 2) % 3] - v[:, i]
        cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
        out[:, i] = np.arctan2(np.abs(cross), np.einsum("ij,ij->i", a, b))
    return out


def divisions_for(refinement: int) -> int:
    """Divisions per half-ring for a refinement level (>= 0): n = 4 * 2**refinement.  Level 0 (n = 4, one row
    over the thickness) is the parent mesh of the error estimate of level 1."""
    if isinstance(refinement, bool) or not isinstance(refinement, (int, np.integer)) or refinement < 0:
        raise ValueError(f"refinement must be an integer >= 0, got {refinement!r}")
    if refinement > 6:
        raise ValueError(f"refinement must be <= 6, got {refinement!r}")
    return 4 * 2 ** int(refinement)


class _Builder:
    def __init__(self):
        self.xy: list[tuple[float, float]] = []
        self.tag: list[int] = []
        self.tris: list[tuple[int, int, int]] = []

    def add(self, x, z, tag=0) -> int:
        self.xy.append((float(x), float(z)))
        self.tag.append(int(tag))
        return len(self.xy) - 1

    def tri(self, a, b, c):
        self.tris.append((a, b, c))

    def quad(self, a, b, c, d, diagonal=None):
        """Quad a-b-c-d (cyclic); split along a-c or b-d (shorter one unless ``diagonal`` is given)."""
        if diagonal is None:
            p = np.array([self.xy[i] for i in (a, b, c, d)])
            diagonal = "ac" if np.linalg.norm(p[2] - p[0]) <= np.linalg.norm(p[3] - p[1]) else "bd"
        if diagonal == "ac":
            self.tri(a, b, c)
            self.tri(a, c, d)
        else:
            self.tri(a, b, d)
            self.tri(b, c, d)


def _side_depths(t, grading):
    """Depth below the surface (in units of the side length) of the parameter t in [0, 1] of a vertical side:
    t itself, or graded toward the surface with the power ``grading`` (> 1: denser near the surface)."""
    return t if grading == 1.0 else t ** grading


def _half_square(rho, h, radius, m, grading=1.0):
    """Points j = 0..m along the half-square of L-inf radius ``radius`` around (rho, h), from the top-left
    end (rho - R, h) down, along the bottom, and up to the top-right end (rho + R, h); and their arc
    parameters s in [0, 4] (units of R)."""
    s = np.arange(m + 1) * (4.0 / m)  # arc parameter in units of R, 0..4
    if grading != 1.0:
        s = np.where(s <= 1, _side_depths(s, grading), np.where(s >= 3, 4.0 - _side_depths(4.0 - s, grading), s))
    x = np.where(s <= 1, -1.0, np.where(s <= 3, s - 2.0, 1.0))
    z = np.where(s <= 1, -s, np.where(s <= 3, -1.0, s - 4.0))
    return rho + radius * x, h + radius * z, s


CLIP_RATIO = 1.5
"""Drops with rho <= h / CLIP_RATIO get rings clipped by the axis; larger ones up to 2 h the compressed
left side (module docstring)."""
SMALL_DROP_ZONE = 0.5
"""The compressed wet side (h / CLIP_RATIO < rho < 2 h): radius of the undistorted zone around the contact
line, min(h, SMALL_DROP_ZONE rho) (see :func:`_compress_left`)."""


def _area2(xy, tri):
    """Twice the signed areas of the triangles ``tri`` (n, 3) with vertices ``xy``."""
    v = xy[tri]
    return (v[:, 1, 0] - v[:, 0, 0]) * (v[:, 2, 1] - v[:, 0, 1]) - (v[:, 2, 0] - v[:, 0, 0]) * (v[:, 1, 1] - v[:, 0, 1])


def _zipper(b, a, sa, c, sc):
    """Triangulate the strip between two chains of vertices ``a`` (inner) and ``c`` (outer), both running from
    the axis to the top surface, advancing along the one whose next arc parameter (``sa``, ``sc``) is smaller."""
    i = j = 0
    while i < len(a) - 1 or j < len(c) - 1:
        if j == len(c) - 1 or (i < len(a) - 1 and sa[i + 1] <= sc[j + 1]):
            b.tri(a[i], c[j], a[i + 1])
            i += 1
        else:
            b.tri(a[i], c[j], c[j + 1])
            j += 1


def _compress_left(xy, rho_c, rho, h):
    """Map a mesh built with its contact line at ``rho_c`` = min(2 h, h + rho) onto a drop's rho < 2 h.

    Points within d0 = min(h, SMALL_DROP_ZONE rho) to the left of the contact line, and every point to the
    right of it, are shifted by rho - rho_c (unchanged shape); the points farther left, r' in [0, rho_c - d0],
    are compressed uniformly onto [0, rho - d0].  The rings around the contact line thus stay square up to
    the distance d0 (and on the right and below the contact line up to h), the rest of the wet side is
    compressed horizontally by (rho - d0) / (rho_c - d0) (>= 1/4 for rho >= h / CLIP_RATIO); the topology
    and every boundary tag are unchanged.
    """
    d0 = min(h, SMALL_DROP_ZONE * rho)
    x = xy[:, 0]
    out = xy.copy()
    near = x >= rho_c - d0
    out[:, 0] = np.where(near, x - (rho_c - rho), x * ((rho - d0) / (rho_c - d0)))
    return out


# radial gap of a transition strip (m -> 2m divisions), in units of the inner spacing 4R/m (tuned for the
# minimum angle: >= 22 degrees for refinement 1..5)
_TRANSITION_GAP = {4: 0.9, 8: 0.6}


def build_mesh(drop_radius: float, thickness: float, length: float, *, refinement: int = 3,
               h_min: float, ring_ratio: float | None = None, column_cap: float | None = None,
               inner_divisions: int | None = None, inner_ratio: float | None = None,
               switch_radius: float | None = None, grading: float = 1.0, end_cap: float | None = None,
               end_zone: float = 0.0) -> Mesh:
    """Build the graded mesh (see the module docstring).

    Parameters
    ----------
    drop_radius : float
        rho, position of the contact-line node on the top surface (prestretched), m.
    thickness : float
        h, prestretched layer thickness, m.
    length : float
        L, radial extent of the domain, m.
    refinement : int
        >= 1; n = 4 * 2**refinement divisions per half-ring, ring ratio ~ 1 + 4/n.
    h_min : float
        Length of the shortest edge (the core radius is scaled so), m.
    ring_ratio : float, optional
        Target ratio q of consecutive ring radii once the rings have n divisions (default 1 + 4/n).
    column_cap : float, optional
        Largest column width of the structured blocks in row heights h/(n/4) (default :data:`COLUMN_CAP`).
    inner_divisions, inner_ratio, switch_radius : optional
        Coarser self-similar rings (``inner_divisions`` < n divisions, ratio ``inner_ratio``) up to
        ``switch_radius`` (m), then the doublings to n.
    grading : float
        Depths of the points on the rings' vertical sides and of the blocks' rows at t**grading (t uniform in
        [0, 1]); 1: uniform.
    end_cap, end_zone : float, optional
        Columns of the far block within ``end_zone`` h of r' = L capped at ``end_cap`` row heights, graded
        down to it with the ring ratio.
    """
    kw = {"ring_ratio": ring_ratio, "column_cap": column_cap, "inner_divisions": inner_divisions,
          "inner_ratio": inner_ratio, "switch_radius": switch_radius, "grading": grading, "end_cap": end_cap,
          "end_zone": end_zone}
    first = _build(drop_radius, thickness, length, refinement, h_min, **kw)
    # the shortest edge lies in the first rings, which scale with the core radius: rescale it once
    return _build(drop_radius, thickness, length, refinement, h_min * h_min / first.h_min, **kw)


def _build(drop_radius, thickness, length, refinement, h_min, ring_ratio=None, column_cap=None,
           inner_divisions=None, inner_ratio=None, switch_radius=None, grading=1.0, end_cap=None, end_zone=0.0):
    rho, h, L = float(drop_radius), float(thickness), float(length)
    n = divisions_for(refinement)
    for name, v in (("drop_radius", rho), ("thickness", h), ("length", L), ("h_min", h_min)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be finite and > 0, got {v!r}")
    if L - rho < 2.0 * h:
        raise ValueError(f"length must be >= drop_radius + 2 h ({rho + 2 * h:.3g} m), got {L!r}")
    # h / CLIP_RATIO < rho < 2 h: built at rho_c = min(2 h, h + rho), then compressed toward the axis
    # (_compress_left); rho <= h / CLIP_RATIO: the rings beyond radius rho are clipped by the axis
    clipped = rho * CLIP_RATIO <= h
    rho_true, L_true = rho, L
    if not clipped:
        rho = max(rho, min(2.0 * h, h + rho))
        L = L_true + (rho - rho_true)

    # ---- ring radii ------------------------------------------------------------------------------
    divs = [4]
    radii = [float(h_min)]

    def double_up_to(target):
        while divs[-1] < target:
            m = divs[-1]
            radii.append(radii[-1] * (1.0 + _TRANSITION_GAP.get(m, 0.4) * 4.0 / m))
            divs.append(2 * m)

    m_in = n if inner_divisions is None else int(inner_divisions)
    if m_in < n:  # coarser self-similar rings up to switch_radius, then the doublings to n
        double_up_to(m_in)
        q_in = 1.0 + 4.0 / m_in if inner_ratio is None else float(inner_ratio)
        while radii[-1] * q_in < switch_radius:
            radii.append(radii[-1] * q_in)
            divs.append(m_in)
    double_up_to(n)
    q_target = 1.0 + 4.0 / n if ring_ratio is None else float(ring_ratio)
    if radii[-1] * q_target > h:
        raise ValueError(f"h_min must be <= {h / (radii[-1] / h_min * q_target):.3g} m for refinement "
                         f"{refinement}, got {h_min!r}")
    if clipped and radii[-1] * q_target > rho:
        raise ValueError(f"drop_radius {rho!r} m is too small for the FEM mesh: the innermost rings around the "
                         f"contact line (radius {radii[-1] * q_target:.3g} m, set by h_min) must fit between it and "
                         f"the axis")

    def geometric_to(target):
        n_reg = max(1, math.ceil(math.log(target / radii[-1]) / math.log(q_target)))
        ratio = (target / radii[-1]) ** (1.0 / n_reg)
        for _ in range(n_reg):
            radii.append(radii[-1] * ratio)
            divs.append(n)
        radii[-1] = target  # exact
        return ratio

    q = geometric_to(rho if clipped else h)  # clipped: one ring of radius rho exactly (its left side is the axis)
    if clipped and rho < h:
        q = geometric_to(h)

    b = _Builder()
    tip = b.add(rho, h, TOP)
    prev = None
    prev_s = None
    for k, (R, m) in enumerate(zip(radii, divs)):
        x, z, s_arc = _half_square(rho, h, R, m, grading)
        last = k == len(radii) - 1
        ids = []
        keep = range(m + 1)
        if clipped and R > rho:  # clipped by the axis: it starts there, at arc parameter s0
            s0 = 2.0 - rho / R
            keep = [j for j in range(m + 1) if s_arc[j] > s0 + 0.3 * 4.0 / m]
            ids.append(b.add(0.0, h - R, AXIS | (BASE if last else 0)))
            s_ids = [s0] + [s_arc[j] for j in keep]
        else:
            s_ids = list(s_arc)
        for j in keep:
            tag = TOP if j in (0, m) else 0
            if last and m // 4 <= j <= 3 * m // 4:
                tag |= BASE
            if clipped and R == rho and j <= m // 4:  # the ring of radius rho: its left side is the axis
                tag |= AXIS
            ids.append(b.add(x[j], z[j], tag))
        if clipped and R > rho:  # strip to the previous ring, which starts on the axis at its first point
            a, sa = (prev[m // 4:], prev_s[m // 4:]) if radii[k - 1] == rho else (prev, prev_s)
            _zipper(b, a, sa, ids, s_ids)
            prev, prev_s = ids, s_ids
            continue
        prev_s = s_ids
        if prev is None:
            for j in range(m):
                b.tri(tip, ids[j], ids[j + 1])
        elif len(prev) == len(ids):
            for j in range(m):
                b.quad(prev[j], ids[j], ids[j + 1], prev[j + 1])
        else:  # transition: coarse inner ring (m/2 segments), fine outer ring (m segments)
            for j in range(m // 2):
                a0, a1 = prev[j], prev[j + 1]
                A0, A1, A2 = ids[2 * j], ids[2 * j + 1], ids[2 * j + 2]
                b.tri(a0, A0, A1)
                b.tri(a0, A1, a1)
                b.tri(a1, A1, A2)
        prev = ids
    ring = prev  # last ring: left side is ring[0..n/4] (top->base), right side ring[-1-n/4..-1] (base->top)
    rows = n // 4
    dz = h / rows
    cap = (COLUMN_CAP if column_cap is None else float(column_cap)) * dz
    w0 = h * (1.0 - 1.0 / q)

    def cap_at(pos, span, far_end):
        if far_end and end_cap is not None:  # graded back down to end_cap within end_zone h of r' = L
            return min(cap, end_cap * dz + (q - 1.0) * max(0.0, span - end_zone * h - pos))
        return cap

    def column_offsets(span, far_end):
        """Distances from the ring side to the column lines, last one = span exactly."""
        d, w = [], w0
        pos = 0.0
        while True:
            w = min(w * q, cap_at(pos, span, far_end))
            if pos + w >= span - 0.3 * w:
                break
            pos += w
            d.append(pos)
        d.append(span)
        d = np.array(d)
        return d

    left_side = [ring[j] for j in range(rows + 1)]  # z from h down to 0
    right_side = [ring[len(ring) - 1 - j] for j in range(rows + 1)]  # z from h down to 0

    def block(side_ids, x_side, direction, span, outer_tag):
        offs = column_offsets(span, outer_tag == FAR)
        cols = [side_ids]
        for ci, d in enumerate(offs):
            x = x_side + direction * d
            outer = ci == len(offs) - 1
            col = []
            for j in range(rows + 1):
                tag = (TOP if j == 0 else 0) | (BASE if j == rows else 0) | (outer_tag if outer else 0)
                z = h - j * dz if grading == 1.0 else h - h * _side_depths(j / rows, grading)
                col.append(b.add(x, z, tag))
            cols.append(col)
        for ci in range(len(cols) - 1):
            inner, outer = cols[ci], cols[ci + 1]
            for j in range(rows):
                # quad inner_top, inner_bot, outer_bot, outer_top; diagonal through (outer, base) corner
                a, bb, c, d = inner[j], inner[j + 1], outer[j + 1], outer[j]
                b.quad(a, bb, c, d, diagonal="ac")
        return cols

    if not clipped:
        block(left_side, rho - h, -1.0, rho - h, AXIS)
    block(right_side, rho + h, +1.0, L - rho - h, FAR)

    xy = np.array(b.xy)
    tag = np.array(b.tag, dtype=np.int64)
    tri = np.array(b.tris, dtype=np.int64)
    # counter-clockwise orientation
    flip = _area2(xy, tri) < 0
    tri[flip] = tri[flip][:, [0, 2, 1]]
    if rho_true < rho:
        xy = _compress_left(xy, rho, rho_true, h)
        rho, L = rho_true, L_true
        xy[tip, 0] = rho  # exact after the shift, as the far end
        xy[(tag & FAR) != 0, 0] = L
    if np.any(_area2(xy, tri) <= 0.0):
        raise RuntimeError("degenerate or inverted triangle in the FEM mesh")

    # ---- P2 mid-edge nodes -----------------------------------------------------------------------
    nv = len(xy)
    e = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    e_sorted = np.sort(e, axis=1)
    uniq, inv = np.unique(e_sorted, axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    mid_xy = 0.5 * (xy[uniq[:, 0]] + xy[uniq[:, 1]])
    mid_tag = tag[uniq[:, 0]] & tag[uniq[:, 1]]
    ne = len(tri)
    mids = nv + inv.reshape(3, ne).T
    nodes = np.concatenate([xy, mid_xy])
    tags = np.concatenate([tag, mid_tag])
    triangles = np.concatenate([tri, mids], axis=1)

    # ---- top edges, sorted by r' -------------------------------------------------------------------
    top = (mid_tag & TOP) != 0
    te = uniq[top]
    tm = nv + np.nonzero(top)[0]
    left_is_0 = xy[te[:, 0], 0] < xy[te[:, 1], 0]
    lv = np.where(left_is_0, te[:, 0], te[:, 1])
    rv = np.where(left_is_0, te[:, 1], te[:, 0])
    order = np.argsort(xy[lv, 0])
    top_edges = np.stack([lv[order], rv[order], tm[order]], axis=1)
    # chain check (exact connectivity, not coordinates)
    if not np.array_equal(top_edges[1:, 0], top_edges[:-1, 1]):
        raise RuntimeError("top surface edges do not form a chain")
    tip_edge = int(np.nonzero(top_edges[:, 0] == tip)[0][0])
    return Mesh(nodes=nodes, n_vertices=nv, triangles=triangles, tags=tags, top_edges=top_edges, tip=tip,
                tip_edge=tip_edge, length=L, thickness=h, drop_radius=rho, divisions=n,
                ring_radii=np.array(radii))
