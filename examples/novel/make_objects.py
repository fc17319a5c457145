"""Generates the novel-object set: ``models/objects/novel/*.sdf``.

Run from the repository root (or anywhere)::

    .venv/bin/python examples/novel/make_objects.py [--check]

Every object is one rigid link built from primitives (boxes, z-axis cylinders,
spheres, ellipsoids); each primitive is both a visual (with a colour) and a
collision geometry with mu = 0.8. Each primitive carries the mass of that piece
of the object (a can's liquid included); the link's inertia is the sum of the
pieces' solid inertias (pydrake ``SpatialInertia.Solid*WithMass``), shifted to
the composite centre of mass and written about it.

Frames: each object is designed in a build frame B (z = 0 at its bottom, z up)
and then written with its object frame O at the centre of its axis-aligned
bounding box, axes parallel to B. So the naive "centroid" grasp (top-down at
the bounding-box centre, 2 cm below the top) is ``X_OG = [0, 0, h/2 - 0.02]``,
rpy (180, 0, yaw) with the fingers closing across the narrower side.

``build_set()`` below is also the record of the hand-designed grasp of every
object on its intended part (``ObjectSpec.grasps``, designed in B;
``ObjectSpec.grasp_X_OG`` gives X_OG as translation in O, Drake roll-pitch-yaw
in degrees and the pre-grasp opening); ``check_objects.py`` simulates them. ``--check`` regenerates in memory and fails if a committed SDF
differs (nothing is written).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.multibody.tree import SpatialInertia

ROOT = Path(__file__).resolve().parents[2]
OUT_DIR = ROOT / "models" / "objects" / "novel"
URI_PREFIX = "package://partgrasp_drake/objects/novel/"
MU = 0.8


@dataclass(frozen=True)
class Part:
    """One primitive in the build frame B: ``kind`` in box / cylinder / sphere / ellipsoid.

    ``dims``: box (lx, ly, lz); cylinder (radius, length) along z of B; sphere
    (radius,); ellipsoid (a, b, c). ``center`` is the primitive's centre in B
    (only axis-aligned primitives are used, so no rotation). ``mass`` in kg.
    """

    name: str
    kind: str
    dims: tuple
    center: tuple
    mass: float
    rgba: tuple

    def half_extents(self) -> np.ndarray:
        d = self.dims
        if self.kind == "box":
            return np.array(d, float) / 2
        if self.kind == "cylinder":
            return np.array([d[0], d[0], d[1] / 2])
        if self.kind == "sphere":
            return np.array([d[0]] * 3, float)
        if self.kind == "ellipsoid":
            return np.array(d, float)
        raise ValueError(f"part {self.name}: unknown kind {self.kind!r}")

    def spatial_inertia(self) -> SpatialInertia:
        """About the part's own centre, expressed in B."""
        d, m = self.dims, self.mass
        if self.kind == "box":
            return SpatialInertia.SolidBoxWithMass(m, *d)
        if self.kind == "cylinder":
            return SpatialInertia.SolidCylinderWithMass(m, d[0], d[1], [0.0, 0.0, 1.0])
        if self.kind == "sphere":
            return SpatialInertia.SolidSphereWithMass(m, d[0])
        if self.kind == "ellipsoid":
            return SpatialInertia.SolidEllipsoidWithMass(m, *d)
        raise ValueError(f"part {self.name}: unknown kind {self.kind!r}")

    def geometry_xml(self) -> str:
        d = self.dims
        if self.kind == "box":
            return f"<box><size>{_f(d[0])} {_f(d[1])} {_f(d[2])}</size></box>"
        if self.kind == "cylinder":
            return (f"<cylinder><radius>{_f(d[0])}</radius>"
                    f"<length>{_f(d[1])}</length></cylinder>")
        if self.kind == "sphere":
            return f"<sphere><radius>{_f(d[0])}</radius></sphere>"
        if self.kind == "ellipsoid":
            return (f"<ellipsoid><radii>{_f(d[0])} {_f(d[1])} {_f(d[2])}</radii>"
                    "</ellipsoid>")
        raise ValueError(f"part {self.name}: unknown kind {self.kind!r}")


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
    group: str                 # "easy" or "hard"
    description: str           # one line: what it is and its size
    intended_part: str         # which part the set means to be grasped
    parts: list[Part]
    grasps: list[Grasp] = field(default_factory=list)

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
            # Each part's inertia about its centre Pcen (axes of B = axes of O), shifted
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
        pose = f"<pose>{_f(c[0])} {_f(c[1])} {_f(c[2])} 0 0 0</pose>"
        geom = p.geometry_xml()
        lines += [
            f'      <visual name="{p.name}_visual">',
            f"        {pose}",
            f"        <geometry>{geom}</geometry>",
            f"        <material><diffuse>{_rgba(p.rgba)}</diffuse></material>",
            "      </visual>",
            f'      <collision name="{p.name}">',
            f"        {pose}",
            f"        <geometry>{geom}</geometry>",
            "        <drake:proximity_properties>",
            f"          <drake:mu_dynamic>{_f(MU)}</drake:mu_dynamic>",
            f"          <drake:mu_static>{_f(MU)}</drake:mu_static>",
            "        </drake:proximity_properties>",
            "      </collision>",
        ]
    lines += ["    </link>", "  </model>", "</sdf>", ""]
    return "\n".join(lines)


# --- the set ----------------------------------------------------------------------------------
# Colours
RED, WHITE, SILVER = (0.80, 0.10, 0.12, 1), (0.95, 0.95, 0.93, 1), (0.75, 0.76, 0.78, 1)
GREEN, BLUE, ORANGE = (0.20, 0.60, 0.25, 1), (0.20, 0.35, 0.75, 1), (0.95, 0.55, 0.15, 1)
BLACK, GLASS, YELLOW = (0.12, 0.12, 0.13, 1), (0.55, 0.75, 0.80, 1), (0.95, 0.85, 0.30, 1)
STEEL, CREAM = (0.55, 0.57, 0.60, 1), (0.95, 0.90, 0.75, 1)


def _cyl(name, r, z0, z1, mass, rgba, x=0.0, y=0.0):
    """A vertical cylinder of radius r from height z0 to z1 (in B), axis at (x, y)."""
    return Part(name, "cylinder", (r, z1 - z0), (x, y, (z0 + z1) / 2), mass, rgba)


def _box(name, x0, x1, y0, y1, z0, z1, mass, rgba):
    return Part(name, "box", (x1 - x0, y1 - y0, z1 - z0),
                ((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2), mass, rgba)


def _feet(dx, dy, r, mass, rgba):
    """Four small spheres of radius r resting on z = 0 at (+-dx, +-dy), to be sunk into a
    flat bottom that starts a few mm above z = 0. Under Drake's point contact a flat
    face on the table touches at a single, wandering point, and a wide box creeps
    (1 cm in 4 s measured for this jerrycan): four feet give four steady contacts."""
    return [Part(f"foot_{i}", "sphere", (r,), (sx * dx, sy * dy, r), mass / 4, rgba)
            for i, (sx, sy) in enumerate(((1, 1), (-1, 1), (-1, -1), (1, -1)))]


def _side(z, azimuth_deg=0.0, width=0.09, name="side"):
    """A side grasp on a vertical axis through B's origin at height z: the gripper
    comes from azimuth ``azimuth_deg`` (0 = from +x of B) toward the axis, y of G up,
    fingers closing horizontally (the PoC demos' side grasps, rpy (90, 0, -90))."""
    return Grasp(name, (0.0, 0.0, z), (90.0, 0.0, azimuth_deg - 90.0), width)


def _top(x, y, z, yaw_deg=0.0, width=0.09, name="top"):
    """A top-down grasp (z of G down) with G at (x, y, z) in B, x of G at ``yaw_deg``."""
    return Grasp(name, (x, y, z), (180.0, 0.0, yaw_deg), width)


def build_set() -> list[ObjectSpec]:
    objs = []

    # ---- easy: isolated upright household shapes ----------------------------------------
    objs.append(ObjectSpec(
        "soda_bottle", "easy",
        "0.5 l PET soda bottle: body r 3.4 cm x 13 cm, dome shoulder, neck r 1.3 cm, cap",
        "the body band seen from the side (like the PoC side grasps), G at mid-body",
        [_cyl("body", 0.034, 0.0, 0.13, 0.42, GREEN),
         Part("shoulder", "ellipsoid", (0.034, 0.034, 0.035), (0.0, 0.0, 0.13), 0.07, GREEN),
         _cyl("neck", 0.013, 0.155, 0.19, 0.02, GREEN),
         _cyl("cap", 0.015, 0.188, 0.206, 0.01, RED)],
        [_side(0.07, 0.0, 0.09, "side_mid_body"), _top(0, 0, 0.186, 0, 0.06, "top_cap")]))

    objs.append(ObjectSpec(
        "tin_can", "easy",
        "food tin: r 3.65 cm x 11 cm with 4 mm rolled rims (r 3.8 cm) top and bottom",
        "the top rim / lid seen from above (PoC top-down grasps), G 2 cm below the top",
        [_cyl("body", 0.0365, 0.004, 0.106, 0.40, SILVER),
         _cyl("rim_bottom", 0.038, 0.0, 0.004, 0.015, SILVER),
         _cyl("rim_top", 0.038, 0.106, 0.110, 0.015, SILVER)],
        [_top(0, 0, 0.09, 0, 0.09, "top_rim"), _side(0.055, 0.0, 0.09, "side_mid")]))

    objs.append(ObjectSpec(
        "jam_jar", "easy",
        "glass jam jar: body r 3.3 cm x 10 cm with a wider screw lid r 3.6 cm x 1.8 cm",
        "the lid and body top seen from above, G 2 cm below the top",
        [_cyl("body", 0.033, 0.0, 0.10, 0.36, GLASS),
         _cyl("lid", 0.036, 0.10, 0.118, 0.03, YELLOW)],
        [_top(0, 0, 0.098, 0, 0.09, "top_lid"), _side(0.05, 0.0, 0.09, "side_mid")]))

    objs.append(ObjectSpec(
        "thermos", "easy",
        "vacuum flask: body r 3.5 cm x 18 cm, cup-lid r 3.7 cm x 4.5 cm on top (22.5 cm tall)",
        "a long cylinder section seen from the side, G at mid-body",
        [_cyl("body", 0.035, 0.0, 0.18, 0.50, BLUE),
         _cyl("cup_lid", 0.037, 0.18, 0.225, 0.08, BLACK)],
        [_side(0.09, 0.0, 0.09, "side_mid_body"), _top(0, 0, 0.205, 0, 0.09, "top_lid")]))

    objs.append(ObjectSpec(
        "juice_carton", "easy",
        "juice carton 5.5 x 8.5 x 15 cm with a screw cap (r 1.4 cm) near one end",
        "the top of the 5.5 cm-wide box seen from above (PoC pinch), G 1.5 cm below the top",
        [_box("carton", -0.0275, 0.0275, -0.0425, 0.0425, 0.0, 0.15, 0.58, ORANGE),
         _cyl("cap", 0.014, 0.15, 0.165, 0.01, WHITE, y=0.022)],
        [_top(0, -0.01, 0.135, 0, 0.07, "pinch_top")]))

    objs.append(ObjectSpec(
        "spray_can", "easy",
        "aerosol can: body r 3.25 cm x 15 cm, plastic cap r 3.1 cm x 4.5 cm (19.5 cm tall)",
        "the body band seen from the side, G at mid-body (or the cap from above)",
        [_cyl("body", 0.0325, 0.0, 0.15, 0.30, RED),
         _cyl("cap", 0.031, 0.15, 0.195, 0.03, WHITE)],
        [_side(0.075, 0.0, 0.09, "side_mid_body"), _top(0, 0, 0.175, 0, 0.09, "top_cap")]))

    # ---- hard: a part must be chosen ------------------------------------------------------
    objs.append(ObjectSpec(
        "table_lamp", "hard",
        "table lamp: steel base r 7.5 cm x 2 cm, column r 3.4 cm x 13 cm, drum shade "
        "r 7.5 cm x 7 cm (15 cm wide, 22 cm tall)",
        "the column (a ~7 cm vertical cylinder) seen from the side, G at 8.5 cm height; "
        "the shade (15 cm) does not fit the 11 cm opening",
        [_cyl("base", 0.075, 0.0, 0.02, 0.32, STEEL),
         _cyl("column", 0.034, 0.02, 0.15, 0.14, CREAM),
         _cyl("shade", 0.075, 0.15, 0.22, 0.08, WHITE)],
        [_side(0.085, 0.0, 0.09, "side_column")]))

    objs.append(ObjectSpec(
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
        [_top(0.13, 0.0, 0.07, 90.0, 0.07, "pinch_handle")]))

    objs.append(ObjectSpec(
        "stock_pot", "hard",
        "lidded stock pot: body r 8 cm x 13 cm, flat lid r 8.3 cm x 1 cm (no knob), two box "
        "side handles 5 cm wide x 3 cm thick sticking out 4 cm (24 x 17 cm footprint); light "
        "(thin aluminium): at 0.35 kg a planner's grasp tilted 10 deg rotated out",
        "a side handle's top (a ~5 cm-wide box seen from above, like the PoC pinch), "
        "closing across it tangentially",
        [_cyl("pot", 0.08, 0.0, 0.13, 0.18, SILVER),
         _cyl("lid", 0.083, 0.13, 0.14, 0.06, SILVER),
         _box("handle_pos", 0.075, 0.12, -0.025, 0.025, 0.09, 0.12, 0.025, BLACK),
         _box("handle_neg", -0.12, -0.075, -0.025, 0.025, 0.09, 0.12, 0.025, BLACK)],
        [_top(0.10, 0.0, 0.105, 90.0, 0.07, "pinch_handle_pos"),
         _top(-0.10, 0.0, 0.105, 90.0, 0.07, "pinch_handle_neg")]))

    objs.append(ObjectSpec(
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
         _top(0.055, 0.0, 0.198, 90.0, 0.09, "top_cap_across")]))

    objs.append(ObjectSpec(
        "flared_vase", "hard",
        "glass vase: round body r 7 cm on a foot r 4.5 cm, neck r 3.4 cm, flared lip "
        "r 7 cm x 1.2 cm at the top (14 cm wide, 21.2 cm tall)",
        "the neck (a ~7 cm vertical cylinder) seen from the side, G at 16.5 cm height; "
        "the 14 cm lip does not fit the 11 cm opening",
        [_cyl("foot", 0.045, 0.0, 0.015, 0.08, GLASS),
         Part("belly", "sphere", (0.07,), (0.0, 0.0, 0.075), 0.30, GLASS),
         _cyl("neck", 0.034, 0.13, 0.20, 0.08, GLASS),
         _cyl("lip", 0.07, 0.20, 0.212, 0.05, GLASS)],
        [_side(0.165, 0.0, 0.09, "side_neck")]))
    return objs


def write_all(specs, out_dir: Path = OUT_DIR, check: bool = False) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    paths, stale = [], []
    for spec in specs:
        path = out_dir / f"{spec.name}.sdf"
        text = sdf_text(spec)
        if check:
            if not path.is_file() or path.read_text() != text:
                stale.append(path)
        else:
            path.write_text(text)
        paths.append(path)
    if stale:
        raise SystemExit("out of date (run make_objects.py): " + ", ".join(map(str, stale)))
    return paths


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true",
                    help="fail if a committed SDF differs from what would be generated")
    args = ap.parse_args(argv)
    specs = build_set()
    for path in write_all(specs, check=args.check):
        print(("ok " if args.check else "wrote ") + str(path.relative_to(ROOT)))
    for s in specs:
        sx, sy, sz = s.size()
        print(f"  {s.name:13s} {s.group:4s} {sx * 100:5.1f} x {sy * 100:5.1f} x {sz * 100:5.1f} cm"
              f"  {s.mass():.3f} kg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
