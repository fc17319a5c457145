"""Generates the training library of household objects: ``models/objects/library/``.

Run from anywhere (the repository's venv, PYTHONPATH at the checkout)::

    python examples/library/make_library.py            # (re)write the SDF and OBJ files
    python examples/library/make_library.py --check    # fail if a committed file differs
    python examples/library/make_library.py --check-stable [NAME ...]   # Drake rest test

Every object is one rigid link (``body``) built from pieces: boxes, cylinders and
capsules (along x, y or z of the build frame), spheres, ellipsoids, and convex
meshes (OBJ files beside the SDF, with vertex normals, declared
``<drake:declare_convex/>`` for collision and used as they are for the visual).
Each piece is both a visual (with a colour) and a collision geometry with
mu = 0.8 (``drake:proximity_properties``). Each piece's mass is its volume times a
plausible density of its material (an "effective" density for closed
containers: contents and air averaged); the link's inertia is the sum of the
pieces' solid inertias (pydrake ``SpatialInertia.Solid*WithMass``, and for a
convex mesh its exact polyhedral inertia), shifted to the composite centre of
mass and written about it. Pieces overlap a little where they join; the
overlap is counted twice (a few grams).

Frames: each object is designed in a build frame B (z = 0 on the table, z up,
its rest pose) and written with its object frame O at the centre of its
axis-aligned bounding box (feet included), axes parallel to B. So an object
resting on the table has O at height ``size_z / 2``.

Resting: under Drake's point contact a flat face on the table touches at one
wandering point, and a body can rock or creep. So every object stands on small
sphere feet (radius 4 mm, centred 4 mm above the table, sunk into the piece
above them) whose bottoms are the lowest points; the rest of the object starts
2 mm above the table. ``--check-stable`` drops each object 1 mm above
``models/scene/table.sdf`` and simulates 1 s (MultibodyPlant time step 0.002 s,
point contact, SAP): it must move < 5 mm and turn < 3 deg.

The families, their parameter ranges (uniform draws, metres unless stated) and
what each parameter means are in ``FAMILIES`` below and in ``README.md`` beside
this file. Everything is drawn from ``numpy.random.default_rng(SEED + k)`` for
family number k, so the library is reproducible. ``build_library()`` returns
the ``ObjectSpec`` list; each spec keeps the named dimensions it was built from
(``spec.params``, in B) for the teacher (``teach.py``).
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

OUT_DIR = ROOT / "models" / "objects" / "library"
URI_PREFIX = "package://partgrasp_drake/objects/library/"
MU = 0.8
SEED = 20240611
FOOT_R = 0.004     # sphere feet: radius, centre at z = FOOT_R
LIFT = 0.002       # everything but the feet starts this high above the table


# --- pieces -------------------------------------------------------------------------------------

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
_AXIS_RPY = {"x": (0.0, math.pi / 2, 0.0), "y": (-math.pi / 2, 0.0, 0.0), "z": (0.0, 0.0, 0.0)}


@dataclass(frozen=True)
class Part:
    """One piece in the build frame B.

    ``kind``/``dims``: box (lx, ly, lz); cylinder (radius, length); capsule (radius,
    length of the straight section); sphere (radius,); ellipsoid (a, b, c);
    convex (vertices (V, 3) as a tuple of tuples, in the piece frame, its origin
    at ``center``). Cylinders and capsules lie along ``axis`` (x, y or z of B);
    nothing else is rotated. ``density`` in kg/m^3.
    """

    name: str
    kind: str
    dims: tuple
    center: tuple
    density: float
    rgba: tuple
    axis: str = "z"

    # geometry
    def half_extents(self) -> np.ndarray:
        d = self.dims
        if self.kind == "box":
            return np.array(d, float) / 2
        if self.kind in ("cylinder", "capsule"):
            r, h = d[0], d[1] / 2 + (d[0] if self.kind == "capsule" else 0.0)
            return np.where(np.array(_AXES[self.axis]) > 0, h, r)
        if self.kind == "sphere":
            return np.full(3, float(d[0]))
        if self.kind == "ellipsoid":
            return np.array(d, float)
        if self.kind == "convex":
            v = np.array(d)
            return np.max(np.abs(v), axis=0)  # pieces are built centred on their bbox
        raise ValueError(f"{self.name}: unknown kind {self.kind!r}")

    def volume(self) -> float:
        d = self.dims
        if self.kind == "box":
            return float(np.prod(d))
        if self.kind == "cylinder":
            return math.pi * d[0] ** 2 * d[1]
        if self.kind == "capsule":
            return math.pi * d[0] ** 2 * d[1] + 4 / 3 * math.pi * d[0] ** 3
        if self.kind == "sphere":
            return 4 / 3 * math.pi * d[0] ** 3
        if self.kind == "ellipsoid":
            return 4 / 3 * math.pi * d[0] * d[1] * d[2]
        if self.kind == "convex":
            return polyhedron_mass_properties(*hull_mesh(np.array(d)))[0]
        raise ValueError(self.kind)

    @property
    def mass(self) -> float:
        return self.density * self.volume()

    def spatial_inertia(self) -> SpatialInertia:
        """About the piece's own origin (``center``), axes of B."""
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
            vol, com, J = polyhedron_mass_properties(*hull_mesh(np.array(d)))
            Ic = m / vol * J
            return SpatialInertia.MakeFromCentralInertia(
                m, com, RotationalInertia(Ic[0, 0], Ic[1, 1], Ic[2, 2],
                                          Ic[0, 1], Ic[0, 2], Ic[1, 2]))
        raise ValueError(self.kind)

    def geometry_xml(self, obj_name: str, collision: bool) -> str:
        d = self.dims
        if self.kind == "box":
            return f"<box><size>{_f(d[0])} {_f(d[1])} {_f(d[2])}</size></box>"
        if self.kind == "cylinder":
            return f"<cylinder><radius>{_f(d[0])}</radius><length>{_f(d[1])}</length></cylinder>"
        if self.kind == "capsule":
            return f"<capsule><radius>{_f(d[0])}</radius><length>{_f(d[1])}</length></capsule>"
        if self.kind == "sphere":
            return f"<sphere><radius>{_f(d[0])}</radius></sphere>"
        if self.kind == "ellipsoid":
            return f"<ellipsoid><radii>{_f(d[0])} {_f(d[1])} {_f(d[2])}</radii></ellipsoid>"
        if self.kind == "convex":
            tag = "<drake:declare_convex/>" if collision else ""
            return f"<mesh><uri>{self.obj_file(obj_name)}</uri>{tag}</mesh>"
        raise ValueError(self.kind)

    def obj_file(self, obj_name: str) -> str:
        return f"{obj_name}__{self.name}.obj"


def obj_text(part: Part) -> str:
    v, t = hull_mesh(np.array(part.dims))
    fn = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    vn = np.zeros_like(v)
    for k in range(3):
        np.add.at(vn, t[:, k], fn)
    vn /= np.linalg.norm(vn, axis=1, keepdims=True)
    lines = [f"# {part.name}: convex piece, {len(v)} vertices, {len(t)} triangles "
             "(generated by examples/library/make_library.py)"]
    lines += [f"v {_f(x)} {_f(y)} {_f(z)}" for x, y, z in v]
    lines += [f"vn {x:.4f} {y:.4f} {z:.4f}" for x, y, z in vn]
    lines += [f"f {a + 1}//{a + 1} {b + 1}//{b + 1} {c + 1}//{c + 1}" for a, b, c in t]
    return "\n".join(lines) + "\n"


@dataclass
class ObjectSpec:
    name: str
    family: str
    description: str
    parts: list[Part]
    params: dict = field(default_factory=dict)   # named dimensions in B, for the teacher

    def aabb_B(self):
        lo = np.min([np.array(p.center) - p.half_extents() for p in self.parts], axis=0)
        hi = np.max([np.array(p.center) + p.half_extents() for p in self.parts], axis=0)
        return lo, hi

    def p_BO(self) -> np.ndarray:
        lo, hi = self.aabb_B()
        return (lo + hi) / 2

    def size(self) -> np.ndarray:
        lo, hi = self.aabb_B()
        return hi - lo

    def mass(self) -> float:
        return float(sum(p.mass for p in self.parts))

    def spatial_inertia_O(self) -> SpatialInertia:
        """About O, axes of O."""
        p_BO = self.p_BO()
        total = SpatialInertia.Zero()
        for p in self.parts:
            total += p.spatial_inertia().Shift(p_BO - np.array(p.center, float))
        return total

    def inertia_about_com(self):
        total = self.spatial_inertia_O()
        com = np.array(total.get_com())
        I_cm = total.Shift(com).CalcRotationalInertia().CopyToFullMatrix3()
        return total.get_mass(), com, I_cm

    @property
    def uri(self) -> str:
        return URI_PREFIX + f"{self.name}.sdf"


def _f(v: float) -> str:
    s = f"{float(v):.6f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def sdf_text(spec: ObjectSpec) -> str:
    mass, com, I = spec.inertia_about_com()
    if not np.all(np.linalg.eigvalsh(I) > 0):
        raise ValueError(f"{spec.name}: inertia is not positive definite")
    p_BO, size = spec.p_BO(), spec.size()
    lines = [
        '<?xml version="1.0"?>',
        f"<!-- Training library ({spec.family}): {spec.description}",
        f"     Bounding box {size[0] * 100:.1f} x {size[1] * 100:.1f} x {size[2] * 100:.1f} cm,"
        f" mass {mass:.3f} kg.",
        "     Object frame O at the centre of the bounding box, z up in the rest pose.",
        "     Generated by examples/library/make_library.py: edit that, not this file. -->",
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
        pose = f"<pose>{_f(c[0])} {_f(c[1])} {_f(c[2])} {_f(r[0])} {_f(r[1])} {_f(r[2])}</pose>"
        lines += [
            f'      <visual name="{p.name}_visual">',
            f"        {pose}",
            f"        <geometry>{p.geometry_xml(spec.name, False)}</geometry>",
            f"        <material><diffuse>{' '.join(_f(x) for x in p.rgba)}</diffuse></material>",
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
    """File name -> text of everything one object needs."""
    out = {f"{spec.name}.sdf": sdf_text(spec)}
    for p in spec.parts:
        if p.kind == "convex":
            out[p.obj_file(spec.name)] = obj_text(p)
    return out


# --- piece helpers (build frame B) ------------------------------------------------------------

PALETTE = [(0.80, 0.10, 0.12, 1), (0.95, 0.95, 0.93, 1), (0.75, 0.76, 0.78, 1),
           (0.20, 0.60, 0.25, 1), (0.20, 0.35, 0.75, 1), (0.95, 0.55, 0.15, 1),
           (0.12, 0.12, 0.13, 1), (0.55, 0.75, 0.80, 1), (0.95, 0.85, 0.30, 1),
           (0.55, 0.57, 0.60, 1), (0.95, 0.90, 0.75, 1), (0.60, 0.40, 0.25, 1),
           (0.50, 0.25, 0.60, 1)]
BLACK, STEEL, WOOD = PALETTE[6], PALETTE[9], PALETTE[11]


def _colour(rng):
    return PALETTE[int(rng.integers(len(PALETTE)))]


def cyl(name, r, z0, z1, rho, rgba, x=0.0, y=0.0):
    """Vertical cylinder of radius r from z0 to z1, axis at (x, y)."""
    return Part(name, "cylinder", (r, z1 - z0), (x, y, (z0 + z1) / 2), rho, rgba)


def hcyl(name, r, axis, a0, a1, c, rho, rgba, kind="cylinder"):
    """Horizontal cylinder (or capsule) along ``axis`` (x or y) from a0 to a1; ``c`` = the
    other two coordinates (y, z) for x, (x, z) for y."""
    L = a1 - a0 - (2 * r if kind == "capsule" else 0.0)
    m = (a0 + a1) / 2
    center = (m, c[0], c[1]) if axis == "x" else (c[0], m, c[1])
    return Part(name, kind, (r, L), center, rho, rgba, axis)


def box(name, x0, x1, y0, y1, z0, z1, rho, rgba):
    return Part(name, "box", (x1 - x0, y1 - y0, z1 - z0),
                ((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2), rho, rgba)


def convex(name, points, rho, rgba):
    """A convex piece: the hull of ``points`` (in B); its origin is put at its bbox centre."""
    pts = np.asarray(points, float)
    c = (pts.min(axis=0) + pts.max(axis=0)) / 2
    v, _ = hull_mesh(pts - c)
    v = np.round(v, 6)
    return Part(name, "convex", tuple(map(tuple, v.tolist())), tuple(c), rho, rgba)


def frustum_points(r0, r1, z0, z1, n=20, x=0.0, y=0.0):
    th = np.arange(n) * 2 * math.pi / n
    ring = np.column_stack([np.cos(th), np.sin(th)])
    return np.vstack([np.column_stack([x + r0 * ring[:, 0], y + r0 * ring[:, 1], np.full(n, z0)]),
                      np.column_stack([x + r1 * ring[:, 0], y + r1 * ring[:, 1], np.full(n, z1)])])


def feet(xy, rgba=BLACK, rho=1100.0):
    """Sphere feet at the given (x, y): bottoms on the table."""
    return [Part(f"foot_{i}", "sphere", (FOOT_R,), (float(x), float(y), FOOT_R), rho, rgba)
            for i, (x, y) in enumerate(xy)]


def ring_feet(r, n=4, x=0.0, y=0.0, phase=45.0):
    a = np.radians(phase + 360.0 / n * np.arange(n))
    return feet(np.column_stack([x + r * np.cos(a), y + r * np.sin(a)]))


def _u(rng, lo, hi, nd=3):
    """Uniform draw in [lo, hi], rounded to ``nd`` decimals (mm for metres)."""
    return round(float(rng.uniform(lo, hi)), nd)


# --- families ---------------------------------------------------------------------------------
# Each builder takes (rng, index) and returns an ObjectSpec. FAMILIES holds (name, count,
# builder, ranges): the ranges dict is the documentation of the draws (README.md repeats it).

def make_can(rng, i):
    r, h = _u(rng, 0.020, 0.050), _u(rng, 0.060, 0.200)
    rim = bool(rng.uniform() < 0.5)
    c = _colour(rng)
    rho = _u(rng, 350, 700, 0)
    parts = [cyl("body", r, LIFT, h, rho, c)]
    if rim:
        parts += [cyl("rim_top", r + 0.0015, h - 0.004, h, rho, STEEL)]
    parts += ring_feet(0.7 * r)
    return ObjectSpec(f"can_{i:02d}", "can",
                      f"{'rimmed can' if rim else 'cylinder'} r {r * 100:.1f} cm x {h * 100:.1f} cm",
                      parts, {"r": r + (0.0015 if rim else 0.0), "h": h})


def make_bottle(rng, i):
    r, hb = _u(rng, 0.028, 0.045), _u(rng, 0.100, 0.200)
    hs, rn = _u(rng, 0.020, 0.050), _u(rng, 0.010, 0.018)
    hn, hc = _u(rng, 0.020, 0.050), _u(rng, 0.012, 0.025)
    rc = round(rn + 0.002, 4)
    c, cc = _colour(rng), _colour(rng)
    rho = _u(rng, 300, 600, 0)
    z1, z2 = hb + hs, hb + hs + hn
    parts = [cyl("body", r, LIFT, hb, rho, c),
             convex("shoulder", frustum_points(r, rn, hb, z1), rho, c),
             cyl("neck", rn, z1, z2, rho, c),
             cyl("cap", rc, z2, z2 + hc, 900.0, cc)]
    parts += ring_feet(0.7 * r)
    return ObjectSpec(f"bottle_{i:02d}", "bottle",
                      f"bottle: body r {r * 100:.1f} x {hb * 100:.1f} cm, conical shoulder "
                      f"{hs * 100:.1f} cm, neck r {rn * 100:.1f} x {hn * 100:.1f} cm, cap r "
                      f"{rc * 100:.1f} x {hc * 100:.1f} cm", parts,
                      {"r": r, "hb": hb, "z_shoulder_top": z1, "rn": rn, "z_neck_top": z2,
                       "rc": rc, "h": z2 + hc})


def make_jar(rng, i):
    r, h = _u(rng, 0.030, 0.045), _u(rng, 0.070, 0.150)
    dl, hl = _u(rng, 0.002, 0.004), _u(rng, 0.012, 0.025)
    knob = bool(rng.uniform() < 0.4)
    c, cl = _colour(rng), _colour(rng)
    rho = _u(rng, 500, 900, 0)
    rl = r + dl
    parts = [cyl("body", r, LIFT, h, rho, c), cyl("lid", rl, h, h + hl, 700.0, cl)]
    top = h + hl
    rk = 0.0
    if knob:
        rk = _u(rng, 0.010, 0.016)
        parts.append(Part("knob", "ellipsoid", (rk, rk, 0.6 * rk), (0, 0, top + 0.4 * rk), 700.0, cl))
        top = top + rk
    parts += ring_feet(0.7 * r)
    return ObjectSpec(f"jar_{i:02d}", "jar",
                      f"jar: body r {r * 100:.1f} x {h * 100:.1f} cm, lid r {rl * 100:.1f} x "
                      f"{hl * 100:.1f} cm" + (f", knob r {rk * 100:.1f} cm" if knob else ""),
                      parts, {"r": r, "h_body": h, "rl": rl, "z_lid_top": h + hl, "rk": rk,
                              "h": top})


BOX_KINDS = {  # (narrow x, y, z) ranges per proportion class
    "cube": ((0.050, 0.080), (0.050, 0.080), (0.050, 0.080)),
    "tall": ((0.040, 0.070), (0.060, 0.100), (0.140, 0.240)),
    "flat": ((0.050, 0.080), (0.100, 0.200), (0.035, 0.050)),
    "carton": ((0.050, 0.070), (0.150, 0.220), (0.180, 0.260)),
}


def make_box(rng, i):
    kind = list(BOX_KINDS)[i % len(BOX_KINDS)]
    (a0, a1), (b0, b1), (c0, c1) = BOX_KINDS[kind]
    sx, sy, sz = _u(rng, a0, a1), _u(rng, b0, b1), _u(rng, c0, c1)
    rho = _u(rng, 150, 400, 0)
    parts = [box("box", -sx / 2, sx / 2, -sy / 2, sy / 2, LIFT, LIFT + sz, rho, _colour(rng))]
    parts += feet([(sx * fx, sy * fy) for fx, fy in ((0.35, 0.4), (-0.35, 0.4), (-0.35, -0.4),
                                                      (0.35, -0.4))])
    return ObjectSpec(f"box_{i:02d}", "box", f"{kind} box {sx * 100:.1f} x {sy * 100:.1f} x "
                      f"{sz * 100:.1f} cm", parts, {"sx": sx, "sy": sy, "h": LIFT + sz,
                                                   "kind": kind})


def make_mug(rng, i):
    r, h = _u(rng, 0.032, 0.045), _u(rng, 0.080, 0.120)
    gap, t = _u(rng, 0.035, 0.042), _u(rng, 0.010, 0.014)      # bar-to-wall gap, bar thickness
    ts, zb = _u(rng, 0.010, 0.014), _u(rng, 0.015, 0.025)       # stub thickness, bottom margin
    c = _colour(rng)
    rho = _u(rng, 500, 800, 0)
    xi, xo = r + gap, r + gap + t            # bar's inner and outer x
    z_lo, z_hi = zb, h - 0.008              # handle's vertical span
    parts = [cyl("body", r, LIFT, h, rho, c),
             box("handle_top", r - 0.005, xo, -0.008, 0.008, z_hi - ts, z_hi, 1200.0, c),
             box("handle_bottom", r - 0.005, xo, -0.008, 0.008, z_lo, z_lo + ts, 1200.0, c),
             box("handle_bar", xi, xo, -0.008, 0.008, z_lo, z_hi, 1200.0, c)]
    parts += ring_feet(0.7 * r)
    return ObjectSpec(f"mug_{i:02d}", "mug",
                      f"mug: body r {r * 100:.1f} x {h * 100:.1f} cm, C handle on +x, bar "
                      f"{t * 100:.1f} cm thick {gap * 100:.1f} cm off the wall", parts,
                      {"r": r, "h": h, "bar_x": (xi + xo) / 2, "bar_t": t, "bar_y": 0.016,
                       "z_lo": z_lo + ts, "z_hi": z_hi - ts, "stub_t": ts, "z_stub_top": z_hi})


def make_jug(rng, i):
    r0, r1, h = _u(rng, 0.040, 0.055), _u(rng, 0.030, 0.040), _u(rng, 0.140, 0.220)
    gap, t = _u(rng, 0.035, 0.042), _u(rng, 0.012, 0.016)
    c = _colour(rng)
    rho = _u(rng, 250, 450, 0)
    zt = h - 0.015
    z_lo = 0.35 * h
    # the handle bar: vertical, outside the wall at the bar's top (narrower) end
    xi = r0 + gap
    xo = xi + t
    parts = [convex("body", frustum_points(r0, r1, LIFT, h), rho, c),
             box("spout", -r1 - 0.018, -r1 + 0.01, -0.012, 0.012, h - 0.02, h - 0.005, 600.0, c),
             box("handle_top", r1 - 0.006, xo, -0.009, 0.009, zt - 0.012, zt, 1100.0, BLACK),
             box("handle_bottom", r0 - 0.006 - (r0 - r1) * 0.35, xo, -0.009, 0.009, z_lo,
                 z_lo + 0.012, 1100.0, BLACK),
             box("handle_bar", xi, xo, -0.009, 0.009, z_lo, zt, 1100.0, BLACK)]
    parts += ring_feet(0.7 * r0)
    return ObjectSpec(f"jug_{i:02d}", "jug",
                      f"jug: tapered body r {r0 * 100:.1f} -> {r1 * 100:.1f} cm x {h * 100:.1f} cm,"
                      f" spout on -x, handle bar on +x", parts,
                      {"r0": r0, "r1": r1, "h": h, "bar_x": (xi + xo) / 2, "bar_t": t,
                       "bar_y": 0.018, "z_lo": z_lo + 0.012, "z_hi": zt - 0.012})


def make_pot(rng, i):
    r, h = _u(rng, 0.045, 0.100), _u(rng, 0.060, 0.140)
    out, bar_r = _u(rng, 0.040, 0.048), _u(rng, 0.005, 0.007)
    span = _u(rng, 0.070, 0.090)
    c = _colour(rng)
    # a light (thin aluminium) pot with a lid, mostly air: 0.12-0.20 kg for body and lid
    # together, so that a handle grasp ~r + 5 cm from the centre of mass holds (pads 40 N)
    m = _u(rng, 0.12, 0.20)
    rho = round(m / (math.pi * r * r * (h - LIFT + 0.008)), 1)
    zh = h - _u(rng, 0.012, 0.020)
    parts = [cyl("pot", r, LIFT, h, rho, c), cyl("lid", r + 0.002, h, h + 0.008, rho, STEEL)]
    for s, tag in ((1, "pos"), (-1, "neg")):
        xb = s * (r + out)
        parts += [box(f"stub_{tag}_a", min(s * (r - 0.005), xb), max(s * (r - 0.005), xb),
                      span / 2 - 0.006, span / 2 + 0.006, zh - 0.006, zh + 0.006, 1100.0, BLACK),
                  box(f"stub_{tag}_b", min(s * (r - 0.005), xb), max(s * (r - 0.005), xb),
                      -span / 2 - 0.006, -span / 2 + 0.006, zh - 0.006, zh + 0.006, 1100.0, BLACK),
                  hcyl(f"bar_{tag}", bar_r, "y", -span / 2 - 0.006, span / 2 + 0.006, (xb, zh),
                       1100.0, BLACK)]
    parts += ring_feet(0.7 * r)
    return ObjectSpec(f"pot_{i:02d}", "pot",
                      f"pot: body r {r * 100:.1f} x {h * 100:.1f} cm with lid, two loop handles "
                      f"(bar r {bar_r * 100:.1f} cm, {out * 100:.1f} cm out, span "
                      f"{span * 100:.1f} cm) on +-x", parts,
                      {"r": r, "h": h + 0.008, "bar_x": r + out, "bar_r": bar_r, "span": span,
                       "zh": zh})


def make_pan(rng, i):
    r, h = _u(rng, 0.060, 0.110), _u(rng, 0.040, 0.070)
    L, flat = _u(rng, 0.120, 0.180), bool(i % 2)
    c = _colour(rng)
    rho = _u(rng, 100, 200, 0)
    zh = h - 0.012
    if flat:
        hw, ht = _u(rng, 0.012, 0.016), _u(rng, 0.010, 0.014)       # half-width, thickness
        handle = box("handle", r - 0.005, r + L, -hw, hw, zh - ht / 2, zh + ht / 2, 700.0, BLACK)
        across = 2 * hw
    else:
        hr = _u(rng, 0.009, 0.013)
        handle = hcyl("handle", hr, "x", r - 0.005, r + L, (0.0, zh), 700.0, BLACK,
                      kind="capsule")
        across = 2 * hr
    parts = [cyl("pan", r, LIFT, h, rho, c), handle]
    parts += ring_feet(0.7 * r) + [Part("foot_handle", "sphere", (FOOT_R,),
                                        (r + L - 0.015, 0.0, FOOT_R), 1100.0, BLACK),
                                   cyl("handle_post", 0.005, FOOT_R, zh, 700.0, BLACK,
                                       x=r + L - 0.015)]
    return ObjectSpec(f"pan_{i:02d}", "pan",
                      f"pan: body r {r * 100:.1f} x {h * 100:.1f} cm, {'flat' if flat else 'round'}"
                      f" handle {L * 100:.1f} cm long on +x (on a post at its end)", parts,
                      {"r": r, "h": h, "L": L, "zh": zh, "across": across, "flat": flat})


def make_hammer(rng, i):
    hl, hs = _u(rng, 0.080, 0.120), _u(rng, 0.026, 0.034)   # head length (along y), section
    L, hr = _u(rng, 0.180, 0.260), _u(rng, 0.009, 0.012)   # handle length, radius
    round_head = bool(i % 2)
    rho_head = _u(rng, 1100, 2500, 0)
    z = LIFT + hs / 2
    if round_head:
        head = hcyl("head", hs / 2, "y", -hl / 2, hl / 2, (0.0, z), rho_head, STEEL)
    else:
        head = box("head", -hs / 2, hs / 2, -hl / 2, hl / 2, LIFT, LIFT + hs, rho_head, STEEL)
    handle = hcyl("handle", hr, "x", 0.0, L, (0.0, z), 700.0, WOOD)
    xf = L - 0.012
    parts = [head, handle, cyl("butt_post", 0.005, FOOT_R, z, 700.0, WOOD, x=xf)]
    parts += feet([(0.0, 0.4 * hl), (0.0, -0.4 * hl)]) + [
        Part("foot_butt", "sphere", (FOOT_R,), (xf, 0.0, FOOT_R), 1100.0, BLACK)]
    return ObjectSpec(f"hammer_{i:02d}", "hammer",
                      f"mallet: {'round' if round_head else 'square'} head {hl * 100:.1f} cm x "
                      f"{hs * 100:.1f} cm along y, round handle r {hr * 100:.1f} x "
                      f"{L * 100:.1f} cm along +x", parts,
                      {"head_l": hl, "head_s": hs, "L": L, "hr": hr, "z": z, "h": LIFT + hs})


def make_flat_tool(rng, i):
    kind = ("brush", "spatula", "scraper")[i % 3]
    L = _u(rng, 0.100, 0.180)
    hw, ht = _u(rng, 0.010, 0.015), _u(rng, 0.008, 0.012)    # handle half-width, thickness
    if kind == "brush":
        bl, bw, bh = _u(rng, 0.080, 0.140), _u(rng, 0.040, 0.065), _u(rng, 0.030, 0.045)
    else:
        bl, bw, bh = _u(rng, 0.060, 0.100), _u(rng, 0.050, 0.090), _u(rng, 0.020, 0.030)
    c = _colour(rng)
    z = LIFT + bh / 2
    head = box("head", -bl / 2, bl / 2, -bw / 2, bw / 2, LIFT, LIFT + bh,
               _u(rng, 300, 700, 0), c)
    handle = box("handle", bl / 2 - 0.005, bl / 2 + L, -hw, hw, z - ht / 2, z + ht / 2, 800.0, WOOD)
    xf = bl / 2 + L - 0.012
    parts = [head, handle, cyl("post", 0.005, FOOT_R, z, 800.0, WOOD, x=xf)]
    parts += feet([(bl * fx, bw * fy) for fx, fy in ((0.35, 0.35), (-0.35, 0.35), (-0.35, -0.35),
                                                      (0.35, -0.35))])
    parts += [Part("foot_end", "sphere", (FOOT_R,), (xf, 0.0, FOOT_R), 1100.0, BLACK)]
    return ObjectSpec(f"tool_{i:02d}", "flat_tool",
                      f"{kind}: head {bl * 100:.1f} x {bw * 100:.1f} x {bh * 100:.1f} cm, flat "
                      f"handle {2 * hw * 100:.1f} x {ht * 100:.1f} cm, {L * 100:.1f} cm along +x",
                      parts, {"kind": kind, "bl": bl, "bw": bw, "bh": bh, "L": L, "hw": hw,
                              "ht": ht, "z": z})


def make_pebble(rng, i):
    a, b, c = _u(rng, 0.025, 0.045), _u(rng, 0.020, 0.040), _u(rng, 0.020, 0.045)
    n = 48
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    pts = u * np.array([a, b, c]) * rng.uniform(0.85, 1.0, size=(n, 1))
    pts[:, 2] = np.abs(pts[:, 2])            # upper half: a dome
    zb = LIFT
    foot_r = 0.8 * min(a, b)
    th = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    base = np.column_stack([a * 0.95 * np.cos(th), b * 0.95 * np.sin(th), np.zeros(12)])
    pts = np.vstack([pts, base])
    pts[:, 2] = pts[:, 2] * (1.0 + rng.uniform(0.0, 0.8)) + zb   # some are taller
    body = convex("hull", np.round(pts, 5), _u(rng, 400, 900, 0), _colour(rng))
    parts = [body] + ring_feet(0.6 * foot_r, n=3, phase=float(rng.uniform(0, 120)))
    v = np.array(body.dims) + np.array(body.center)
    return ObjectSpec(f"pebble_{i:02d}", "pebble",
                      f"random convex hull ({len(v)} vertices) {2 * a * 100:.1f} x "
                      f"{2 * b * 100:.1f} cm footprint, {v[:, 2].max() * 100:.1f} cm tall",
                      parts, {"h": float(v[:, 2].max())})


#: family -> (count, builder, ranges documented in README.md)
FAMILIES = {
    "can": (8, make_can, "r 0.020-0.050, h 0.060-0.200, rimmed (+1.5 mm, 4 mm tall) in half"),
    "bottle": (8, make_bottle, "body r 0.028-0.045 h 0.100-0.200; conical shoulder 0.020-0.050;"
               " neck r 0.010-0.018 h 0.020-0.050; cap r neck+0.002 h 0.012-0.025"),
    "jar": (7, make_jar, "body r 0.030-0.045 h 0.070-0.150; lid r body+0.002-0.004, h "
            "0.012-0.025; knob (ellipsoid r 0.010-0.016) in ~40 %"),
    "box": (12, make_box, "see BOX_KINDS: cube 0.05-0.08 each; tall 0.04-0.07 x 0.06-0.10 x "
            "0.14-0.24; flat 0.05-0.08 x 0.10-0.20 x 0.035-0.05; carton 0.05-0.07 x 0.15-0.22 x "
            "0.18-0.26"),
    "mug": (7, make_mug, "body r 0.032-0.045 h 0.080-0.120; C handle on +x: bar 0.010-0.014 "
            "thick, 0.035-0.042 off the wall"),
    "jug": (6, make_jug, "tapered body r 0.040-0.055 (bottom) -> 0.030-0.040 (top), h "
            "0.140-0.220; handle bar on +x 0.012-0.016 thick, 0.035-0.042 off the wall"),
    "pot": (7, make_pot, "body r 0.045-0.100 h 0.060-0.140 + lid (0.008 thick), body and lid "
            "0.12-0.20 kg; two loop handles on +-x: bar r 0.005-0.007, 0.040-0.048 out from the "
            "wall, span 0.070-0.090"),
    "pan": (6, make_pan, "body r 0.060-0.110 h 0.040-0.070; straight handle on +x 0.120-0.180 "
            "long, round (capsule r 0.009-0.013) or flat (0.024-0.032 wide, 0.010-0.014 thick)"),
    "hammer": (6, make_hammer, "head along y 0.080-0.120 long, section 0.026-0.034 (box or "
               "cylinder); round handle r 0.009-0.012, 0.180-0.260 along +x"),
    "flat_tool": (6, make_flat_tool, "brush head 0.08-0.14 x 0.040-0.065 x 0.030-0.045 or "
                  "spatula/scraper head 0.06-0.10 x 0.05-0.09 x 0.020-0.030; flat handle "
                  "0.020-0.030 wide, 0.008-0.012 thick, 0.100-0.180 along +x"),
    "pebble": (8, make_pebble, "convex hull of 48 points on a dome of semi-axes a 0.025-0.045, "
               "b 0.020-0.040, c 0.020-0.045 (x 1.0-1.8 in z) over a flat elliptic base"),
}


def build_library() -> list[ObjectSpec]:
    specs = []
    for k, (family, (count, builder, _)) in enumerate(FAMILIES.items()):
        rng = np.random.default_rng(SEED + k)
        specs += [builder(rng, i) for i in range(count)]
    return specs


def all_files(specs) -> dict[str, str]:
    out = {}
    for s in specs:
        out.update(files_of(s))
    return out


def write_all(specs, out_dir: Path = OUT_DIR, check: bool = False) -> list[str]:
    """Writes (or with ``check`` compares) every file; returns the problems found."""
    files = all_files(specs)
    problems = []
    if check:
        for name, text in files.items():
            p = out_dir / name
            if not p.is_file() or p.read_text() != text:
                problems.append(f"differs: {p}")
        if out_dir.is_dir():
            for p in out_dir.iterdir():
                if p.suffix in (".sdf", ".obj") and p.name not in files:
                    problems.append(f"not generated: {p}")
        return problems
    out_dir.mkdir(parents=True, exist_ok=True)
    for p in out_dir.iterdir():
        if p.suffix in (".sdf", ".obj") and p.name not in files:
            p.unlink()
    for name, text in files.items():
        (out_dir / name).write_text(text)
    return problems


# --- the rest test ------------------------------------------------------------------------------

def check_stable(spec: ObjectSpec, duration: float = 1.0, drop: float = 0.001) -> dict:
    """Drops the object ``drop`` above the table and simulates ``duration`` s; how far it moved."""
    from pydrake.math import RigidTransform
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder

    from partgrasp_drake.world.models import TABLE_URI, add_package

    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(
        time_step=0.002, contact_model="point", discrete_contact_approximation="sap"), builder)
    parser = Parser(plant)
    add_package(parser)
    parser.AddModels(url=TABLE_URI)
    (inst,) = parser.AddModels(url=spec.uri)
    plant.Finalize()
    body = plant.GetBodyByName("body", inst)
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    pctx = plant.GetMyMutableContextFromRoot(ctx)
    X0 = RigidTransform([0.0, 0.0, spec.size()[2] / 2 + drop])
    plant.SetFreeBodyPose(pctx, body, X0)
    sim = Simulator(diagram, ctx)
    sim.AdvanceTo(duration)
    X1 = plant.EvalBodyPoseInWorld(pctx, body)
    d = X1.translation() - X0.translation()
    d[2] += drop  # settling the 1 mm drop is not a move
    angle = math.degrees((X0.rotation().inverse() @ X1.rotation()).ToAngleAxis().angle())
    moved = float(np.linalg.norm(d))
    return {"name": spec.name, "moved_m": moved, "turned_deg": angle,
            "stable": moved < 0.005 and angle < 3.0}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true",
                    help="regenerate in memory; fail if a committed file differs")
    ap.add_argument("--check-stable", nargs="*", metavar="NAME",
                    help="simulate every object (or the named ones) resting on the table")
    args = ap.parse_args(argv)
    specs = build_library()
    if args.check_stable is not None:
        chosen = [s for s in specs if not args.check_stable or s.name in args.check_stable]
        bad = 0
        for s in chosen:
            r = check_stable(s)
            bad += not r["stable"]
            print(f"{'ok  ' if r['stable'] else 'FAIL'} {s.name:12s} moved "
                  f"{r['moved_m'] * 1000:6.2f} mm  turned {r['turned_deg']:5.2f} deg")
        print(f"{len(chosen) - bad}/{len(chosen)} stable")
        return 1 if bad else 0
    problems = write_all(specs, check=args.check)
    if problems:
        print("\n".join(problems))
        print("out of date: run examples/library/make_library.py")
        return 1
    total = sum(len(t) for t in all_files(specs).values())
    for fam in FAMILIES:
        fs = [s for s in specs if s.family == fam]
        print(f"{fam:10s} {len(fs):2d} objects, {min(s.mass() for s in fs):.3f}-"
              f"{max(s.mass() for s in fs):.3f} kg")
    print(f"{'checked' if args.check else 'wrote'} {len(all_files(specs))} files "
          f"({total / 1e6:.2f} MB) for {len(specs)} objects in {OUT_DIR.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
