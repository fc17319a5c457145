"""Scripted teacher: demonstrated grasps on the training library -> ``demos_raw.yaml``.

Run from anywhere (after ``make_library.py``)::

    python examples/library/teach.py [--out examples/library/demos_raw.yaml] [--report]

For every object of ``make_library.build_library()`` (resting z up on the table,
as the learner expects) a per-family rule proposes grasps from the object's
named dimensions (``spec.params``, build frame B, z = 0 on the table):

* round bodies (cans, bottles, jars, mugs, jugs, narrow pots, pebbles): side
  grasps at several heights and approach azimuths (``parallel``: G on the axis,
  approach horizontal, y of G up, fingers closing horizontally), top grasps with
  G 2 cm below the top (``cylindrical``: z of G down), shallow pinches 1 cm
  below rims, caps and knobs (``pinch``);
* boxes: top-down and side grasps closing across a face (``parallel``), pinches
  at an end of the top;
* handles: across the bar with the closing line pointing at the body (mug and
  jug bars from the side, pot loop handles from above: the centre of mass lies
  on the closing line, so gravity loads the pads' length, not their torsion),
  at the root of a mug's upper stub (``pinch``), and across long pan, hammer
  and tool handles at their root and along them (``parallel`` for round bars,
  ``pinch`` for flat ones);
* tool heads: top-down across the head (``parallel``).

Each proposal is then checked against the object's own collision geometry
(``partgrasp_drake.world.objects.load_object(uri).sample_surface``, 3 mm spacing,
in G) and the gripper's boxes (``partgrasp_drake.world.gripper.DEFAULT_GRIPPER``):

* width: the extent across the closing direction (x of G) of the solid piece of
  the object that contains G, within the pads' band (|y| <= 10 mm, |z| <= 15 mm;
  tested on a 1 mm grid with the collision shapes' own inside test), plus a clearance
  per side of 17.5 mm, lowered in steps down to 8 mm when the opening
  (110 mm) or a neighbouring part of the object does not leave room;
* the fingers and palm at that opening clear the object (2 mm margin) at the
  grasp, all along the 10 cm approach and on the vertical descent to the
  pre-grasp, and the whole gripper stays 5 mm above the table top;
* G lies inside the object (something is between the pads), and no surface point
  of the pads' band lies where a finger is (within 3 mm inside the pad to the
  finger's back).

A proposal that fails is dropped (``--report`` lists them). X_OG is written
in the object frame O (bounding-box centre) with Drake roll-pitch-yaw in degrees.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections import Counter
from pathlib import Path

import numpy as np
from pydrake.math import RollPitchYaw, RotationMatrix

sys.path.insert(0, str(Path(__file__).resolve().parent))
from make_library import FAMILIES, ObjectSpec, build_library  # noqa: E402

from partgrasp_drake.world.gripper import DEFAULT_GRIPPER as GRIP  # noqa: E402
from partgrasp_drake.world.objects import load_object  # noqa: E402

HERE = Path(__file__).resolve().parent
OUT = HERE / "demos_raw.yaml"
CLEARANCES = (0.0175, 0.015, 0.012, 0.010, 0.008)
TABLE_MARGIN = 0.005
MARGIN = 0.002
SPACING = 0.003
TOP_MIN_Z = 0.024          # a top-down G this high keeps the fingertips (18 mm below) 6 mm up


# --- orientations -------------------------------------------------------------------------------

def R_axes(x, z) -> np.ndarray:
    x, z = np.asarray(x, float), np.asarray(z, float)
    x, z = x / np.linalg.norm(x), z / np.linalg.norm(z)
    return np.column_stack([x, np.cross(z, x), z])


def R_top(yaw_deg) -> np.ndarray:
    """z of G down, x of G at ``yaw_deg`` in the table plane (rpy 180, 0, yaw)."""
    a = math.radians(yaw_deg)
    return R_axes([math.cos(a), math.sin(a), 0], [0, 0, -1])


def R_side(az_deg) -> np.ndarray:
    """Approach horizontally from azimuth ``az_deg`` toward the axis, y of G up
    (rpy 90, 0, az - 90): fingers close horizontally, tangentially."""
    a = math.radians(az_deg)
    return R_axes([math.sin(a), -math.cos(a), 0], [-math.cos(a), -math.sin(a), 0])


class Proposal:
    def __init__(self, name, gtype, p_B, R_BG):
        self.name, self.type = name, gtype
        self.p_B, self.R = np.asarray(p_B, float), np.asarray(R_BG, float)


def top(name, gtype, x, y, z, yaw=0.0):
    return Proposal(name, gtype, (x, y, max(z, TOP_MIN_Z)), R_top(yaw))


def side(name, z, az, x=0.0, y=0.0, gtype="parallel"):
    return Proposal(name, gtype, (x, y, z), R_side(az))


def _heights(lo, hi, fracs, h):
    return sorted({round(min(max(f * h, lo), hi), 4) for f in fracs})


# --- per-family rules (build frame B) -----------------------------------------------------------

def rules_can(p):
    r, h = p["r"], p["h"]
    out = []
    for z in _heights(0.035, h - 0.02, (0.3, 0.5, 0.75), h):
        for az in (0, 135):
            out.append(side(f"side_z{z * 100:.0f}_az{az}", z, az))
    out += [top("top_y0", "cylindrical", 0, 0, h - 0.02, 0),
            top("top_y90", "cylindrical", 0, 0, h - 0.02, 90),
            top("rim_pinch", "pinch", 0, 0, h - 0.01, 45)]
    return out


def rules_bottle(p):
    h, hb = p["h"], p["hb"]
    out = [side(f"side_body_z{z * 100:.0f}_az{az}", z, az)
           for z in _heights(0.035, hb - 0.02, (0.25, 0.45, 0.7), hb) for az in (0, 120)]
    zn = (p["z_shoulder_top"] + p["z_neck_top"]) / 2
    out += [side("side_neck", zn, 60),
            top("top_cap", "cylindrical", 0, 0, h - 0.012, 0),
            top("top_cap_y90", "cylindrical", 0, 0, h - 0.012, 90),
            top("cap_pinch", "pinch", 0, 0, h - 0.007, 45)]
    return out


def rules_jar(p):
    hb = p["h_body"]
    out = [side(f"side_z{z * 100:.0f}_az{az}", z, az)
           for z in _heights(0.035, hb - 0.02, (0.35, 0.65), hb) for az in (0, 90)]
    zl = p["z_lid_top"]
    out += [top("top_lid", "cylindrical", 0, 0, zl - 0.015, 0),
            top("top_lid_y90", "cylindrical", 0, 0, zl - 0.015, 90),
            top("lid_rim_pinch", "pinch", 0, 0, zl - 0.008, 30)]
    if p["rk"] > 0:
        out.append(top("knob_pinch", "pinch", 0, 0, p["h"] - 0.006, 0))
    return out


def rules_box(p):
    sx, sy, h = p["sx"], p["sy"], p["h"]
    out = [top("top_across_x", "parallel", 0, 0, h - 0.02, 0),
           top("top_across_x_flip", "parallel", 0, 0, h - 0.02, 180)]
    if sy >= 0.12:
        out += [top("top_across_x_end", "parallel", 0, sy / 4, h - 0.02, 0)]
    if sy <= 0.08:
        out.append(top("top_across_y", "parallel", 0, 0, h - 0.02, 90))
    if h >= 0.07:
        out += [side("side_from_y", h / 2, 270), side("side_from_-y", 0.6 * h, 90)]
        if sy <= 0.08:
            pass
    out.append(top("top_end_pinch", "pinch", 0, sy / 2 - 0.015, h - 0.01, 0))
    return out


def _bar_side(name, bar_x, z, from_neg_y=True):
    """Across a vertical handle bar at x = bar_x: approach along y, closing along x
    (radially: the closing line runs through the body's axis)."""
    zg = [0, 1, 0] if from_neg_y else [0, -1, 0]
    return Proposal(name, "parallel", (bar_x, 0.0, z), R_axes([1, 0, 0], zg))


def rules_mug(p):
    r, h = p["r"], p["h"]
    out = [side("side_back", 0.5 * h, 180), side("side_left", 0.45 * h, 90),
           side("side_right", 0.55 * h, 270),
           top("top_body", "cylindrical", 0, 0, h - 0.02, 90),
           top("rim_pinch", "pinch", 0, 0, h - 0.01, 90)]
    zm = (p["z_lo"] + p["z_hi"]) / 2
    out += [_bar_side("handle_bar_from_-y", p["bar_x"], zm, True),
            _bar_side("handle_bar_from_+y", p["bar_x"], zm, False),
            top("handle_root_pinch", "pinch", r + 0.013, 0, p["z_stub_top"] - 0.007, 90)]
    return out


def rules_jug(p):
    h, r0 = p["h"], p["r0"]
    out = [side("side_low_back", 0.3 * h, 180), side("side_low_left", 0.35 * h, 90),
           side("side_mid_right", 0.5 * h, 270),
           top("top_body", "cylindrical", 0, 0, h - 0.02, 90)]
    for f, fr in (("low", 0.3), ("high", 0.7)):
        z = p["z_lo"] + fr * (p["z_hi"] - p["z_lo"])
        out.append(_bar_side(f"handle_bar_{f}", p["bar_x"], z, f == "low"))
    return out


def rules_pot(p):
    r, h, bx, zh, span = p["r"], p["h"], p["bar_x"], p["zh"], p["span"]
    out = []
    for s, tag in ((1, "pos"), (-1, "neg")):
        yaw = 0 if s > 0 else 180
        out.append(top(f"handle_{tag}_across", "parallel", s * bx, 0, zh, yaw))
        out.append(top(f"handle_{tag}_along", "parallel", s * bx, span / 4 * s, zh, yaw))
    if r <= 0.046:
        out += [side("side_body", 0.45 * h, 90), top("top_lid", "cylindrical", 0, 0, h - 0.02, 90)]
    return out


def rules_pan(p):
    r, zh, L = p["r"], p["zh"], p["L"]
    t = "pinch" if p["flat"] else "parallel"
    return [top("handle_root", t, r + 0.025, 0, zh, 90),
            top("handle_root_flip", t, r + 0.03, 0, zh, 270),
            top("handle_along", t, r + 0.05, 0, zh, 90)]


def rules_hammer(p):
    hl, hs, z = p["head_l"], p["head_s"], p["z"]
    top_z = p["h"]
    x0 = hs / 2
    return [top("head_pos_y", "parallel", 0, 0.3 * hl, top_z - 0.012, 0),
            top("head_neg_y", "parallel", 0, -0.3 * hl, top_z - 0.012, 180),
            top("handle_root", "parallel", x0 + 0.022, 0, z, 90),
            top("handle_near", "parallel", x0 + 0.045, 0, z, 270),
            top("handle_along", "parallel", 0.35 * p["L"], 0, z, 90)]


def rules_flat_tool(p):
    bl, bw, bh, z, L = p["bl"], p["bw"], p["bh"], p["z"], p["L"]
    out = [top("head_across", "parallel", 0, 0, bh + 0.002 - 0.015, 90),
           top("head_across_side", "parallel", -bl / 4, 0, bh + 0.002 - 0.015, 270)]
    x0 = bl / 2
    out += [top("handle_root_pinch", "pinch", x0 + 0.022, 0, z, 90),
            top("handle_near_pinch", "pinch", x0 + 0.04, 0, z, 270),
            top("handle_along_pinch", "pinch", x0 + 0.3 * L, 0, z, 90)]
    return out


def rules_pebble(p):
    h = p["h"]
    out = [top(f"top_y{y}", "cylindrical", 0, 0, h - 0.018, y) for y in (0, 60, 120)]
    if h >= 0.045:
        out += [side(f"side_az{az}", max(0.032, 0.5 * h), az) for az in (0, 90)]
    out.append(top("top_pinch", "pinch", 0, 0, h - 0.008, 30))
    return out


RULES = {"can": rules_can, "bottle": rules_bottle, "jar": rules_jar, "box": rules_box,
         "mug": rules_mug, "jug": rules_jug, "pot": rules_pot, "pan": rules_pan,
         "hammer": rules_hammer, "flat_tool": rules_flat_tool, "pebble": rules_pebble}


# --- the geometric check --------------------------------------------------------------------------

def _to_G(p_BQ, p_BG, R_BG):
    return (p_BQ - p_BG) @ R_BG


def _hits(p_GQ, width, offset=np.zeros(3)) -> bool:
    """Any point inside the gripper (grown by MARGIN), the gripper displaced by ``offset``
    (in G)."""
    return any(b.contains(p_GQ - offset, MARGIN).any() for b in GRIP.boxes(width))


def _inside(model, p_OQ) -> np.ndarray:
    """Mask of points (in O) inside any collision shape of ``model``."""
    inside = np.zeros(len(p_OQ), bool)
    for sh in model.shapes:
        X_SO = np.linalg.inv(sh.X_OS)
        inside |= sh.contains(p_OQ @ X_SO[:3, :3].T + X_SO[:3, 3], 0.0)
    return inside


_XS = np.arange(-0.060, 0.0605, 0.001)
_BAND = np.array([(x, y, z) for x in _XS for y in (-0.01, 0.0, 0.01)
                  for z in (-0.015, -0.0075, 0.0, 0.0075, 0.015)])


def grasped_extent(model, p_BO, prop) -> float:
    """Half-extent along x of G of the solid piece of the object around G in the pads' band:
    the occupied interval of x (any y, z of the band) that contains x = 0; 0 if G is not
    inside the object."""
    p_OQ = _BAND @ prop.R.T + (prop.p_B - p_BO)
    occ = _inside(model, p_OQ).reshape(len(_XS), -1).any(axis=1)
    i0 = len(_XS) // 2
    if not occ[i0]:
        return 0.0
    lo = hi = i0
    while lo > 0 and occ[lo - 1]:
        lo -= 1
    while hi < len(_XS) - 1 and occ[hi + 1]:
        hi += 1
    return float(max(abs(_XS[lo]), abs(_XS[hi]))) + 0.0005


def pads_band_ok(p_GQ, width) -> bool:
    """No surface point of the object where the fingers are in the pads' band."""
    band = ((np.abs(p_GQ[:, 1]) <= GRIP.pad_width_y / 2) & (np.abs(p_GQ[:, 2]) <= GRIP.pad_length_z / 2))
    ax = np.abs(p_GQ[band, 0])
    return not np.any((ax > width / 2 - 0.003) & (ax < width / 2 + GRIP.pad_inset + GRIP.finger_thickness_x))


def evaluate(prop: Proposal, p_BQ: np.ndarray, model, p_BO) -> tuple[float | None, str]:
    """(width, "") if the proposal is feasible, else (None, why)."""
    p_GQ = _to_G(p_BQ, prop.p_B, prop.R)
    e = grasped_extent(model, p_BO, prop)
    if e <= 0:
        return None, "G is not inside the object"
    # the table as points too: lowest world z of the gripper's boxes
    for clr in CLEARANCES:
        w = round(2 * (e + clr), 3)
        if w > GRIP.stroke:
            continue
        low = min((prop.R @ b.corners().T)[2].min() for b in GRIP.boxes(w)) + prop.p_B[2]
        if low < TABLE_MARGIN:
            return None, f"gripper {low * 1000:.1f} mm above the table"
        if _hits(p_GQ, w) or not pads_band_ok(p_GQ, w):
            continue
        z_G = np.array([0, 0, 1.0])
        R_GB = prop.R.T
        path = [-d * z_G for d in np.linspace(0.01, 0.10, 10)]
        path += [-0.10 * z_G + R_GB @ np.array([0, 0, dz]) for dz in np.linspace(0.02, 0.30, 15)]
        if any(_hits(p_GQ, w, off) for off in path):
            continue
        return w, ""
    return None, f"no opening fits (part {2 * e * 1000:.0f} mm, or a collision)"


def teach(specs, report=False):
    objects, grasps, dropped = {}, [], []
    for spec in specs:
        model = load_object(spec.uri)
        p_OQ, _ = model.sample_surface(SPACING, seed=0)
        p_BO = spec.p_BO()
        p_BQ = p_OQ + p_BO
        objects[spec.name] = spec.uri
        for prop in RULES[spec.family](spec.params):
            w, why = evaluate(prop, p_BQ, model, p_BO)
            if w is None:
                dropped.append((spec.name, prop.name, why))
                continue
            rpy = RollPitchYaw(RotationMatrix(prop.R)).vector()
            rpy = [round(math.degrees(a), 3) + 0.0 for a in rpy]
            t = [round(float(v), 4) + 0.0 for v in prop.p_B - p_BO]
            grasps.append({"object": spec.name, "type": prop.type, "name": prop.name,
                           "family": spec.family, "translation": t, "rpy_deg": rpy, "width": w})
    if report:
        for d in dropped:
            print("dropped %-12s %-22s %s" % d)
    return objects, grasps, dropped


def _num(v) -> str:
    s = f"{v:.4f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def yaml_text(objects, grasps) -> str:
    lines = [
        "# Training library demonstrations, written by examples/library/teach.py from the",
        "# objects of examples/library/make_library.py: do not edit by hand.",
        "# X_OG = the gripper frame G in the object frame O (bounding-box centre, z up as the",
        "# object rests); rpy_deg = Drake roll-pitch-yaw in degrees; width = pre-grasp opening (m).",
        "# Each grasp's comment names the rule that proposed it (see teach.py).",
        "objects:"]
    lines += [f"  {n}: {{model: \"{u}\"}}" for n, u in objects.items()]
    lines.append("grasps:")
    fam = None
    for g in grasps:
        if g["family"] != fam:
            fam = g["family"]
            lines.append(f"  # --- {fam}")
        t = ", ".join(_num(v) for v in g["translation"])
        r = ", ".join(_num(v) for v in g["rpy_deg"])
        lines.append(f"  - {{object: {g['object']}, type: {g['type']}, width: {_num(g['width'])}, "
                     f"X_OG: {{translation: [{t}], rpy_deg: [{r}]}}}}  # {g['name']}")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--report", action="store_true", help="list the dropped proposals")
    args = ap.parse_args(argv)
    specs = build_library()
    objects, grasps, dropped = teach(specs, args.report)
    args.out.write_text(yaml_text(objects, grasps))
    c = Counter((g["family"], g["type"]) for g in grasps)
    for fam in FAMILIES:
        n = sum(v for (f, _), v in c.items() if f == fam)
        print(f"{fam:10s} {n:3d} grasps  " + "  ".join(
            f"{t} {c[(fam, t)]}" for t in ("cylindrical", "parallel", "pinch") if c[(fam, t)]))
    print(f"{len(grasps)} grasps on {len(objects)} objects ({len(dropped)} proposals dropped)"
          f" -> {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
