"""Object models: SDFormat/URDF file -> collision shapes -> surface point cloud in O.

``load_object(path)`` reads a model with Drake's ``Parser`` (``model_checks``: one body
only) and keeps the collision geometry of its bodies as plain numpy shapes, posed in the
object frame O (the frame of the model's first link). ``ObjectModel.sample_surface``
then samples that surface uniformly by area, deterministically by seed, and
drops the surface of one geometry that lies inside another geometry of the
same object (so a composite such as a pot with handles has no hidden skin).

Everything but ``load_object`` and ``_shape`` is pure numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial import ConvexHull

from ..errors import ModelError
from .model_checks import parse_model, remember, remembered, resolve_file
from .transforms import rotate_vectors, transform_points

DEFAULT_SPACING = 0.004  # metres between neighbouring surface samples, on average
_ON_SURFACE_TOL = 1e-6   # a point this close to another geometry's boundary counts as inside


@dataclass(frozen=True)
class Shape:
    """One collision geometry: ``kind`` and its parameters, posed by ``X_OS`` in O.

    kinds and params: ``box`` (size: 3), ``cylinder`` (radius, length, along z),
    ``sphere`` (radius), ``capsule`` (radius, length), ``ellipsoid`` (a, b, c),
    ``mesh`` (vertices (V, 3), triangles (F, 3)); ``convex`` is a mesh replaced by
    its convex hull, as Drake does for ``Convex``.
    """

    kind: str
    params: dict
    X_OS: np.ndarray
    name: str = ""

    # -- per-kind geometry in the shape frame S --------------------------------------------
    def area(self) -> float:
        k, p = self.kind, self.params
        if k == "box":
            a, b, c = p["size"]
            return 2 * (a * b + b * c + a * c)
        if k == "cylinder":
            r, h = p["radius"], p["length"]
            return 2 * math.pi * r * h + 2 * math.pi * r * r
        if k == "sphere":
            return 4 * math.pi * p["radius"] ** 2
        if k == "capsule":
            r, h = p["radius"], p["length"]
            return 2 * math.pi * r * h + 4 * math.pi * r * r
        if k == "ellipsoid":  # Knud Thomsen's approximation (error < 1.1 %); used only for counts
            a, b, c = p["a"], p["b"], p["c"]
            q = 1.6075
            return 4 * math.pi * (((a * b) ** q + (a * c) ** q + (b * c) ** q) / 3) ** (1 / q)
        if k in ("mesh", "convex"):
            return float(_triangle_areas(p["vertices"], p["triangles"]).sum())
        raise AssertionError(k)

    def sample(self, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """``n`` points uniform by area on the surface, and their outward normals, in S."""
        k, p = self.kind, self.params
        if n <= 0:
            return np.zeros((0, 3)), np.zeros((0, 3))
        if k == "box":
            return _sample_box(np.asarray(p["size"], float), n, rng)
        if k == "cylinder":
            return _sample_capped_tube(p["radius"], p["length"], n, rng, hemispheres=False)
        if k == "capsule":
            return _sample_capped_tube(p["radius"], p["length"], n, rng, hemispheres=True)
        if k == "sphere":
            u = _unit_vectors(n, rng)
            return p["radius"] * u, u
        if k == "ellipsoid":
            return _sample_ellipsoid(np.array([p["a"], p["b"], p["c"]], float), n, rng)
        if k in ("mesh", "convex"):
            return _sample_triangles(p["vertices"], p["triangles"], n, rng)
        raise AssertionError(k)

    def contains(self, p_SQ: np.ndarray, tol: float = _ON_SURFACE_TOL) -> np.ndarray:
        """Mask of points (in S) inside the shape or within ``tol`` of its boundary."""
        k, p, q = self.kind, self.params, np.asarray(p_SQ, float)
        if k == "box":
            return np.all(np.abs(q) <= np.asarray(p["size"]) / 2 + tol, axis=1)
        if k == "cylinder":
            return ((np.hypot(q[:, 0], q[:, 1]) <= p["radius"] + tol)
                    & (np.abs(q[:, 2]) <= p["length"] / 2 + tol))
        if k == "sphere":
            return np.linalg.norm(q, axis=1) <= p["radius"] + tol
        if k == "capsule":
            z = np.clip(q[:, 2], -p["length"] / 2, p["length"] / 2)
            return np.linalg.norm(q - np.column_stack([0 * z, 0 * z, z]), axis=1) <= p["radius"] + tol
        if k == "ellipsoid":
            abc = np.array([p["a"], p["b"], p["c"]])
            return np.sum((q / (abc + tol)) ** 2, axis=1) <= 1.0
        if k == "convex":
            eq = p["hull_equations"]  # rows (n, d): n.x + d <= 0 inside
            return np.all(q @ eq[:, :3].T + eq[:, 3] <= tol, axis=1)
        if k == "mesh":
            return _winding_numbers(p["vertices"], p["triangles"], q) > 0.5
        raise AssertionError(k)

    def lowest_point_z(self, R_WO: np.ndarray, p_WO_z: float = 0.0) -> float:
        """Lowest world z of the shape when the object is rotated by ``R_WO`` (exact)."""
        R_WS = np.asarray(R_WO) @ self.X_OS[:3, :3]
        c_z = p_WO_z + (np.asarray(R_WO) @ self.X_OS[:3, 3])[2]
        d_S = R_WS.T @ np.array([0.0, 0.0, -1.0])  # "down", expressed in S
        k, p = self.kind, self.params
        if k == "box":
            return c_z - float(np.abs(d_S) @ (np.asarray(p["size"]) / 2))
        if k in ("cylinder", "capsule"):
            r, h, az = p["radius"], p["length"], abs(d_S[2])
            if k == "capsule":
                return c_z - h / 2 * az - r
            return c_z - h / 2 * az - r * math.sqrt(max(0.0, 1 - az * az))
        if k == "sphere":
            return c_z - p["radius"]
        if k == "ellipsoid":
            return c_z - float(np.linalg.norm(np.array([p["a"], p["b"], p["c"]]) * d_S))
        if k in ("mesh", "convex"):
            return c_z - float(np.max(p["vertices"] @ d_S))
        raise AssertionError(k)


@dataclass
class ObjectModel:
    """An object's collision shapes in its frame O, and where they came from."""

    name: str
    shapes: list[Shape]
    path: Path | None = None
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    def area(self) -> float:
        return sum(s.area() for s in self.shapes)

    def sample_surface(self, spacing: float = DEFAULT_SPACING, seed: int = 0
                       ) -> tuple[np.ndarray, np.ndarray]:
        """Points ``p_OQ`` (N, 3) uniform by area on the outer surface, and unit normals.

        About one point per ``spacing``² of area. Surface lying inside another
        geometry of the object is removed. The same ``spacing`` and ``seed``
        always give the same cloud.
        """
        if not spacing > 0:
            raise ValueError(f"spacing must be > 0 m, got {spacing}")
        key = (float(spacing), int(seed))
        if key not in self._cache:
            self._cache[key] = self._sample(spacing, seed)
        pts, nrm = self._cache[key]
        return pts.copy(), nrm.copy()

    def _sample(self, spacing, seed):
        rng = np.random.default_rng(seed)
        all_p, all_n = [], []
        for i, s in enumerate(self.shapes):
            n = int(round(s.area() / spacing ** 2))
            p_S, n_S = s.sample(n, rng)
            p_O, n_O = transform_points(s.X_OS, p_S), rotate_vectors(s.X_OS, n_S)
            keep = np.ones(len(p_O), bool)
            for j, other in enumerate(self.shapes):
                if j != i:
                    X_SO = np.linalg.inv(other.X_OS)
                    keep &= ~other.contains(transform_points(X_SO, p_O))
            all_p.append(p_O[keep])
            all_n.append(n_O[keep])
        pts, nrm = np.vstack(all_p), np.vstack(all_n)
        if len(pts) == 0:
            raise ModelError(f"{self.name}: no surface left to sample (spacing {spacing} m)")
        return pts, nrm

    def lowest_point_z(self, R_WO: np.ndarray) -> float:
        """Lowest world z of the collision geometry for orientation ``R_WO``, with O at z = 0."""
        return min(s.lowest_point_z(R_WO) for s in self.shapes)


# --- sampling helpers (shape frame S) ---------------------------------------------------------

def _unit_vectors(n, rng):
    u = rng.normal(size=(n, 3))
    return u / np.linalg.norm(u, axis=1, keepdims=True)


def _sample_box(size, n, rng):
    a, b, c = size
    # Faces in pairs: normal axis, then the two in-plane axes.
    face_axes = [(0, 1, 2), (1, 0, 2), (2, 0, 1)]
    areas = np.array([b * c, a * c, a * b] * 2)
    face = rng.choice(6, size=n, p=areas / areas.sum())
    u = rng.uniform(-0.5, 0.5, size=(n, 2))
    pts = np.zeros((n, 3))
    nrm = np.zeros((n, 3))
    for f in range(6):
        m = face == f
        ax, i1, i2 = face_axes[f % 3]
        sign = 1.0 if f < 3 else -1.0
        pts[m, ax] = sign * size[ax] / 2
        pts[m, i1] = u[m, 0] * size[i1]
        pts[m, i2] = u[m, 1] * size[i2]
        nrm[m, ax] = sign
    return pts, nrm


def _sample_capped_tube(r, h, n, rng, hemispheres):
    side, cap = 2 * math.pi * r * h, (2 * math.pi * r * r if hemispheres else math.pi * r * r)
    part = rng.choice(3, size=n, p=np.array([side, cap, cap]) / (side + 2 * cap))
    pts, nrm = np.zeros((n, 3)), np.zeros((n, 3))
    m = part == 0
    th = rng.uniform(0, 2 * math.pi, m.sum())
    pts[m] = np.column_stack([r * np.cos(th), r * np.sin(th), rng.uniform(-h / 2, h / 2, m.sum())])
    nrm[m] = np.column_stack([np.cos(th), np.sin(th), np.zeros(m.sum())])
    for k, sign in ((1, 1.0), (2, -1.0)):
        m = part == k
        if hemispheres:
            u = _unit_vectors(m.sum(), rng)
            u[:, 2] = sign * np.abs(u[:, 2])
            pts[m] = r * u + [0, 0, sign * h / 2]
            nrm[m] = u
        else:
            rad = r * np.sqrt(rng.uniform(0, 1, m.sum()))
            th = rng.uniform(0, 2 * math.pi, m.sum())
            pts[m] = np.column_stack([rad * np.cos(th), rad * np.sin(th), np.full(m.sum(), sign * h / 2)])
            nrm[m] = [0, 0, sign]
    return pts, nrm


def _sample_ellipsoid(abc, n, rng):
    # Map sphere samples onto the ellipsoid and accept each with probability
    # proportional to the local area stretch: exactly uniform by area.
    w = np.array([abc[1] * abc[2], abc[0] * abc[2], abc[0] * abc[1]])
    out_p, out_n, have = [], [], 0
    while have < n:
        u = _unit_vectors(2 * (n - have) + 16, rng)
        stretch = np.linalg.norm(u * w, axis=1) / w.max()
        u = u[rng.uniform(size=len(u)) < stretch]
        p = u * abc
        nn = p / abc ** 2
        out_p.append(p)
        out_n.append(nn / np.linalg.norm(nn, axis=1, keepdims=True))
        have += len(p)
    return np.vstack(out_p)[:n], np.vstack(out_n)[:n]


def _triangle_areas(v, t):
    e1, e2 = v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]]
    return 0.5 * np.linalg.norm(np.cross(e1, e2), axis=1)


def _sample_triangles(v, t, n, rng):
    areas = _triangle_areas(v, t)
    tri = rng.choice(len(t), size=n, p=areas / areas.sum())
    r1, r2 = np.sqrt(rng.uniform(size=n)), rng.uniform(size=n)
    a, b, c = v[t[tri, 0]], v[t[tri, 1]], v[t[tri, 2]]
    pts = (1 - r1)[:, None] * a + (r1 * (1 - r2))[:, None] * b + (r1 * r2)[:, None] * c
    nrm = np.cross(b - a, c - a)
    nrm /= np.maximum(np.linalg.norm(nrm, axis=1, keepdims=True), 1e-300)
    return pts, nrm


def _winding_numbers(v, t, q, chunk=2048):
    """Generalized winding number of a closed triangle mesh at points q (1 inside, 0 outside)."""
    out = np.empty(len(q))
    for s in range(0, len(q), chunk):
        a = v[t[:, 0]][None] - q[s:s + chunk, None]
        b = v[t[:, 1]][None] - q[s:s + chunk, None]
        c = v[t[:, 2]][None] - q[s:s + chunk, None]
        la, lb, lc = (np.linalg.norm(x, axis=2) for x in (a, b, c))
        det = np.einsum("ijk,ijk->ij", a, np.cross(b, c))
        den = (la * lb * lc + np.einsum("ijk,ijk->ij", a, b) * lc
               + np.einsum("ijk,ijk->ij", b, c) * la + np.einsum("ijk,ijk->ij", c, a) * lb)
        out[s:s + chunk] = np.arctan2(det, den).sum(axis=1) / (2 * math.pi)
    return out


def read_obj(path: Path, scale=(1.0, 1.0, 1.0)) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (V, 3) and triangles (F, 3) of a Wavefront OBJ file; polygons are fan-split."""
    verts, tris = [], []
    try:
        lines = Path(path).read_text().splitlines()
    except OSError as e:
        raise ModelError(f"{path}: cannot read mesh: {e}") from None
    for lineno, line in enumerate(lines, 1):
        tok = line.split()
        if not tok:
            continue
        try:
            if tok[0] == "v":
                verts.append([float(x) for x in tok[1:4]])
            elif tok[0] == "f":
                idx = [int(x.split("/")[0]) for x in tok[1:]]
                idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
                tris.extend([idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1))
        except (ValueError, IndexError):
            raise ModelError(f"{path}:{lineno}: cannot parse OBJ line {line!r}") from None
    if not verts or not tris:
        raise ModelError(f"{path}: OBJ file has no vertices or no faces")
    v = np.asarray(verts) * np.asarray(scale, float)
    t = np.asarray(tris, dtype=np.int64)
    if t.min() < 0 or t.max() >= len(v):
        raise ModelError(f"{path}: OBJ face refers to a vertex that does not exist")
    return v, t


def mesh_shape(path: Path, scale, X_OS, convex: bool, name: str = "") -> Shape:
    v, t = read_obj(path, scale)
    if convex:
        hull = ConvexHull(v)
        v = v[np.unique(hull.simplices)]
        hull = ConvexHull(v)
        t = _outward(v, hull.simplices, v.mean(axis=0))
        return Shape("convex", {"vertices": v, "triangles": t, "hull_equations": hull.equations},
                     X_OS, name)
    return Shape("mesh", {"vertices": v, "triangles": t}, X_OS, name)


def _outward(v, t, centre):
    n = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    flip = np.einsum("ij,ij->i", n, v[t[:, 0]] - centre) < 0
    t = t.copy()
    t[flip] = t[flip][:, [0, 2, 1]]
    return t


# --- Drake edge ---------------------------------------------------------------------------------

def load_object(path: str | Path, name: str | None = None) -> ObjectModel:
    """Loads the collision geometry of an SDFormat or URDF model as an ``ObjectModel``.

    ``path`` may be a file path or a ``package://partgrasp_drake/...`` URI. The
    object frame O is the frame of the model's first link; a model of several
    links is taken rigid, in its default configuration, and must be one body: links
    not welded or jointed to one another are refused (``model_checks``). A model is
    parsed once per process, and again when it or one of its meshes changes.
    """
    file = resolve_file(path)
    known = remembered(file)
    if known is None:
        file, plant, scene_graph, instances = parse_model(path)
        meshes, shapes = [], []
        bodies = [plant.get_body(b) for inst in instances for b in plant.GetBodyIndices(inst)]
        bodies = [b for b in bodies if plant.GetCollisionGeometriesForBody(b)]
        if not bodies:
            raise ModelError(f"{path}: the model has no collision geometry")
        context = plant.CreateDefaultContext()
        inspector = scene_graph.model_inspector()
        for body in bodies:
            X_OB = plant.CalcRelativeTransform(context, bodies[0].body_frame(), body.body_frame())
            for gid in plant.GetCollisionGeometriesForBody(body):
                X_OS = (X_OB @ inspector.GetPoseInFrame(gid)).GetAsMatrix4()
                shapes.append(_shape(inspector.GetShape(gid), X_OS, inspector.GetName(gid),
                                     path, meshes))
        known = (tuple(shapes), plant.GetModelInstanceName(instances[0]))
        remember(file, meshes, *known)
    return ObjectModel(name=name or known[1], shapes=list(known[0]), path=file)


def _shape(shape, X_OS, gname: str, path, meshes: list) -> Shape:
    """Our ``Shape`` of a Drake shape (``meshes`` collects the mesh files read)."""
    from pydrake.geometry import (Box as DBox, Capsule, Convex, Cylinder, Ellipsoid, Mesh,
                                  Sphere)

    if isinstance(shape, DBox):
        return Shape("box", {"size": np.array(shape.size())}, X_OS, gname)
    if isinstance(shape, Cylinder):
        return Shape("cylinder", {"radius": shape.radius(), "length": shape.length()}, X_OS,
                     gname)
    if isinstance(shape, Sphere):
        return Shape("sphere", {"radius": shape.radius()}, X_OS, gname)
    if isinstance(shape, Capsule):
        return Shape("capsule", {"radius": shape.radius(), "length": shape.length()}, X_OS,
                     gname)
    if isinstance(shape, Ellipsoid):
        return Shape("ellipsoid", {"a": shape.a(), "b": shape.b(), "c": shape.c()}, X_OS, gname)
    if isinstance(shape, (Mesh, Convex)):
        src = shape.source()
        if not src.is_path() or src.extension().lower() != ".obj":
            raise ModelError(f"{path}: geometry {gname!r}: only OBJ meshes are supported")
        meshes.append(Path(src.path()))
        try:
            return mesh_shape(Path(src.path()), shape.scale3(), X_OS,
                              convex=isinstance(shape, Convex), name=gname)
        except (RuntimeError, ValueError) as e:  # ours, or scipy's QhullError
            first = (str(e).strip().splitlines() or [type(e).__name__])[0]
            raise ModelError(f"{path}: geometry {gname!r}: {first}") from None
    raise ModelError(f"{path}: geometry {gname!r}: unsupported shape {type(shape).__name__} "
                     "(use Box, Cylinder, Sphere, Capsule, Ellipsoid, Mesh or Convex)")
