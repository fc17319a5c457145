"""Convex meshes for generated objects: primitives, hulls, exact mass properties of a union
of convex parts, the resting face, and OBJ text (pure numpy and scipy).

A part is a convex polyhedron given as vertices ``v`` (V, 3) and triangles ``t`` (F, 3)
wound counter-clockwise seen from outside (outward normals, positive signed volume).

``union_moments`` integrates a union of overlapping convex parts exactly by
inclusion-exclusion: the intersection of any subset of convex parts is convex (scipy's
``HalfspaceIntersection`` from a Chebyshev centre found by ``linprog``), and volume, first
and second moments are additive.

``rest_face`` picks the face of the overall convex hull the object rests on: of the stable
faces (whose polygon contains the centre of mass's projection so far inside that the object
must be tilted at least ``MIN_TIP_DEG`` about an edge to tip over: margin / height >= tan
8 deg), the one with the lowest centre of mass above it (ties, within 10 micrometres: the
one facing most nearly -z of the object's frame, i.e. its design's bottom, then the widest
margin, then the first in qhull's order); when no face is that stable (the face nearest
the centre of mass always contains its projection, sometimes barely), the steadiest.
Deterministic: no random draw.
"""

from __future__ import annotations

import itertools
import math
import warnings

import numpy as np
from scipy.optimize import linprog
from scipy.spatial import ConvexHull, HalfspaceIntersection
from scipy.spatial.transform import Rotation

MIN_TIP_DEG = 8.0      # a stable face tips over only when tilted at least this far
_TIE = 1e-5           # m: faces whose centre-of-mass heights differ by less are equally low
_COPLANAR = 2e-6       # m: facets (about parallel) whose corners lie this close to one plane


# --- primitives (point sets; their hull is the part) ---------------------------------------

def box_points(size, center=(0.0, 0.0, 0.0), R=None) -> np.ndarray:
    """The 8 corners of a box of ``size`` (3), rotated by ``R`` then moved to ``center``."""
    s = np.asarray(size, float) / 2
    corners = np.array(list(itertools.product((-1, 1), repeat=3)), float) * s
    return _place(corners, center, R)


def cylinder_points(radius, length, center=(0.0, 0.0, 0.0), R=None, n=None) -> np.ndarray:
    """A prism of ``n`` sides (default: facets about 8 mm wide, 8 to 24 of them) around z,
    one facet facing +x, rotated by ``R`` then moved to ``center``."""
    n = segments(radius) if n is None else int(n)
    th = math.pi / n + 2 * math.pi * np.arange(n) / n   # facet k faces angle 2 pi k / n
    ring = np.column_stack([radius * np.cos(th), radius * np.sin(th)])
    pts = np.vstack([np.column_stack([ring, np.full(n, z)]) for z in (-length / 2, length / 2)])
    return _place(pts, center, R)


def segments(radius: float) -> int:
    return int(np.clip(math.ceil(2 * math.pi * radius / 0.008), 8, 24))


def flat_radius(radius: float, n: int | None = None) -> float:
    """Distance from the axis to a facet of ``cylinder_points``' prism."""
    n = segments(radius) if n is None else n
    return radius * math.cos(math.pi / n)


def bar_points(p0, p1, section, round_section: bool, up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """A straight bar from ``p0`` to ``p1``: a box of cross-section ``section`` = (w, h) or a
    cylinder of diameter ``section[0]``; the cross-section's first side lies along
    ``axis x up`` (horizontal for a bar in a vertical plane)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    a = p1 - p0
    L = float(np.linalg.norm(a))
    z = a / L
    x = np.cross(up, z)
    if np.linalg.norm(x) < 1e-9:
        x = np.cross((1.0, 0.0, 0.0), z)
    x /= np.linalg.norm(x)
    R = np.column_stack([x, np.cross(z, x), z])
    c = (p0 + p1) / 2
    if round_section:
        return cylinder_points(section[0] / 2, L, c, R)
    return box_points((section[0], section[1], L), c, R)


def _place(pts, center, R):
    if R is not None:
        pts = pts @ np.asarray(R, float).T
    return pts + np.asarray(center, float)


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    return Rotation.random(random_state=rng).as_matrix()


# --- hulls and mass properties -----------------------------------------------------------------

def hull_mesh(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and outward triangles of the convex hull of ``points``."""
    points = np.asarray(points, float)
    hull = ConvexHull(points)
    used = np.unique(hull.simplices)
    v = points[used]
    remap = np.full(len(points), -1)
    remap[used] = np.arange(len(used))
    t = remap[hull.simplices]
    n = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    flip = np.einsum("ij,ij->i", n, v[t[:, 0]] - v.mean(axis=0)) < 0
    t[flip] = t[flip][:, [0, 2, 1]]
    return v, t


def moments(v, t) -> tuple[float, np.ndarray, np.ndarray]:
    """Volume, first moment (3) and second moment about the origin (3x3, integral of x x^T)
    of a closed outward-wound mesh, per unit density."""
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    vol6 = np.einsum("ij,ij->i", a, np.cross(b, c))
    s = a + b + c
    m1 = (s * vol6[:, None]).sum(axis=0) / 24
    m2 = sum(np.einsum("i,ij,ik->jk", vol6 / 120, x, x) for x in (a, b, c, s))
    return float(vol6.sum() / 6), m1, m2


def _intersection(equations: list[np.ndarray]):
    """Vertices of the intersection of convex parts (their hull equations), or None when
    it has no interior (no ball of radius 10 micrometres fits in it)."""
    eq = np.vstack(equations)
    A, b = eq[:, :3], -eq[:, 3]
    norms = np.linalg.norm(A, axis=1)
    res = linprog(np.array([0, 0, 0, -1.0]), A_ub=np.column_stack([A, norms]), b_ub=b,
                  bounds=[(None, None)] * 3 + [(0, None)], method="highs")
    if not res.success or res.x[3] < 1e-5:
        return None
    return HalfspaceIntersection(eq, res.x[:3]).intersections


def union_moments(parts) -> tuple[float, np.ndarray, np.ndarray]:
    """``moments`` of the union of convex parts [(v, t), ...], overlaps counted once."""
    eqs = [ConvexHull(v).equations for v, _ in parts]
    vol, m1, m2 = 0.0, np.zeros(3), np.zeros((3, 3))
    empty: list[frozenset] = []
    for k in range(1, len(parts) + 1):
        for subset in itertools.combinations(range(len(parts)), k):
            s = frozenset(subset)
            if any(e <= s for e in empty):
                continue
            if k == 1:
                mv = moments(*parts[subset[0]])
            else:
                pts = _intersection([eqs[i] for i in subset])
                if pts is None:
                    empty.append(s)
                    continue
                mv = moments(*hull_mesh(pts))
            sign = 1.0 if k % 2 else -1.0
            vol, m1, m2 = vol + sign * mv[0], m1 + sign * mv[1], m2 + sign * mv[2]
    return vol, m1, m2


def central_inertia(vol, m1, m2, mass) -> tuple[np.ndarray, np.ndarray]:
    """Centre of mass and rotational inertia about it (3x3) of ``mass`` spread uniformly
    over a body of the given moments."""
    com = m1 / vol
    C = (m2 - vol * np.outer(com, com)) * (mass / vol)
    return com, np.trace(C) * np.eye(3) - C


# --- resting --------------------------------------------------------------------------------

def support_faces(points, com) -> list[dict]:
    """The faces of the convex hull of ``points`` (coplanar facets merged): outward
    ``normal``, the ``height`` of ``com`` above the face's plane, the ``margin`` of its
    projection inside the face polygon (negative: outside) and the face's ``vertices``."""
    hull = ConvexHull(np.asarray(points, float))
    pts, com = hull.points, np.asarray(com, float)
    groups: list[list[int]] = []  # facets in one plane (within rounding) make one face
    for i, eq in enumerate(hull.equations):
        for g in groups:
            n_g, d_g = hull.equations[g[0], :3], hull.equations[g[0], 3]
            if n_g @ eq[:3] > 1 - 1e-6 and np.abs(pts[hull.simplices[i]] @ n_g + d_g).max() \
                    < _COPLANAR:
                g.append(i)
                break
        else:
            groups.append([i])
    faces = []
    for members in groups:
        n, d = hull.equations[members[0], :3], hull.equations[members[0], 3]
        on = pts[np.unique(hull.simplices[members])]
        u = np.cross(n, (1.0, 0.0, 0.0) if abs(n[0]) < 0.9 else (0.0, 1.0, 0.0))
        u /= np.linalg.norm(u)
        w = np.cross(n, u)
        q = np.column_stack([on @ u, on @ w])
        c2 = np.array([com @ u, com @ w])
        try:
            poly = ConvexHull(q).equations
            margin = float(-(poly[:, :2] @ c2 + poly[:, 2]).max())
        except Exception:  # a degenerate face (qhull: fewer than 3 independent points)
            margin = -1.0
        faces.append({"normal": n, "height": float(-(n @ com + d)), "margin": margin,
                      "vertices": on})
    return faces


def tip_angle_deg(face: dict) -> float:
    """How far the object must be tilted about the nearest edge of ``face`` to tip over."""
    return math.degrees(math.atan2(face["margin"], face["height"]))


def rest_face(points, com, min_tip_deg: float = MIN_TIP_DEG) -> dict:
    """The face the object rests on (see the module doc)."""
    faces = support_faces(points, com)
    stable = [f for f in faces if tip_angle_deg(f) >= min_tip_deg]
    if not stable:  # no face is that steady: the steadiest
        stable = [max(faces, key=tip_angle_deg)]
    low = min(f["height"] for f in stable)
    ties = [f for f in stable if f["height"] <= low + _TIE]
    return min(ties, key=lambda f: (round(f["normal"][2], 6), -f["margin"]))


def rest_rotation(points, face: dict) -> np.ndarray:
    """``R_WO`` putting ``face`` down (its normal along -z of W), turned about z so that y is
    the direction in which the footprint is narrowest (its minimal caliper width: normal to
    one of its edges, the first of equals in qhull's order) and x across it."""
    R1 = _rotation_between(face["normal"], np.array([0.0, 0.0, -1.0]))
    q = (np.asarray(points, float) @ R1.T)[:, :2]
    eq = ConvexHull(q).equations
    widths = (-(q @ eq[:, :2].T + eq[:, 2])).max(axis=0)
    y = -eq[int(np.argmin(widths)), :2]
    yaw = math.pi / 2 - math.atan2(y[1], y[0])
    Rz = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0],
                   [0, 0, 1]])
    return Rz @ R1


def feet_centres(face_vertices, com, R_WO, radius: float, lift: float, rays: int = 6,
                 shrink: float = 0.75) -> np.ndarray:
    """Centres (in O) of small sphere feet under the rest face, their bottoms ``lift`` below
    it: at the corners of the face polygon shrunk by ``shrink`` toward the centre of mass's
    projection when it has at most ``rays`` corners, else where ``rays`` rays from the
    projection meet that polygon (so the projection lies inside the feet's polygon).
    Under point contact a flat face on the table touches at one wandering point and a body
    creeps and turns; feet give steady contacts (as the training library's objects)."""
    q = np.asarray(face_vertices, float) @ R_WO.T
    c = np.asarray(com, float) @ R_WO.T
    z_face = float(q[:, 2].min())
    poly = c[:2] + shrink * (q[:, :2] - c[:2])
    hull2 = ConvexHull(poly)
    eq = hull2.equations
    if len(hull2.vertices) <= rays:  # a polygon of few corners: a foot at each
        return _feet_at(poly[hull2.vertices], z_face, radius, lift, R_WO)
    hits = []
    for k in range(rays):
        d = np.array([math.cos(2 * math.pi * k / rays), math.sin(2 * math.pi * k / rays)])
        ad = eq[:, :2] @ d
        out = ad > 1e-12
        hits.append(c[:2] + float(np.min(-(eq[out, :2] @ c[:2] + eq[out, 2]) / ad[out])) * d)
    pts = []
    for p in hits:  # one foot where two would overlap ...
        if all(np.linalg.norm(p - o) > radius for o in pts):
            pts.append(p)
    if len(pts) < 3 or _outside(np.array(pts), c[:2]):  # ... unless that leaves the COM out
        pts = hits
    return _feet_at(np.array(pts), z_face, radius, lift, R_WO)


def _feet_at(xy, z_face, radius, lift, R_WO):
    centres = np.column_stack([xy, np.full(len(xy), z_face - lift + radius)])
    return centres @ R_WO


def _outside(pts, c) -> bool:
    try:
        eq = ConvexHull(pts).equations
    except Exception:  # collinear
        return True
    return bool((eq[:, :2] @ c + eq[:, 2]).max() > -1e-4)


def _rotation_between(a, b) -> np.ndarray:
    """The smallest rotation taking unit vector ``a`` to unit vector ``b``."""
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    axis, c = np.cross(a, b), float(a @ b)
    s = np.linalg.norm(axis)
    if s < 1e-12:
        if c > 0:
            return np.eye(3)
        perp = np.cross(a, (1.0, 0.0, 0.0) if abs(a[0]) < 0.9 else (0.0, 1.0, 0.0))
        return Rotation.from_rotvec(math.pi * perp / np.linalg.norm(perp)).as_matrix()
    return Rotation.from_rotvec(axis / s * math.atan2(s, c)).as_matrix()


def rpy_deg(R) -> np.ndarray:
    """Drake roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of ``R``, in degrees."""
    with warnings.catch_warnings():  # gimbal lock: scipy sets yaw to 0, still exact
        warnings.simplefilter("ignore", UserWarning)
        return np.degrees(Rotation.from_matrix(np.asarray(R)).as_euler("xyz"))


def rpy_matrix(rpy_degrees) -> np.ndarray:
    return Rotation.from_euler("xyz", np.radians(rpy_degrees)).as_matrix()


# --- OBJ --------------------------------------------------------------------------------------

def fmt(x: float) -> str:
    s = f"{float(x):.6f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def obj_text(v, t, comment: str = "") -> str:
    """A Wavefront OBJ of one convex part, with vertex normals (the mean of the adjacent
    faces' normals, weighted by area)."""
    fn = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    vn = np.zeros_like(v)
    for k in range(3):
        np.add.at(vn, t[:, k], fn)
    vn /= np.linalg.norm(vn, axis=1, keepdims=True)
    lines = [f"# {comment}"] if comment else []
    lines += [f"v {fmt(x)} {fmt(y)} {fmt(z)}" for x, y, z in v]
    lines += [f"vn {fmt(round(x, 4))} {fmt(round(y, 4))} {fmt(round(z, 4))}" for x, y, z in vn]
    lines += [f"f {a + 1}//{a + 1} {b + 1}//{b + 1} {c + 1}//{c + 1}" for a, b, c in t]
    return "\n".join(lines) + "\n"
