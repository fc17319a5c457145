"""Generates the novel-object set: ``models/objects/novel/`` and ``examples/novel/objects.yaml``.

Run from the repository root (or anywhere)::

    .venv/bin/python examples/novel/make_objects.py [--check]

Every object is one rigid link built from pieces: boxes, cylinders and capsules
(along x, y or z of the build frame), spheres, ellipsoids and convex meshes (OBJ
files beside the SDF, with vertex normals, declared ``<drake:declare_convex/>``
for collision and used as they are for the visual). Drake's point contact treats
a mesh as its convex hull, so a non-convex shape is a union of convex pieces.
Each piece is both a visual (with a colour) and a collision geometry with
mu = 0.8. Each piece carries the mass of that piece of the object (a can's
liquid included); the link's inertia is the sum of the pieces' solid inertias
(pydrake ``SpatialInertia.Solid*WithMass``; the exact polyhedral inertia for a
convex mesh), shifted to the composite centre of mass and written about it.

Frames: each object is designed in a build frame B (z = 0 on the table, z up, its
rest pose) and then written with its object frame O at the centre of its
axis-aligned bounding box, axes parallel to B. So the naive "centroid" grasp
(top-down at the bounding-box centre, 2 cm below the top) is
``X_OG = [0, 0, h/2 - 0.02]``, rpy (180, 0, yaw) with the fingers closing across
the narrower side.

Resting (the training library's convention, examples/library/README.md): the
objects added with issue 9 stand on small sphere feet (radius 4 mm, centred 4 mm
above the table, sunk into the piece above them) and everything else starts
2 mm above the table: under point contact a flat face on the table touches at
one wandering point, and a body rocks or creeps. The six objects kept from the
first set (thermos, table_lamp, saucepan, stock_pot, jerrycan, flared_vase) are
unchanged; they rest measurably still (examples/novel/evidence.json).

``build_set()`` below is also the record of the hand-designed grasps of every
object on its intended part (``ObjectSpec.grasps``, designed in B;
``ObjectSpec.grasp_X_OG`` gives X_OG as translation in O, Drake roll-pitch-yaw in
degrees and the pre-grasp opening), of the one chosen as the object's
hand-designed ceiling (``ObjectSpec.ceiling``: written to objects.yaml,
simulated by ``check_ceilings.py``), and of why each object is disjoint from the
training library (``ObjectSpec.disjoint``). ``check_objects.py`` simulates all
the grasps. ``--check`` regenerates in memory and fails if a committed file
(SDF, OBJ or objects.yaml) differs or is not generated (nothing is written).
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.multibody.tree import RotationalInertia, SpatialInertia

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # examples/: the shared mesh code
from hull_meshes import hull_mesh, polyhedron_mass_properties  # noqa: E402

OUT_DIR = ROOT / "models" / "objects" / "novel"
OBJECTS_YAML = Path(__file__).resolve().parent / "objects.yaml"
URI_PREFIX = "package://partgrasp_drake/objects/novel/"
MU = 0.8
FOOT_R = 0.004     # sphere feet: radius, centre at z = FOOT_R
LIFT = 0.002       # everything but the feet starts this high above the table
GROUPS = ("easy", "hard", "irregular")

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
_AXIS_RPY = {"x": (0.0, math.pi / 2, 0.0), "y": (-math.pi / 2, 0.0, 0.0), "z": (0.0, 0.0, 0.0)}


@dataclass(frozen=True)
class Part:
    """One piece in the build frame B.

    ``kind``/``dims``: box (lx, ly, lz); cylinder (radius, length) and capsule
    (radius, length of the straight section) along ``axis`` (x, y or z of B);
    sphere (radius,); ellipsoid (a, b, c); convex (vertices as a tuple of (x, y, z)
    in the piece frame, whose origin is ``center`` and which is the centre of the
    vertices' bounding box). Nothing else is rotated. ``mass`` in kg.
    """

    name: str
    kind: str
    dims: tuple
    center: tuple
    mass: float
    rgba: tuple
    axis: str = "z"

    def half_extents(self) -> np.ndarray:
        d = self.dims
        if self.kind == "box":
            return np.array(d, float) / 2
        if self.kind in ("cylinder", "capsule"):
            r, h = d[0], d[1] / 2 + (d[0] if self.kind == "capsule" else 0.0)
            return np.where(np.array(_AXES[self.axis]) > 0, h, r)
        if self.kind == "sphere":
            return np.array([d[0]] * 3, float)
        if self.kind == "ellipsoid":
            return np.array(d, float)
        if self.kind == "convex":
            return np.max(np.abs(np.array(d, float)), axis=0)
        raise ValueError(f"part {self.name}: unknown kind {self.kind!r}")

    def spatial_inertia(self) -> SpatialInertia:
        """About the part's own origin (``center``), expressed in B."""
        d, m = self.dims, self.mass
        if self.kind == "box":
            return SpatialInertia.SolidBoxWithMass(m, *d)
        if self.kind == "cylinder":
            return SpatialInertia.SolidCylinderWithMass(m, d[0], d[1], list(_AXES[self.axis]))
        if self.kind == "capsule":
            return SpatialInertia.SolidCapsuleWithMass(m, d[0], d[1], list(_AXES[self.axis]))
        if self.kind == "sphere":
            return SpatialInertia.SolidSphereWithMass(m, d[0])
        if self.kind == "ellipsoid":
            return SpatialInertia.SolidEllipsoidWithMass(m, *d)
        if self.kind == "convex":
            vol, com, J = polyhedron_mass_properties(*hull_mesh(np.array(d, float)))
            Ic = m / vol * J
            return SpatialInertia.MakeFromCentralInertia(
                m, com, RotationalInertia(Ic[0, 0], Ic[1, 1], Ic[2, 2],
                                          Ic[0, 1], Ic[0, 2], Ic[1, 2]))
        raise ValueError(f"part {self.name}: unknown kind {self.kind!r}")

    def geometry_xml(self, obj_name: str = "", collision: bool = False) -> str:
        d = self.dims
        if self.kind == "box":
            return f"<box><size>{_f(d[0])} {_f(d[1])} {_f(d[2])}</size></box>"
        if self.kind == "cylinder":
            return (f"<cylinder><radius>{_f(d[0])}</radius>"
                    f"<length>{_f(d[1])}</length></cylinder>")
        if self.kind == "capsule":
            return (f"<capsule><radius>{_f(d[0])}</radius>"
                    f"<length>{_f(d[1])}</length></capsule>")
        if self.kind == "sphere":
            return f"<sphere><radius>{_f(d[0])}</radius></sphere>"
        if self.kind == "ellipsoid":
            return (f"<ellipsoid><radii>{_f(d[0])} {_f(d[1])} {_f(d[2])}</radii>"
                    "</ellipsoid>")
        if self.kind == "convex":
            tag = "<drake:declare_convex/>" if collision else ""
            return f"<mesh><uri>{self.obj_file(obj_name)}</uri>{tag}</mesh>"
        raise ValueError(f"part {self.name}: unknown kind {self.kind!r}")

    def obj_file(self, obj_name: str) -> str:
        return f"{obj_name}__{self.name}.obj"


def obj_text(part: Part) -> str:
    v, t = hull_mesh(np.array(part.dims, float))
    fn = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    vn = np.zeros_like(v)
    for k in range(3):
        np.add.at(vn, t[:, k], fn)
    vn /= np.linalg.norm(vn, axis=1, keepdims=True)
    lines = [f"# {part.name}: convex piece, {len(v)} vertices, {len(t)} triangles "
             "(generated by examples/novel/make_objects.py)"]
    lines += [f"v {_f(x)} {_f(y)} {_f(z)}" for x, y, z in v]
    lines += [f"vn {x:.4f} {y:.4f} {z:.4f}" for x, y, z in vn]
    lines += [f"f {a + 1}//{a + 1} {b + 1}//{b + 1} {c + 1}//{c + 1}" for a, b, c in t]
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class Grasp:
    """A hand-designed grasp in B: G's origin ``xyz_B`` and Drake rpy (degrees) of G in B."""

    name: str
    xyz_B: tuple
    rpy_deg: tuple
    width: float


@dataclass
class ObjectSpec:
    name: str
    group: str                 # "easy", "hard" or "irregular"
    description: str           # one line: what it is and its size
    intended_part: str         # which part the set means to be grasped
    parts: list[Part]
    grasps: list[Grasp] = field(default_factory=list)
    #: Why the object is not in the training library (examples/library/README.md).
    disjoint: str = ""
    #: The name of the grasp (in ``grasps``) that is the object's hand-designed ceiling.
    ceiling: str = ""

    # -- derived ---------------------------------------------------------------------------
    def aabb_B(self) -> tuple[np.ndarray, np.ndarray]:
        lo = np.min([np.array(p.center) - p.half_extents() for p in self.parts], axis=0)
        hi = np.max([np.array(p.center) + p.half_extents() for p in self.parts], axis=0)
        return lo, hi

    def p_BO(self) -> np.ndarray:
        """O (the bounding-box centre) in B."""
        lo, hi = self.aabb_B()
        return (lo + hi) / 2

    def size(self) -> np.ndarray:
        lo, hi = self.aabb_B()
        return hi - lo

    def mass(self) -> float:
        return float(sum(p.mass for p in self.parts))

    def inertia_about_com(self):
        """(mass, p_OScm in O, 3x3 rotational inertia about the COM, axes of O)."""
        p_BO = self.p_BO()
        total = SpatialInertia.Zero()
        for p in self.parts:
            # Each part's inertia about its origin Pcen (axes of B = axes of O), shifted
            # to O: the shift vector is p_PcenO = p_BO - p_BPcen.
            total += p.spatial_inertia().Shift(p_BO - np.array(p.center, float))
        com = np.array(total.get_com())
        I_cm = total.Shift(com).CalcRotationalInertia().CopyToFullMatrix3()
        return total.get_mass(), com, I_cm

    def grasp_X_OG(self, g: Grasp) -> dict:
        """The grasp as X_OG: ``{"translation": [...], "rpy_deg": [...], "width": w}``."""
        t = np.array(g.xyz_B, float) - self.p_BO()
        return {"translation": [round(float(v), 6) for v in t],
                "rpy_deg": [float(a) for a in g.rpy_deg], "width": float(g.width)}

    def ceiling_grasp(self) -> Grasp:
        (g,) = [g for g in self.grasps if g.name == self.ceiling]
        return g

    def centroid_grasp_X_OG(self) -> dict:
        """Top-down at the bounding-box centre, 2 cm below the top, 110 mm open, closing
        across the narrower horizontal side of the box (x_G along it)."""
        sx, sy, sz = self.size()
        yaw = 0.0 if sx <= sy else 90.0
        return {"translation": [0.0, 0.0, round(float(sz / 2 - 0.02), 6)],
                "rpy_deg": [180.0, 0.0, yaw], "width": 0.110}


def _f(v: float) -> str:
    s = f"{float(v):.6f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def _rgba(c) -> str:
    return " ".join(_f(v) for v in c)


def sdf_text(spec: ObjectSpec) -> str:
    mass, com, I = spec.inertia_about_com()
    if not np.all(np.linalg.eigvalsh(I) > 0):
        raise ValueError(f"{spec.name}: inertia is not positive definite")
    p_BO = spec.p_BO()
    size = spec.size()
    lines = [
        '<?xml version="1.0"?>',
        f"<!-- Novel object ({spec.group}): {spec.description}",
        f"     Bounding box {size[0] * 100:.1f} x {size[1] * 100:.1f} x "
        f"{size[2] * 100:.1f} cm, mass {mass:.3f} kg.",
        f"     Intended part: {spec.intended_part}",
        "     Object frame O at the centre of the bounding box, z up.",
        "     Generated by examples/novel/make_objects.py: edit that, not this file. -->",
        '<sdf version="1.9">',
        f'  <model name="{spec.name}">',
        '    <link name="body">',
        "      <inertial>",
        f"        <pose>{_f(com[0])} {_f(com[1])} {_f(com[2])} 0 0 0</pose>",
        f"        <mass>{_f(mass)}</mass>",
        "        <inertia>"
        f"<ixx>{I[0, 0]:.6e}</ixx><iyy>{I[1, 1]:.6e}</iyy><izz>{I[2, 2]:.6e}</izz>"
        f"<ixy>{I[0, 1]:.6e}</ixy><ixz>{I[0, 2]:.6e}</ixz><iyz>{I[1, 2]:.6e}</iyz>"
        "</inertia>",
        "      </inertial>",
    ]
    for p in spec.parts:
        c = np.array(p.center, float) - p_BO
        r = _AXIS_RPY[p.axis] if p.kind in ("cylinder", "capsule") else (0, 0, 0)
        pose = (f"<pose>{_f(c[0])} {_f(c[1])} {_f(c[2])} "
                f"{_f(r[0])} {_f(r[1])} {_f(r[2])}</pose>")
        lines += [
            f'      <visual name="{p.name}_visual">',
            f"        {pose}",
            f"        <geometry>{p.geometry_xml(spec.name, False)}</geometry>",
            f"        <material><diffuse>{_rgba(p.rgba)}</diffuse></material>",
            "      </visual>",
            f'      <collision name="{p.name}">',
            f"        {pose}",
            f"        <geometry>{p.geometry_xml(spec.name, True)}</geometry>",
            "        <drake:proximity_properties>",
            f"          <drake:mu_dynamic>{_f(MU)}</drake:mu_dynamic>",
            f"          <drake:mu_static>{_f(MU)}</drake:mu_static>",
            "        </drake:proximity_properties>",
            "      </collision>",
        ]
    lines += ["    </link>", "  </model>", "</sdf>", ""]
    return "\n".join(lines)


def files_of(spec: ObjectSpec) -> dict[str, str]:
    """File name (in ``OUT_DIR``) -> text of everything one object needs."""
    out = {f"{spec.name}.sdf": sdf_text(spec)}
    for p in spec.parts:
        if p.kind == "convex":
            out[p.obj_file(spec.name)] = obj_text(p)
    return out


# --- objects.yaml -----------------------------------------------------------------------------

def _num(v: float, nd: int = 6) -> str:
    s = _f(round(float(v), nd))
    return s if "." in s else s + ".0"


def ceiling_yaml(spec: ObjectSpec) -> str:
    g = spec.grasp_X_OG(spec.ceiling_grasp())
    xyz = ", ".join(_num(v) for v in g["translation"])
    rpy = ", ".join(_num(v, 3) for v in g["rpy_deg"])
    return f"{{xyz: [{xyz}], rpy_deg: [{rpy}], width: {_num(g['width'], 4)}}}"


YAML_HEADER = """\
# Novel objects for `partgrasp evaluate --objects examples/novel/objects.yaml`: {n} household
# shapes of our own, in three groups, disjoint from the training library
# (examples/library/README.md: its families and parameter ranges); none is one of the
# proof-of-concept objects (examples/poc/demos.yaml: upright cylinders r 3.4-3.6 cm x
# 10/16/24 cm and a 5 x 8 x 12 cm box). Every object is either of a kind the library does
# not have or outside the library's ranges for its kind; "disjoint" below says which.
# Models: models/objects/novel/ (single rigid links of primitives and convex meshes, mu 0.8,
# frame O at the centre of the bounding box, z up). Generated, with this file, by
# examples/novel/make_objects.py: edit that, not this file.
#
# easy ({n_easy}): isolated upright shapes narrower than 9 cm, grasped from above at the top
#   centre or from the side.
# hard ({n_hard}): wider than the 110 mm opening (body or footprint > 12 cm in every horizontal
#   direction), with a handle, neck, column or bar to take: the naive centroid grasp
#   (top-down at the bounding-box centre, 2 cm below the top, 110 mm open, closing across the
#   narrower side) collides or closes on nothing; a part must be chosen.
# irregular ({n_irr}): random convex blobs (hulls of random points, proportions outside the
#   library's pebbles), unions of random convex primitives, and "real-looking" unions of
#   convex pieces (a toy duck, a trigger sprayer).
#
# ceiling: the hand-designed grasp of the object (X_OG: xyz in metres and Drake roll-pitch-yaw
#   in degrees of the gripper frame G in O; width: the pre-grasp opening in metres) that
#   succeeded 10/10 in simulation at --pad-friction 0.5 over the evaluation's placements
#   (seed 0, trials 0-9): examples/novel/check_ceilings.py, results in ceilings.json.
#   The planners are not told it: it is the bar for them.
#
# name            size (cm)            mass
"""


def objects_yaml_text(specs) -> str:
    counts = {g: sum(s.group == g for s in specs) for g in GROUPS}
    lines = [YAML_HEADER.format(n=len(specs), n_easy=counts["easy"], n_hard=counts["hard"],
                                n_irr=counts["irregular"]).rstrip("\n")]
    for group in GROUPS:
        lines.append(f"# -- {group} " + "-" * (88 - len(group)))
        for s in (s for s in specs if s.group == group):
            sx, sy, sz = s.size() * 100
            lines.append(f"# {s.name:15s} {sx:5.1f} x {sy:5.1f} x {sz:5.1f}  {s.mass():.3f} kg")
            for label, text in (("what", s.description), ("part", s.intended_part),
                                ("disjoint", s.disjoint)):
                lines += _wrap(f"{label}: {text}", "#     ", "#       ")
    lines.append("objects:")
    for group in GROUPS:
        for s in (s for s in specs if s.group == group):
            lines += [f"  - name: {s.name}",
                      f"    model: {URI_PREFIX}{s.name}.sdf",
                      f"    group: {s.group}",
                      f"    ceiling: {ceiling_yaml(s)}"]
    return "\n".join(lines) + "\n"


def _wrap(text: str, first: str, rest: str, width: int = 96) -> list[str]:
    out, line = [], first
    for word in text.split():
        if len(line) + len(word) + 1 > width and line.strip("# "):
            out.append(line.rstrip())
            line = rest
        line += word + " "
    out.append(line.rstrip())
    return out


# --- piece helpers (build frame B) ------------------------------------------------------------
# Colours
RED, WHITE, SILVER = (0.80, 0.10, 0.12, 1), (0.95, 0.95, 0.93, 1), (0.75, 0.76, 0.78, 1)
GREEN, BLUE, ORANGE = (0.20, 0.60, 0.25, 1), (0.20, 0.35, 0.75, 1), (0.95, 0.55, 0.15, 1)
BLACK, GLASS, YELLOW = (0.12, 0.12, 0.13, 1), (0.55, 0.75, 0.80, 1), (0.95, 0.85, 0.30, 1)
STEEL, CREAM = (0.55, 0.57, 0.60, 1), (0.95, 0.90, 0.75, 1)
WOOD, PURPLE, DARK_GREEN = (0.60, 0.40, 0.25, 1), (0.50, 0.25, 0.60, 1), (0.10, 0.30, 0.15, 1)
PALETTE = [RED, WHITE, SILVER, GREEN, BLUE, ORANGE, YELLOW, STEEL, CREAM, WOOD, PURPLE]


def _cyl(name, r, z0, z1, mass, rgba, x=0.0, y=0.0):
    """A vertical cylinder of radius r from height z0 to z1 (in B), axis at (x, y)."""
    return Part(name, "cylinder", (r, z1 - z0), (x, y, (z0 + z1) / 2), mass, rgba)


def _hcyl(name, r, axis, a0, a1, c, mass, rgba, kind="cylinder"):
    """A horizontal cylinder (or capsule) along ``axis`` (x or y) from a0 to a1; ``c`` = the
    other two coordinates: (y, z) for x, (x, z) for y."""
    L = a1 - a0 - (2 * r if kind == "capsule" else 0.0)
    m = (a0 + a1) / 2
    center = (m, c[0], c[1]) if axis == "x" else (c[0], m, c[1])
    return Part(name, kind, (r, L), center, mass, rgba, axis)


def _box(name, x0, x1, y0, y1, z0, z1, mass, rgba):
    return Part(name, "box", (x1 - x0, y1 - y0, z1 - z0),
                ((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2), mass, rgba)


def _convex(name, points, mass, rgba):
    """A convex piece: the hull of ``points`` (in B); its origin is put at its bbox centre."""
    pts = np.asarray(points, float)
    c = (pts.min(axis=0) + pts.max(axis=0)) / 2
    v, _ = hull_mesh(pts - c)
    v = np.round(v, 6)
    return Part(name, "convex", tuple(map(tuple, v.tolist())), tuple(float(x) for x in c),
                mass, rgba)


def _ring(r, z, n=24, x=0.0, y=0.0, phase_deg=0.0, ry=None):
    """n points on a horizontal circle (or ellipse of semi-axes r, ry) at height z."""
    th = np.radians(phase_deg) + 2 * np.pi * np.arange(n) / n
    ry = r if ry is None else ry
    return np.column_stack([x + r * np.cos(th), y + ry * np.sin(th), np.full(n, z)])


def _profile(rz, n=24, phase_deg=0.0):
    """Rings (r, z) stacked: the points of a solid of revolution about z of B."""
    return np.vstack([_ring(r, z, n, phase_deg=phase_deg) for r, z in rz])


def _tube(p0, p1, r0, r1, n=12):
    """Points of a slanted round bar (a frustum) from p0 (radius r0) to p1 (radius r1)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    a = (p1 - p0) / np.linalg.norm(p1 - p0)
    u = np.cross(a, [0.0, 1.0, 0.0] if abs(a[1]) < 0.9 else [1.0, 0.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(a, u)
    th = 2 * np.pi * np.arange(n) / n
    circle = np.outer(np.cos(th), u) + np.outer(np.sin(th), v)
    return np.vstack([p0 + r0 * circle, p1 + r1 * circle])


def _feet(dx, dy, r, mass, rgba):
    """Four small spheres of radius r resting on z = 0 at (+-dx, +-dy), to be sunk into a
    flat bottom that starts a few mm above z = 0. Under Drake's point contact a flat
    face on the table touches at a single, wandering point, and a wide box creeps
    (1 cm in 4 s measured for this jerrycan): four feet give four steady contacts."""
    return [Part(f"foot_{i}", "sphere", (r,), (sx * dx, sy * dy, r), mass / 4, rgba)
            for i, (sx, sy) in enumerate(((1, 1), (-1, 1), (-1, -1), (1, -1)))]


def _feet_at(xy, rgba=BLACK, mass=0.002):
    """Sphere feet (radius ``FOOT_R``, bottoms on the table) at the given (x, y)."""
    return [Part(f"foot_{i}", "sphere", (FOOT_R,), (float(x), float(y), FOOT_R), mass, rgba)
            for i, (x, y) in enumerate(xy)]


def _ring_feet(r, n=4, x=0.0, y=0.0, phase_deg=45.0, rgba=BLACK):
    a = np.radians(phase_deg + 360.0 / n * np.arange(n))
    return _feet_at(np.column_stack([x + r * np.cos(a), y + r * np.sin(a)]), rgba)


def _side(z, azimuth_deg=0.0, width=0.09, name="side", x=0.0, y=0.0):
    """A side grasp on a vertical axis through (x, y) of B at height z: the gripper
    comes from azimuth ``azimuth_deg`` (0 = from +x of B) toward the axis, y of G up,
    fingers closing horizontally (the PoC demos' side grasps, rpy (90, 0, -90))."""
    return Grasp(name, (x, y, z), (90.0, 0.0, azimuth_deg - 90.0), width)


def _top(x, y, z, yaw_deg=0.0, width=0.09, name="top"):
    """A top-down grasp (z of G down) with G at (x, y, z) in B, x of G at ``yaw_deg``."""
    return Grasp(name, (x, y, z), (180.0, 0.0, yaw_deg), width)


def _grasp(name, xyz, x_axis, z_axis, width):
    """A grasp from G's closing direction ``x_axis`` and approach direction ``z_axis`` in B."""
    x, z = np.asarray(x_axis, float), np.asarray(z_axis, float)
    x, z = x / np.linalg.norm(x), z / np.linalg.norm(z)
    if abs(x @ z) > 1e-9:
        raise ValueError(f"grasp {name}: closing and approach directions are not orthogonal")
    R = np.column_stack([x, np.cross(z, x), z])
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if math.hypot(R[0, 0], R[1, 0]) < 1e-9:  # closing vertically: all the yaw into roll
        roll, yaw = math.atan2(-R[1, 2], R[1, 1]), 0.0
    else:
        roll, yaw = math.atan2(R[2, 1], R[2, 2]), math.atan2(R[1, 0], R[0, 0])
    rpy = tuple(round(math.degrees(a), 3) + 0.0 for a in (roll, pitch, yaw))
    return Grasp(name, tuple(xyz), rpy, width)


# --- random shapes (the irregular group) ------------------------------------------------------
SEED = 20250109   # the irregular group's draws: numpy.random.default_rng(SEED + k)
BLOB_DENSITY = 700.0   # kg/m^3 (a hard plastic or wood), for the random blobs


def _dome_blob(rng, a, b, c, n=48):
    """Points of a pebble-like blob: n random points on the upper half of an ellipsoid of
    semi-axes (a, b, c) (radii x 0.85-1.0), over a flat elliptic base (0.95 a, 0.95 b) at
    z = LIFT (the library's pebble recipe, examples/library/make_library.py, at other sizes)."""
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    pts = u * np.array([a, b, c]) * rng.uniform(0.85, 1.0, size=(n, 1))
    pts[:, 2] = np.abs(pts[:, 2])
    base = _ring(0.95 * a, 0.0, 12, ry=0.95 * b)
    pts = np.vstack([pts, base])
    pts[:, 2] += LIFT
    return np.round(pts, 5)


def _blob_body(points, rgba) -> Part:
    """The hull of ``points`` as one convex piece of density ``BLOB_DENSITY``."""
    body = _convex("hull", np.round(points, 5), 0.0, rgba)
    vol = polyhedron_mass_properties(*hull_mesh(np.array(body.dims)))[0]
    return Part(body.name, body.kind, body.dims, body.center, round(BLOB_DENSITY * vol, 4), rgba)


def _cut_blob(rng, a, b, c, n=48, cut=0.6):
    """Points of a blob with upright sides: n random points on a whole ellipsoid of
    semi-axes (a, b, c) (radii x 0.85-1.0), those below ``-cut * c`` pressed onto that
    plane (a flat base), shifted to stand at z = LIFT: its widest band is ``cut * c`` up."""
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    pts = u * np.array([a, b, c]) * rng.uniform(0.85, 1.0, size=(n, 1))
    pts = np.vstack([pts, _ring(0.8 * a, -cut * c, 12, ry=0.8 * b)])
    pts[:, 2] = np.maximum(pts[:, 2], -cut * c) + cut * c + LIFT
    return np.round(pts, 5)


def _random_union(rng, k):
    """A union of random convex primitives: a base (box or upright cylinder, on four
    feet) and ``k`` more pieces (box, sphere, ellipsoid, upright or lying cylinder,
    capsule) of random sizes, each centred on a random point of the pieces before it,
    all masses from one density. Returns (parts, description)."""
    rho = float(rng.uniform(300, 600))
    parts, words = [], []
    if rng.uniform() < 0.5:
        sx, sy, h = rng.uniform(0.045, 0.075), rng.uniform(0.045, 0.075), rng.uniform(0.04, 0.08)
        parts.append(_box("base", -sx / 2, sx / 2, -sy / 2, sy / 2, LIFT, h,
                          rho * sx * sy * (h - LIFT), PALETTE[int(rng.integers(len(PALETTE)))]))
        foot = (0.35 * sx, 0.35 * sy)
        words.append(f"box {sx * 100:.1f} x {sy * 100:.1f} x {h * 100:.1f}")
    else:
        r, h = rng.uniform(0.025, 0.038), rng.uniform(0.04, 0.08)
        parts.append(_cyl("base", r, LIFT, h, rho * math.pi * r * r * (h - LIFT),
                          PALETTE[int(rng.integers(len(PALETTE)))]))
        foot = (0.5 * r, 0.5 * r)
        words.append(f"cylinder r {r * 100:.1f} x {h * 100:.1f}")
    for i in range(k):
        prev = parts[int(rng.integers(len(parts)))]
        he = prev.half_extents()
        # a point on the previous piece's top half, toward a random side
        c = np.array(prev.center) + he * np.array([rng.uniform(-1, 1), rng.uniform(-1, 1),
                                                   rng.uniform(0.3, 1.0)])
        kind = ["box", "sphere", "ellipsoid", "cylinder", "hcyl", "capsule"][int(rng.integers(6))]
        col = PALETTE[int(rng.integers(len(PALETTE)))]
        name = f"piece_{i}"
        if kind == "box":
            d = rng.uniform(0.02, 0.05, 3)
            p = Part(name, "box", tuple(float(v) for v in d), tuple(c), rho * float(np.prod(d)),
                     col)
            words.append(f"box {d[0] * 100:.1f} x {d[1] * 100:.1f} x {d[2] * 100:.1f}")
        elif kind == "sphere":
            r = rng.uniform(0.012, 0.025)
            p = Part(name, "sphere", (r,), tuple(c), rho * 4 / 3 * math.pi * r ** 3, col)
            words.append(f"sphere r {r * 100:.1f}")
        elif kind == "ellipsoid":
            d = rng.uniform(0.010, 0.030, 3)
            p = Part(name, "ellipsoid", tuple(float(v) for v in d), tuple(c),
                     rho * 4 / 3 * math.pi * float(np.prod(d)), col)
            words.append(f"ellipsoid {d[0] * 100:.1f}/{d[1] * 100:.1f}/{d[2] * 100:.1f}")
        elif kind == "cylinder":
            r, L = rng.uniform(0.010, 0.025), rng.uniform(0.02, 0.05)
            p = Part(name, "cylinder", (r, L), tuple(c), rho * math.pi * r * r * L, col)
            words.append(f"upright cylinder r {r * 100:.1f} x {L * 100:.1f}")
        else:
            r, L = rng.uniform(0.008, 0.018), rng.uniform(0.03, 0.07)
            axis = "x" if rng.uniform() < 0.5 else "y"
            vol = math.pi * r * r * L + (4 / 3 * math.pi * r ** 3 if kind == "capsule" else 0)
            p = Part(name, "cylinder" if kind == "hcyl" else "capsule", (r, L), tuple(c),
                     rho * vol, col, axis)
            words.append(f"{'lying cylinder' if kind == 'hcyl' else 'capsule'} along {axis} "
                         f"r {r * 100:.1f} x {L * 100:.1f}")
        parts.append(p)
    # nothing below the base's bottom
    lo = min(float(np.array(p.center)[2] - p.half_extents()[2]) for p in parts)
    if lo < LIFT - 1e-9:
        raise ValueError("a random piece reaches below the base")
    parts = [Part(p.name, p.kind, p.dims, tuple(round(float(v), 5) for v in p.center),
                  round(p.mass, 5), p.rgba, p.axis) for p in parts]
    parts += _feet_at([(sx * foot[0], sy * foot[1]) for sx, sy in ((1, 1), (-1, 1), (-1, -1),
                                                                 (1, -1))])
    return parts, ", ".join(words)


def build_set() -> list[ObjectSpec]:
    objs = []
    add = objs.append

    # ==== easy: isolated upright household shapes =============================================
    add(ObjectSpec(
        "thermos", "easy",
        "vacuum flask: body r 3.5 cm x 18 cm, cup-lid r 3.7 cm x 4.5 cm on top (22.5 cm tall)",
        "a long cylinder section seen from the side, G at mid-body",
        [_cyl("body", 0.035, 0.0, 0.18, 0.50, BLUE),
         _cyl("cup_lid", 0.037, 0.18, 0.225, 0.08, BLACK)],
        [_side(0.09, 0.0, 0.09, "side_mid_body"), _top(0, 0, 0.205, 0, 0.09, "top_lid")],
        disjoint="kept from the first set: 22.5 cm tall, beyond every can (h <= 20 cm); as a "
                 "jar, its body (18 cm) and lid (4.5 cm) are beyond the jar's (<= 15 and "
                 "<= 2.5 cm)",
        ceiling="side_mid_body"))

    add(ObjectSpec(
        "wine_bottle", "easy",
        "wine bottle: body r 3.7 cm x 12.3 cm, rounded (ogive) shoulder 3.3 cm, long neck "
        "r 1.45 cm x 6.8 cm, lip r 1.65 cm (24 cm tall)",
        "the body band seen from the side, G at 6.5 cm height",
        [_cyl("body", 0.037, LIFT, 0.125, 0.30, DARK_GREEN),
         _convex("shoulder", _profile([(0.0145 + 0.0225 * math.cos(math.pi / 2 * t),
                                        0.125 + 0.033 * t) for t in np.linspace(0, 1, 6)]),
                 0.06, DARK_GREEN),
         _cyl("neck", 0.0145, 0.156, 0.226, 0.05, DARK_GREEN),
         _cyl("lip", 0.0165, 0.226, 0.240, 0.01, RED),
         *_ring_feet(0.026)],
        [_side(0.065, 0.0, 0.095, "side_body"), _top(0, 0, 0.228, 0, 0.06, "top_neck")],
        disjoint="a bottle with a 6.8 cm neck (library bottles: 2-5 cm) and a rounded "
                 "shoulder (library: conical frusta)",
        ceiling="side_body"))

    hex_R, lid_R = 0.036 / math.cos(math.pi / 6), 0.038 / math.cos(math.pi / 6)
    add(ObjectSpec(
        "hex_tin", "easy",
        "hexagonal tea tin: prism 7.2 cm across the flats x 11 cm, hexagonal lid 7.6 cm "
        "across the flats x 2 cm (13.2 cm tall)",
        "the lid from above, closing across two flats, G 1.5 cm below the top",
        [_convex("body", np.vstack([_ring(hex_R, LIFT, 6), _ring(hex_R, 0.112, 6)]), 0.22,
                 SILVER),
         _convex("lid", np.vstack([_ring(lid_R, 0.112, 6), _ring(lid_R, 0.132, 6)]), 0.04,
                 RED),
         *_ring_feet(0.024)],
        [_top(0, 0, 0.117, 90.0, 0.095, "top_lid_across_flats"),
         _side(0.06, 0.0, 0.095, "side_across_flats")],
        disjoint="a hexagonal prism: the library's containers are round (cans, jars) or "
                 "rectangular (boxes)",
        ceiling="top_lid_across_flats"))

    gable = [(sx * 0.0375, sy * 0.0375, 0.175) for sx in (-1, 1) for sy in (-1, 1)]
    gable += [(0.0, sy * 0.0375, 0.200) for sy in (-1, 1)]
    add(ObjectSpec(
        "gable_carton", "easy",
        "milk carton: 7.5 x 7.5 x 17.3 cm box with a gable top (2.5 cm) and a sealed fin "
        "(21.2 cm tall)",
        "the box's flat faces from the side, G at 9 cm height",
        [_box("box", -0.0375, 0.0375, -0.0375, 0.0375, LIFT, 0.175, 0.40, WHITE),
         _convex("gable", gable, 0.02, WHITE),
         _box("fin", -0.003, 0.003, -0.0375, 0.0375, 0.198, 0.212, 0.005, BLUE),
         *_feet_at([(sx * 0.026, sy * 0.026) for sx in (-1, 1) for sy in (-1, 1)])],
        [_side(0.09, 0.0, 0.095, "side_faces"), _top(0, 0, 0.185, 90.0, 0.095, "top_gable")],
        disjoint="a 7.5 cm square section: wider than the library's tall boxes (x <= 7 cm), "
                 "taller than its cubes (<= 8 cm), narrower than its cartons (y >= 15 cm); "
                 "no gable tops in the library",
        ceiling="side_faces"))

    add(ObjectSpec(
        "tumbler", "easy",
        "drinking tumbler (solid, with its drink): frustum r 3 cm at the bottom widening to "
        "r 4.2 cm at the top, 13 cm tall",
        "the rim band from above, G 1.5 cm below the top",
        [_convex("body", _profile([(0.030, LIFT), (0.042, 0.13)], 28), 0.30, GLASS),
         *_ring_feet(0.020)],
        [_top(0, 0, 0.115, 0.0, 0.10, "top_rim"), _side(0.07, 0.0, 0.095, "side_mid")],
        disjoint="widens upward (library jugs narrow upward, cans and jars are straight)",
        ceiling="top_rim"))

    add(ObjectSpec(
        "pepper_grinder", "easy",
        "waisted pepper grinder: frustum r 2.9 -> 2.0 cm (5.3 cm), frustum r 2.0 -> 2.9 cm "
        "(9.5 cm), dome cap and knob (18.3 cm tall)",
        "the upper body from the side (it widens upward), G at 11.5 cm height",
        [_convex("base", _profile([(0.029, LIFT), (0.020, 0.055)]), 0.12, WOOD),
         _convex("upper", _profile([(0.020, 0.055), (0.029, 0.150)]), 0.15, WOOD),
         Part("dome", "ellipsoid", (0.029, 0.029, 0.022), (0.0, 0.0, 0.150), 0.04, WOOD),
         Part("knob", "sphere", (0.008,), (0.0, 0.0, 0.175), 0.005, BLACK),
         *_ring_feet(0.020)],
        [_side(0.115, 0.0, 0.085, "side_upper"), _top(0, 0, 0.160, 0.0, 0.085, "top_dome")],
        disjoint="a waisted (hourglass) profile: no library family narrows in the middle",
        ceiling="side_upper"))

    add(ObjectSpec(
        "spice_jar", "easy",
        "square glass spice jar: 4.5 x 4.5 x 9.8 cm with a round cap r 2 cm x 2 cm "
        "(12 cm tall)",
        "the flat faces from the side, G at 5 cm height",
        [_box("body", -0.0225, 0.0225, -0.0225, 0.0225, LIFT, 0.10, 0.13, GLASS),
         _cyl("cap", 0.020, 0.10, 0.12, 0.01, RED),
         *_feet_at([(sx * 0.015, sy * 0.015) for sx in (-1, 1) for sy in (-1, 1)])],
        [_side(0.05, 0.0, 0.07, "side_faces"), _top(0, 0, 0.11, 0.0, 0.07, "top_cap")],
        disjoint="a 4.5 cm square section under 10 cm: smaller than the library's cubes "
                 "(>= 5 cm) and narrower than its tall boxes (y >= 6 cm); a box with a cap",
        ceiling="side_faces"))

    ell = np.vstack([_ring(0.040, LIFT, 32, ry=0.022), _ring(0.040, 0.150, 32, ry=0.022),
                     _ring(0.020, 0.170, 32, ry=0.014)])
    add(ObjectSpec(
        "soap_bottle", "easy",
        "dish-soap bottle: elliptic section 8 x 4.4 cm, 15 cm, tapering to 4 x 2.8 cm at "
        "17 cm, flip cap r 1.2 cm (19 cm tall)",
        "the broad faces from the side (approach along the long axis), G at 7.5 cm height",
        [_convex("body", ell, 0.32, YELLOW),
         _cyl("cap", 0.012, 0.168, 0.19, 0.01, WHITE),
         *_feet_at([(sx * 0.025, sy * 0.010) for sx in (-1, 1) for sy in (-1, 1)])],
        [_side(0.075, 0.0, 0.07, "side_broad"), _top(0, 0, 0.135, 90.0, 0.07, "top_broad")],
        disjoint="an elliptic cross-section (library bottles and cans are round)",
        ceiling="side_broad"))

    bowl = _profile([(0.012, 0.075), (0.030, 0.085), (0.038, 0.10), (0.040, 0.15)], 28)
    add(ObjectSpec(
        "goblet", "easy",
        "stemmed goblet (bowl solid, with its drink): foot r 3.5 cm, stem r 0.6 cm x 7 cm, "
        "bowl r 4 cm x 7.5 cm (15 cm tall)",
        "the bowl's rim band from above, G 1.5 cm below the top",
        [_cyl("foot", 0.035, LIFT, 0.008, 0.05, GLASS),
         _cyl("stem", 0.006, 0.008, 0.080, 0.02, GLASS),
         _convex("bowl", bowl, 0.15, GLASS),
         *_ring_feet(0.028)],
        [_top(0, 0, 0.135, 0.0, 0.10, "top_bowl"), _side(0.125, 0.0, 0.10, "side_bowl")],
        disjoint="a stemmed glass: no library family has a stem",
        ceiling="top_bowl"))

    add(ObjectSpec(
        "traffic_cone", "easy",
        "toy traffic cone: square base 8.6 x 8.6 x 1 cm, cone r 4 cm -> 0.8 cm, 17 cm tall",
        "the cone from the side at 8 cm height (r 2.6 cm)",
        [_box("base", -0.043, 0.043, -0.043, 0.043, LIFT, 0.012, 0.08, ORANGE),
         _convex("cone", _profile([(0.040, 0.012), (0.008, 0.170)]), 0.10, ORANGE),
         *_feet_at([(sx * 0.033, sy * 0.033) for sx in (-1, 1) for sy in (-1, 1)])],
        [_side(0.08, 0.0, 0.075, "side_cone"), _top(0, 0, 0.15, 0.0, 0.06, "top_tip")],
        disjoint="a cone on a plate: no library family",
        ceiling="side_cone"))

    # ==== hard: a part must be chosen =========================================================
    add(ObjectSpec(
        "table_lamp", "hard",
        "table lamp: steel base r 7.5 cm x 2 cm, column r 3.4 cm x 13 cm, drum shade "
        "r 7.5 cm x 7 cm (15 cm wide, 22 cm tall)",
        "the column (a ~7 cm vertical cylinder) seen from the side, G at 8.5 cm height; "
        "the shade (15 cm) does not fit the 11 cm opening",
        [_cyl("base", 0.075, 0.0, 0.02, 0.32, STEEL),
         _cyl("column", 0.034, 0.02, 0.15, 0.14, CREAM),
         _cyl("shade", 0.075, 0.15, 0.22, 0.08, WHITE)],
        [_side(0.085, 0.0, 0.09, "side_column")],
        disjoint="kept from the first set: no lamps in the library",
        ceiling="side_column"))

    add(ObjectSpec(
        "saucepan", "hard",
        "lidded saucepan: body r 9 cm x 8.5 cm, flat lid r 9.3 cm x 1 cm (no knob: one rigid "
        "link would lift by it), straight box handle 4.5 x 3 cm in section sticking out "
        "12 cm (30 x 19 cm footprint, 9.5 cm tall); light (thin aluminium): at 0.26 kg grasps "
        "beyond 8 cm along the handle (15 cm from the centre of mass) rotated out",
        "the handle's top (a ~4.5 cm-wide box seen from above, like the PoC pinch), "
        "G 4 cm out from the pot wall, closing across the handle",
        [_cyl("pot", 0.09, 0.0, 0.085, 0.12, SILVER),
         _cyl("lid", 0.093, 0.085, 0.095, 0.04, GLASS),
         _box("handle", 0.085, 0.21, -0.0225, 0.0225, 0.055, 0.085, 0.045, BLACK)],
        [_top(0.13, 0.0, 0.07, 90.0, 0.07, "pinch_handle")],
        disjoint="kept from the first set: a lidded pot body (8.5 cm, taller than any pan's "
                 "4-7 cm) with one straight handle 4.5 x 3 cm in section (pans: flat handles "
                 "2.4-3.2 x 1.0-1.4 cm or round r <= 1.3 cm; pots: two loop handles)",
        ceiling="pinch_handle"))

    add(ObjectSpec(
        "stock_pot", "hard",
        "lidded stock pot: body r 8 cm x 13 cm, flat lid r 8.3 cm x 1 cm (no knob), two box "
        "side handles 5 cm wide x 3 cm thick sticking out 4 cm (24 x 17 cm footprint); light "
        "(thin aluminium): at 0.35 kg a planner's grasp tilted 10 deg rotated out",
        "a side handle's top (a ~5 cm-wide box seen from above, like the PoC pinch), "
        "closing across it tangentially; or pinched between its top and bottom faces by a "
        "gripper coming in level, along the pot's tangent",
        [_cyl("pot", 0.08, 0.0, 0.13, 0.18, SILVER),
         _cyl("lid", 0.083, 0.13, 0.14, 0.06, SILVER),
         _box("handle_pos", 0.075, 0.12, -0.025, 0.025, 0.09, 0.12, 0.025, BLACK),
         _box("handle_neg", -0.12, -0.075, -0.025, 0.025, 0.09, 0.12, 0.025, BLACK)],
        [_top(0.10, 0.0, 0.105, 90.0, 0.07, "pinch_handle_pos"),
         _top(-0.10, 0.0, 0.105, 90.0, 0.07, "pinch_handle_neg"),
         _grasp("level_pinch_handle_pos", (0.10, 0.0, 0.105), (0, 0, -1), (0, -1, 0), 0.055)],
        disjoint="kept from the first set: side tab handles (library pots have loop bars; "
                 "README: no stock pots with tab handles), body and lid 0.24 kg (library "
                 "pots 0.12-0.20 kg)",
        ceiling="level_pinch_handle_pos"))

    add(ObjectSpec(
        "jerrycan", "hard",
        "water jerrycan: body 19 x 12.5 x 15 cm on four small feet, neck r 3.2 cm x 4 cm and "
        "screw cap r 3.5 cm x 2.5 cm off-centre (5.5 cm toward one end), 21.8 cm tall",
        "the neck and cap (a ~7 cm cylinder top seen from above, like the PoC top-down "
        "grasps), G 2 cm below the cap's top",
        [_box("body", -0.095, 0.095, -0.0625, 0.0625, 0.003, 0.153, 0.28, GREEN),
         _cyl("neck", 0.032, 0.153, 0.193, 0.03, GREEN, x=0.055),
         _cyl("cap", 0.035, 0.193, 0.218, 0.02, BLACK, x=0.055),
         *_feet(0.08, 0.0475, 0.005, 0.01, BLACK)],
        [_top(0.055, 0.0, 0.198, 0.0, 0.09, "top_cap_along"),
         _top(0.055, 0.0, 0.198, 90.0, 0.09, "top_cap_across")],
        disjoint="kept from the first set: a 19 x 12.5 x 15 cm body is outside every box "
                 "proportion of the library, and no library object has an off-centre neck",
        ceiling="top_cap_along"))

    add(ObjectSpec(
        "flared_vase", "hard",
        "glass vase: round body r 7 cm on a foot r 4.5 cm, neck r 3.4 cm, flared lip "
        "r 7 cm x 1.2 cm at the top (14 cm wide, 21.2 cm tall)",
        "the neck (a ~7 cm vertical cylinder) seen from the side, G at 16.5 cm height; "
        "the 14 cm lip does not fit the 11 cm opening",
        [_cyl("foot", 0.045, 0.0, 0.015, 0.08, GLASS),
         Part("belly", "sphere", (0.07,), (0.0, 0.0, 0.075), 0.30, GLASS),
         _cyl("neck", 0.034, 0.13, 0.20, 0.08, GLASS),
         _cyl("lip", 0.07, 0.20, 0.212, 0.05, GLASS)],
        [_side(0.165, 0.0, 0.09, "side_neck")],
        disjoint="kept from the first set: no vases in the library",
        ceiling="side_neck"))

    add(ObjectSpec(
        "kettle", "hard",
        "stovetop kettle: body frustum r 8.5 -> 7.2 cm x 13 cm, low lid r 6 cm (3 mm proud), "
        "spout on -x, "
        "fixed arch handle across the top (bar along y, 2 x 2.5 cm in section, 4.5 cm behind "
        "the axis), 22.1 x 17 x 21.5 cm",
        "the handle bar from above, closing across its 2 cm (toward the centre of mass)",
        [_convex("body", _profile([(0.085, LIFT), (0.072, 0.13)], 32), 0.30, STEEL),
         _cyl("lid", 0.06, 0.128, 0.133, 0.03, STEEL),
         _convex("spout", _tube((-0.075, 0.0, 0.05), (-0.13, 0.0, 0.12), 0.014, 0.008),
                 0.03, STEEL),
         _box("post_pos", 0.035, 0.055, 0.030, 0.042, 0.125, 0.20, 0.01, BLACK),
         _box("post_neg", 0.035, 0.055, -0.042, -0.030, 0.125, 0.20, 0.01, BLACK),
         _box("bar", 0.035, 0.055, -0.042, 0.042, 0.19, 0.215, 0.02, BLACK),
         *_ring_feet(0.06)],
        [_top(0.045, 0.0, 0.2025, 0.0, 0.05, "top_bar")],
        disjoint="no kettles in the library (README)",
        ceiling="top_bar"))

    add(ObjectSpec(
        "watering_can", "hard",
        "watering can: body r 7 cm x 16 cm, long slanted spout with a rose on -x, handle "
        "bar over the top along x (2 x 2.5 cm in section), 25.3 x 14 x 21.5 cm",
        "the top handle bar from above over the centre of mass, closing across its 2 cm",
        [_cyl("body", 0.070, LIFT, 0.16, 0.25, GREEN),
         _convex("spout", _tube((-0.060, 0.0, 0.035), (-0.165, 0.0, 0.150), 0.012, 0.008),
                 0.03, GREEN),
         Part("rose", "sphere", (0.015,), (-0.168, 0.0, 0.153), 0.01, GREEN),
         _box("post_front", -0.030, -0.018, -0.01, 0.01, 0.155, 0.20, 0.01, GREEN),
         _box("post_back", 0.048, 0.060, -0.01, 0.01, 0.155, 0.20, 0.01, GREEN),
         _box("bar", -0.030, 0.060, -0.01, 0.01, 0.19, 0.215, 0.02, GREEN),
         *_ring_feet(0.05)],
        [_top(-0.012, 0.0, 0.2025, 90.0, 0.05, "top_bar")],
        disjoint="no watering cans in the library (README); its body r 7 cm is wider than "
                 "any can (r <= 5 cm)",
        ceiling="top_bar"))

    add(ObjectSpec(
        "pitcher", "hard",
        "lidded pitcher: body frustum r 7.4 -> 7 cm x 17 cm, flat lid r 7.2 cm, spout block "
        "on -x, C handle on +x (bar 1.4 x 2 cm, 4.7 cm off the bottom radius), 21.8 x 14.8 x "
        "18 cm",
        "the handle bar from the side, the gripper coming in level along the tangent and "
        "closing radially across the bar (G at 10 cm height)",
        [_convex("body", _profile([(0.074, LIFT), (0.070, 0.17)], 32), 0.22, CREAM),
         _cyl("lid", 0.072, 0.17, 0.18, 0.03, CREAM),
         _box("spout", -0.083, -0.06, -0.015, 0.015, 0.15, 0.175, 0.01, CREAM),
         _box("handle_bar", 0.121, 0.135, -0.01, 0.01, 0.045, 0.162, 0.025, BLUE),
         _box("handle_top", 0.065, 0.135, -0.01, 0.01, 0.148, 0.162, 0.008, BLUE),
         _box("handle_bottom", 0.068, 0.135, -0.01, 0.01, 0.045, 0.059, 0.008, BLUE),
         *_ring_feet(0.05)],
        [_grasp("level_handle_bar", (0.128, 0.0, 0.10), (1, 0, 0), (0, -1, 0), 0.045)],
        disjoint="a lidded jug (README: no jugs with a lid) whose body r 7.4 cm is wider "
                 "than the library jugs' (<= 5.5 cm) and whose handle stands 4.7 cm off the "
                 "bottom radius (library: 3.5-4.2 cm)",
        ceiling="level_handle_bar"))

    add(ObjectSpec(
        "frying_pan", "hard",
        "long-handled frying pan: body r 12 cm x 4.3 cm, flat handle 2.8 x 1.2 cm sticking "
        "out 22.5 cm (46.5 x 24 cm footprint); light (thin aluminium)",
        "the handle's root from above, 2.5 cm out from the rim, closing across the handle",
        [_cyl("pan", 0.12, LIFT, 0.045, 0.14, BLACK),
         _box("handle", 0.115, 0.345, -0.014, 0.014, 0.03, 0.042, 0.05, WOOD),
         *_ring_feet(0.09, n=6, phase_deg=0.0)],
        [_top(0.145, 0.0, 0.036, 90.0, 0.06, "top_handle_root")],
        disjoint="a pan wider (r 12 cm) than the library's (r <= 11 cm) with a longer handle "
                 "(22.5 cm; README: none longer than 18 cm)",
        ceiling="top_handle_root"))

    add(ObjectSpec(
        "desk_lamp", "hard",
        "desk lamp: base r 7.2 cm x 2 cm, thin post r 1.1 cm, wide shade r 7.2 -> 7 cm x "
        "6 cm on top (14.4 x 14.4 x 22.5 cm)",
        "the thin post from the side, G at 9.5 cm height",
        [_cyl("base", 0.072, LIFT, 0.022, 0.30, BLACK),
         _cyl("post", 0.011, 0.022, 0.175, 0.03, SILVER),
         _convex("shade", _profile([(0.072, 0.165), (0.070, 0.225)], 32), 0.07, CREAM),
         *_ring_feet(0.05)],
        [_side(0.095, 0.0, 0.05, "side_post")],
        disjoint="no lamps in the library (README)",
        ceiling="side_post"))

    oct_R = 0.065 / math.cos(math.pi / 8)
    th = np.radians(22.5 + 45.0 * np.arange(8))
    octagon = np.column_stack([oct_R * np.cos(th), oct_R * np.sin(th)])
    plates = []
    for s, tag in ((1, "pos"), (-1, "neg")):
        pts = [(s * 0.07 + dx, y, 0.067 + z) for dx in (-0.0125, 0.0125) for y, z in octagon]
        plates.append(_convex(f"plate_{tag}", pts, 0.20, BLACK))
    add(ObjectSpec(
        "dumbbell", "hard",
        "dumbbell lying on its plates: two octagonal plates 13 cm across x 2.5 cm, 14 cm "
        "apart, on a bar r 1.4 cm x 20 cm (20 x 13 x 13.2 cm)",
        "the bar between the plates from above, closing across it",
        [*plates,
         _hcyl("bar", 0.014, "x", -0.10, 0.10, (0.0, 0.067), 0.08, STEEL),
         *_feet_at([(sx * 0.07, sy * 0.02) for sx in (-1, 1) for sy in (-1, 1)])],
        [_top(0.0, 0.0, 0.067, 90.0, 0.06, "top_bar")],
        disjoint="no dumbbells in the library; it lies on its side (library: only tools and "
                 "mallets lie down)",
        ceiling="top_bar"))

    add(ObjectSpec(
        "teapot", "hard",
        "drum teapot: squat round body r 7.5 cm x 11 cm with a rounded shoulder, on a foot "
        "ring, low lid r 5 cm (3 mm proud, no knob), slanted spout on -x, loop handle on +x "
        "rising 4.5 cm above the lid (outer bar 1.4 x 2 cm, 4.5 cm off the wall), 26.9 x 15 x "
        "16 cm",
        "the handle bar from the side, the gripper coming in level along the tangent and "
        "closing radially across the bar (G at 7 cm height)",
        [_cyl("foot", 0.055, LIFT, 0.014, 0.03, WHITE),
         _convex("belly", _profile([(0.065, 0.012), (0.075, 0.03), (0.075, 0.09),
                                    (0.066, 0.112)], 32), 0.17, WHITE),
         _cyl("lid", 0.05, 0.11, 0.115, 0.02, WHITE),
         _convex("spout", _tube((-0.065, 0.0, 0.05), (-0.13, 0.0, 0.11), 0.015, 0.007),
                 0.02, WHITE),
         # a loop handle rising above the lid: outer bar, top bar, a post down to the shoulder
         _box("handle_bar", 0.120, 0.134, -0.01, 0.01, 0.035, 0.160, 0.02, BLUE),
         _box("handle_top", 0.062, 0.134, -0.01, 0.01, 0.148, 0.160, 0.008, BLUE),
         _box("handle_post", 0.062, 0.074, -0.01, 0.01, 0.100, 0.160, 0.006, BLUE),
         _box("handle_bottom", 0.065, 0.134, -0.01, 0.01, 0.035, 0.047, 0.006, BLUE),
         *_ring_feet(0.045)],
        [_grasp("level_handle_bar", (0.127, 0.0, 0.07), (1, 0, 0), (0, -1, 0), 0.035)],
        disjoint="no teapots in the library: a squat round body 15 cm wide (mugs r <= "
                 "4.5 cm, jugs tapered frusta r <= 5.5 cm)",
        ceiling="level_handle_bar"))

    add(ObjectSpec(
        "casserole", "hard",
        "lidded casserole dish: rectangular body 22 x 14 x 5.8 cm, lid, two end loop handles "
        "(bars 1 x 2.5 cm in section, 7 cm long, 3.5 cm off the ends), 31 x 14.4 x 6.8 cm",
        "an end handle's bar from above, closing across it along the dish (toward the centre "
        "of mass)",
        [_box("dish", -0.11, 0.11, -0.07, 0.07, LIFT, 0.06, 0.18, ORANGE),
         _box("lid", -0.112, 0.112, -0.072, 0.072, 0.06, 0.068, 0.03, ORANGE),
         *[_box(f"bar_{t}", s * 0.15 - 0.005, s * 0.15 + 0.005, -0.035, 0.035, 0.035, 0.06,
                0.01, BLACK) for s, t in ((1, "pos"), (-1, "neg"))],
         *[_box(f"stub_{t}_{u}", min(s * 0.105, s * 0.155), max(s * 0.105, s * 0.155),
                v * 0.031 - 0.004, v * 0.031 + 0.004, 0.04, 0.055, 0.002, BLACK)
           for s, t in ((1, "pos"), (-1, "neg")) for v, u in ((1, "a"), (-1, "b"))],
         *_feet_at([(sx * 0.08, sy * 0.05) for sx in (-1, 1) for sy in (-1, 1)])],
        [_top(0.15, 0.0, 0.0475, 0.0, 0.03, "top_bar_pos")],
        disjoint="a rectangular dish (library pots are round) with loop handles 3.5 cm off "
                 "its ends (library pots: 4.0-4.8 cm off a round wall)",
        ceiling="top_bar_pos"))

    # ==== irregular: random convex blobs, random unions, real-looking unions ==================
    irregular_rng = [np.random.default_rng(SEED + k) for k in range(9)]
    blobs = [
        ("blob_long", (0.075, 0.030, 0.045), 48,
         "14.4 cm long, semi-axis a 7.5 cm (library pebbles: a <= 4.5 cm, at most 9 cm long)"),
        ("blob_tall", (0.034, 0.030, 0.120), 48,
         "11.1 cm tall, semi-axis c 12 cm (library pebbles: c <= 4.5 cm stretched at most "
         "x 1.8, <= 8.3 cm tall)"),
        ("blob_slab", (0.070, 0.040, 0.028), 48,
         "12.2 cm long, semi-axis a 7 cm (library pebbles: a <= 4.5 cm, at most 9 cm long); "
         "a whole ellipsoid's points cut below its equator (pebbles: domes over their base)"),
        ("blob_facet", (0.055, 0.042, 0.075), 10,
         "only 10 random points: big facets (library pebbles: 48 points); 10.4 cm long, "
         "semi-axis a 5.5 cm (pebbles: a <= 4.5 cm)"),
    ]
    for k, (name, (a, b, c), n, why) in enumerate(blobs):
        cut = name == "blob_slab"
        pts = (_cut_blob if cut else _dome_blob)(irregular_rng[k], a, b, c, n)
        body = _blob_body(pts, PALETTE[k + 1])
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        add(ObjectSpec(
            name, "irregular",
            f"random convex blob: hull of {n} random points on "
            + ("an ellipsoid" if cut else "a dome") + f" of semi-axes {a * 100:.1f} / "
            f"{b * 100:.1f} / {c * 100:.1f} cm " + ("cut flat 0.6 c below its equator"
                                                     if cut else "over a flat elliptic base")
            + f" (seed {SEED + k}), {(hi - lo)[0] * 100:.1f} x {(hi - lo)[1] * 100:.1f} x "
            f"{hi[2] * 100:.1f} cm",
            "the blob's middle from above, closing across its narrow side",
            [body, *_feet_at([(sx * 0.55 * a, sy * 0.55 * b) for sx in (-1, 1) for sy in (-1, 1)])],
            # G at mid-height, or 2.5 cm up on a low blob (the fingertips reach 1.8 cm below G)
            [_top(0.0, 0.0, round(max(0.025, 0.5 * hi[2]), 3), 90.0, min(0.11, 2 * b + 0.02),
                  "top_middle")],
            disjoint=why, ceiling="top_middle"))

    # a leaning blob: random points in a sheared elliptic cylinder
    rng = irregular_rng[4]
    n = 40
    t = rng.uniform(0, 1, n)
    ang = rng.uniform(0, 2 * np.pi, n)
    rad = np.sqrt(rng.uniform(0.6, 1.0, n))
    h, shear = 0.11, 0.03
    pts = np.column_stack([0.034 * rad * np.cos(ang) + shear * t, 0.028 * rad * np.sin(ang),
                           LIFT + h * t])
    pts = np.vstack([pts, _ring(0.034, LIFT, 12, ry=0.028)])
    body = _blob_body(pts, PURPLE)
    add(ObjectSpec(
        "blob_lean", "irregular",
        f"random leaning blob: hull of {n} random points in an elliptic cylinder "
        f"(6.8 x 5.6 cm) sheared 3 cm over its 11 cm height (seed {SEED + 4})",
        "the blob's middle from the side, closing across its narrow side",
        [body, *_feet_at([(x, sy * 0.014) for x in (-0.018, 0.026) for sy in (-1, 1)])],
        [_side(0.06, 0.0, 0.08, "side_middle", x=0.016)],
        disjoint="leaning (not a dome over its base, as every library pebble is) and 11 cm "
                 "tall (pebbles <= 8.3 cm)",
        ceiling="side_middle"))

    # the azimuth from which the side grasp of each union's base is clear of its other pieces
    for k, azimuth in ((5, 180.0), (6, 0.0), (7, 0.0)):
        name = f"union_{'abc'[k - 5]}"
        parts, words = _random_union(irregular_rng[k], 3)
        add(ObjectSpec(
            name, "irregular",
            f"union of random convex primitives (seed {SEED + k}): {words} (cm)",
            "the base piece from the side at its mid-height, from the azimuth clear of the "
            "other pieces",
            parts, [_side(round(0.5 * (LIFT + parts[0].center[2] + parts[0].half_extents()[2]), 3),
                          azimuth, 0.10, "side_base")],
            disjoint="a random union of primitives: no library family",
            ceiling="side_base"))

    # a toy duck: a convex decomposition by hand (its egg body a random hull)
    rng = irregular_rng[8]
    u = rng.normal(size=(80, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    egg = u * np.array([0.060, 0.042, 0.034])
    egg[:, 0] *= np.where(egg[:, 0] > 0, 1.0, 0.9)     # fuller at the tail end
    egg[:, 2] = np.maximum(egg[:, 2] + 0.036, 0.010)    # a flat bottom 1 cm up
    egg = np.vstack([egg, _ring(0.048, LIFT, 16, ry=0.030)])
    tail = [(0.045, sy * 0.018, 0.035) for sy in (-1, 1)] + \
        [(0.045, sy * 0.012, 0.060) for sy in (-1, 1)] + \
        [(0.075, sy * 0.006, 0.068) for sy in (-1, 1)] + [(0.070, 0.0, 0.055)]
    beak = [(-0.050, sy * 0.012, z) for sy in (-1, 1) for z in (0.074, 0.090)] + \
        [(-0.075, sy * 0.007, z) for sy in (-1, 1) for z in (0.079, 0.084)]
    add(ObjectSpec(
        "toy_duck", "irregular",
        "toy duck, four convex pieces: egg body 11.3 x 8.2 x 6.6 cm (random hull, flat bottom), "
        "head sphere r 2.8 cm, wedge beak, raised wedge tail (15 x 8.3 x 11.3 cm)",
        "the body from above behind the head, closing across its 8.2 cm",
        [_convex("body", np.round(egg, 5), 0.11, YELLOW),
         Part("head", "sphere", (0.028,), (-0.03, 0.0, 0.085), 0.02, YELLOW),
         _convex("beak", beak, 0.003, ORANGE),
         _convex("tail", tail, 0.005, YELLOW),
         *_feet_at([(0.03, 0.02), (0.03, -0.02), (-0.03, 0.02), (-0.03, -0.02)])],
        [_top(0.03, 0.0, 0.04, 90.0, 0.10, "top_body"),
         _side(0.035, 180.0, 0.10, "side_body_front")],
        disjoint=f"a toy made of convex pieces (body points: seed {SEED + 8}): no library family",
        ceiling="top_body"))

    rr = np.vstack([_ring(0.045, z, 32, ry=0.025) for z in (LIFT, 0.15)])
    head = [(x, sy * 0.016, z) for x in (-0.03, 0.03) for sy in (-1, 1) for z in (0.17, 0.205)]
    head += [(-0.055, sy * 0.008, z) for sy in (-1, 1) for z in (0.188, 0.2)]
    trigger = [(x, sy * 0.007, z) for sy in (-1, 1)
               for x, z in ((-0.03, 0.17), (-0.042, 0.17), (-0.045, 0.145), (-0.036, 0.145))]
    add(ObjectSpec(
        "trigger_sprayer", "irregular",
        "trigger spray bottle, four convex pieces: body 9 x 5 x 14.8 cm (rounded), neck "
        "r 1.4 cm, sprayer head with a nozzle forward, slanted trigger (10 x 5 x 20.5 cm)",
        "the bottle body from the side (approach along its long axis), closing across its "
        "5 cm",
        [_convex("body", rr, 0.30, BLUE),
         _cyl("neck", 0.014, 0.15, 0.172, 0.01, WHITE),
         _convex("head", head, 0.04, WHITE),
         _convex("trigger", trigger, 0.005, WHITE),
         *_feet_at([(sx * 0.03, sy * 0.012) for sx in (-1, 1) for sy in (-1, 1)])],
        [_side(0.07, 0.0, 0.08, "side_body")],
        disjoint="a tool-like bottle with a trigger head: no library family",
        ceiling="side_body"))
    return objs


def all_files(specs) -> dict[str, str]:
    out = {}
    for s in specs:
        out.update(files_of(s))
    return out


def check_set(specs) -> None:
    """Raises ``ValueError`` when the set breaks its own rules (names, groups, ceilings)."""
    names = [s.name for s in specs]
    if len(set(names)) != len(names):
        raise ValueError("duplicate object names")
    for s in specs:
        if s.group not in GROUPS:
            raise ValueError(f"{s.name}: group {s.group!r} not in {GROUPS}")
        if not s.disjoint:
            raise ValueError(f"{s.name}: say why it is disjoint from the library")
        if [g.name for g in s.grasps].count(s.ceiling) != 1:
            raise ValueError(f"{s.name}: ceiling {s.ceiling!r} is not one of its grasps")
        if not 0.1 <= s.mass() <= 0.7:
            raise ValueError(f"{s.name}: mass {s.mass():.3f} kg outside 0.1-0.7 kg")


def write_all(specs, out_dir: Path = OUT_DIR, yaml_path: Path = OBJECTS_YAML,
              check: bool = False) -> list[str]:
    """Writes (or with ``check`` compares) every file; returns the problems found."""
    check_set(specs)
    files = {out_dir / k: v for k, v in all_files(specs).items()}
    files[yaml_path] = objects_yaml_text(specs)
    problems = []
    stale = [p for p in (out_dir.iterdir() if out_dir.is_dir() else [])
             if p.suffix in (".sdf", ".obj") and p not in files]
    if check:
        problems += [f"differs: {p}" for p, text in files.items()
                     if not p.is_file() or p.read_text() != text]
        problems += [f"not generated: {p}" for p in stale]
        return problems
    out_dir.mkdir(parents=True, exist_ok=True)
    for p in stale:
        p.unlink()
    for p, text in files.items():
        p.write_text(text)
    return problems


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true",
                    help="fail if a committed file differs from what would be generated")
    args = ap.parse_args(argv)
    specs = build_set()
    problems = write_all(specs, check=args.check)
    if problems:
        print("\n".join(problems))
        print("out of date: run examples/novel/make_objects.py")
        return 1
    for s in specs:
        sx, sy, sz = s.size()
        print(f"  {s.name:15s} {s.group:9s} {sx * 100:5.1f} x {sy * 100:5.1f} x {sz * 100:5.1f}"
              f" cm  {s.mass():.3f} kg")
    n_files = len(all_files(specs)) + 1
    print(f"{'checked' if args.check else 'wrote'} {n_files} files for {len(specs)} objects")
    return 0


if __name__ == "__main__":
    sys.exit(main())
