"""Families of graspable objects drawn at random: a broad distribution for experience
collection (``make_objects``). Pure numpy and scipy.

Each family is a function of a ``numpy.random.Generator`` returning the object's convex
parts (point sets whose hulls are the parts, in a design frame D), its named dimensions and
a description; ``make_object(family, rng)`` finishes it into a ``GeneratedObject``. Sizes
in metres, uniform draws unless stated:

- ``hull``: the convex hull of 2-5 randomly posed boxes and cylinders, one part. Scaled in
  its rest pose so that its length (x at rest: across the footprint's narrowest direction
  y) is 3-9.5 cm, or, for about 1 in 5 (``wide``), 10-14 cm (near or beyond the gripper's
  110 mm stroke) with its width (y) at most 4-9 cm; at most 20 cm tall.
- ``chunk``: the convex hull of 3-8 randomly posed boxes and cylinders, broad both ways:
  scaled in its rest pose to a length of 7-16 cm and a width of 55-100 % of it (at least
  5 cm), so that across its narrowest side it is near, at or beyond the 110 mm stroke,
  and in height by the mean of those two scales (its own proportions), at most 15 cm.
- ``slab``: a box, disc or convex polygon prism lying flat: thickness 1-4 cm (at most 95 %
  of the width across, so it lies flat), sides 4-18 cm.
- ``bar``: a box (sides 1-4 cm) or cylinder (diameter 1-4 cm) 10-25 cm long.
- ``handled``: a box body (sides 4-14 cm) or cylinder body (diameter and height 4-14 cm)
  and a handle on its +x side, each part its own convex piece: ``loop`` (a bent bar of 3-5
  convex pieces, 0.8-2 cm wide, 0.6-1.2 cm thick, reaching 2-5 cm out), ``side_bar`` (a
  straight bar 5-12 cm long tilted up 0-25 degrees), ``rising`` (a bar 8-16 cm long rising
  at 35-70 degrees) or ``knob`` (1.5-3.5 cm across, 1-3 cm out); bars are boxes or
  cylinders 1-3 cm across.
- ``lidded``: a low box or cylinder body (4.5-14 cm across, 2-6 cm high, at most 60 %
  of its width) with a knob on its lid (1.5-4 cm across but at most half the body's width,
  1-3 cm high, within 10 % of the body's size of the lid's centre): two convex parts.
- ``upright``: a tall body standing on its base, as bottles, thermoses, vases and lamps
  stand: a cylinder (3 in 5) or box 4.5-10 cm across (a box's depth 60-100 % of its
  width), 12-28 cm high but at most 4 times its narrowest width; its top ``plain``,
  ``neck`` (a shoulder 1-4 cm high narrowing to a neck of 35-70 % of the body's width, at
  least 1.5 cm, 2-8 cm long) or ``flare`` (widening to 115-160 % of it, at most 14 cm,
  over 2-6 cm); 3 in 10 with a loop handle on the side (as ``handled``'s). It rests on
  its base (``standing_face``) when that is steady, as every draw so far is.
- ``stand``: a wide base (a disc, 3 in 5, or a square, 8-16 cm across, 1-2.5 cm high), a
  thin stem (1.5-3.5 cm across, 10-22 cm long) and a top: a ``shade`` (a frustum widening
  from 5-10 cm to 12-20 cm across over 5-12 cm, beyond the stroke: a lamp), a ``disc``
  (12-18 cm across, 1-2.5 cm thick) or a ``cap`` (3-7 cm across, 2-5 cm high: a
  candlestick). Where a hand can close is mostly the stem. It stands on its base when
  that is steady, else rests as the others do.

``upright`` and ``stand`` are drawn in ``tall_families``, the pieces the families share
(the loop handle, ``SINK``) are ``family_parts``'.

Every object: mass log-uniform in 0.05-1.5 kg, spread uniformly over the union of its
parts (overlaps counted once); its frame O at the centre of mass, axes those of D; its
resting orientation ``rest_rpy_deg`` from ``object_meshes.rest_face`` (of the faces of the
overall hull on which it tips over only when tilted 8 degrees or more, the one with the
lowest centre of mass; deterministic) and ``rest_rotation`` (x, y at rest as for hulls).
Parts that join sink 2-10 mm into the body. Under the rest face stand 3-6 sphere feet
(radius 3 mm, bottoms 1.5 mm below the face; ``object_meshes.feet_centres``), left out of
the mass properties (a few hundredths of a cm^3 of each lies outside the body).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .family_parts import SINK, _loop, _section, _u
from .object_meshes import (MIN_TIP_DEG, bar_points, box_points, central_inertia,
                            cylinder_points, feet_centres, flat_radius, hull_mesh, moments,
                            random_rotation, rest_face, rest_rotation, rpy_deg,
                            support_faces, tip_angle_deg, union_moments)
from .tall_families import stand, upright

MASS_RANGE = (0.05, 1.5)    # kg, log-uniform
FOOT_R = 0.003              # m: radius of the sphere feet under the rest face ...
LIFT = 0.0015               # m: ... whose bottoms are this far below it
PALETTE = [(0.80, 0.10, 0.12, 1), (0.95, 0.95, 0.93, 1), (0.75, 0.76, 0.78, 1),
           (0.20, 0.60, 0.25, 1), (0.20, 0.35, 0.75, 1), (0.95, 0.55, 0.15, 1),
           (0.12, 0.12, 0.13, 1), (0.55, 0.75, 0.80, 1), (0.95, 0.85, 0.30, 1),
           (0.60, 0.40, 0.25, 1), (0.50, 0.25, 0.60, 1)]


@dataclass
class GeneratedObject:
    """One object: convex ``parts`` [(vertices, outward triangles)] in its frame O (at the
    centre of mass), ``mass`` (kg), ``inertia`` about the centre of mass (3x3, kg m^2, axes
    of O), ``rest_rpy_deg`` (O in W at rest), ``size`` (extents in the rest pose: y the
    footprint's narrowest direction, x across it), the named dimensions ``params``, a
    ``description``, the parts' colours, the union's ``volume`` and the ``feet``."""

    family: str
    parts: list
    mass: float
    inertia: np.ndarray
    rest_rpy_deg: tuple
    size: np.ndarray
    params: dict = field(default_factory=dict)
    description: str = ""
    rgba: list = field(default_factory=list)
    volume: float = 0.0
    feet: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # sphere centres in O
    foot_radius: float = FOOT_R




# --- families -------------------------------------------------------------------------------

def _primitives(rng, k):
    """``k`` randomly posed boxes and cylinders (design units, about 1 across)."""
    pieces, kinds = [], []
    for _ in range(k):
        R, c = random_rotation(rng), rng.uniform(-0.35, 0.35, 3)
        if rng.random() < 0.5:
            pieces.append(box_points(rng.uniform(0.2, 1.0, 3), c, R))
            kinds.append("box")
        else:
            pieces.append(cylinder_points(_u(rng, 0.1, 0.5), _u(rng, 0.2, 1.0), c, R, n=16))
            kinds.append("cylinder")
    return np.vstack(pieces), kinds


def _scaled_at_rest(P, scale, uniform):
    """``P`` scaled along its rest-pose axes by ``scale(ext)`` (ext: extents at rest, x the
    longer footprint side), again while that changes the rest face; on the last try by
    ``uniform(ext)`` alike in every axis, which keeps the rest face."""
    for it in range(6):
        v, t = hull_mesh(P)
        vol, m1, _ = moments(v, t)
        com = m1 / vol
        R = rest_rotation(v, rest_face(v, com))
        ext = np.ptp((v - com) @ R.T, axis=0)   # x at rest is the longer (rest_rotation)
        s = scale(ext)
        if np.allclose(s, 1.0, atol=1e-9):
            break
        if it == 5:
            s[:] = uniform(ext)
        P = (((P - com) @ R.T) * s) @ R
    return P


def hull(rng):
    k = int(rng.integers(2, 6))
    P, kinds = _primitives(rng, k)
    wide = bool(rng.random() < 0.2)
    target = _u(rng, 0.10, 0.14) if wide else _u(rng, 0.03, 0.095)
    side_cap = _u(rng, 0.04, 0.09)

    def scale(ext):
        s = np.full(3, target / ext[0])
        if wide and ext[1] * s[1] > side_cap:
            s[1] = side_cap / ext[1]
        s[2] = min(s[2], 0.20 / ext[2])
        return s

    P = _scaled_at_rest(P, scale, lambda ext: min(target / ext[0], 0.20 / ext[2]))
    names = ", ".join(kinds)
    return [P], {"primitives": kinds, "wide": wide}, f"convex hull of {k} primitives ({names})"


def chunk(rng):
    k = int(rng.integers(3, 9))
    P, kinds = _primitives(rng, k)
    length = _u(rng, 0.07, 0.16)
    width = max(0.05, length * _u(rng, 0.55, 1.0))

    def scale(ext):
        s = np.array([length / ext[0], width / ext[1], 0.0])
        s[2] = min(math.sqrt(s[0] * s[1]), 0.15 / ext[2])   # its own proportions, capped
        return s

    P = _scaled_at_rest(P, scale, lambda ext: min(length / ext[0], 0.15 / ext[2]))
    names = ", ".join(kinds)
    return [P], {"primitives": kinds}, f"broad convex hull of {k} primitives ({names})"


def slab(rng):
    t = _u(rng, 0.01, 0.04)
    shape = str(rng.choice(["box", "disc", "polygon"], p=[0.5, 0.25, 0.25]))
    if shape == "box":
        a, b = _u(rng, 0.04, 0.18), _u(rng, 0.04, 0.18)
        t = max(0.01, min(t, 0.95 * min(a, b)))
        pts = box_points((a, b, t))
    elif shape == "disc":
        d = _u(rng, 0.04, 0.18)
        a = b = d
        t = max(0.01, min(t, 0.95 * 2 * flat_radius(d / 2)))
        pts = cylinder_points(d / 2, t)
    else:
        n = int(rng.integers(5, 9))
        ang = 2 * math.pi * (np.arange(n) + rng.uniform(-0.3, 0.3, n)) / n
        q = np.column_stack([np.cos(ang), np.sin(ang)]) * rng.uniform(0.7, 1.0, (n, 1))
        a, b = _u(rng, 0.04, 0.18), _u(rng, 0.04, 0.18)
        q = (q - q.min(axis=0)) / np.ptp(q, axis=0) * (a, b)
        q -= q.mean(axis=0)
        centre, edge = _polygon_inradius(q)
        t = max(0.01, min(t, 0.95 * 2 * edge))
        q -= centre
        pts = np.vstack([np.column_stack([q, np.full(n, z)]) for z in (-t / 2, t / 2)])
    return [pts], {"shape": shape, "thickness": t, "sides": [a, b]}, \
        f"{shape} slab {a * 100:.1f} x {b * 100:.1f} x {t * 100:.1f} cm"


def _polygon_inradius(q):
    """Centroid of a convex polygon's vertices and its distance to the nearest edge."""
    from scipy.spatial import ConvexHull

    eq = ConvexHull(q).equations
    c = q.mean(axis=0)
    return c, float(-(eq[:, :2] @ c + eq[:, 2]).max())


def bar(rng):
    L = _u(rng, 0.10, 0.25)
    round_ = bool(rng.random() < 0.5)
    if round_:
        section = [_u(rng, 0.01, 0.04)]
        pts = cylinder_points(section[0] / 2, L)
    else:
        section = [_u(rng, 0.01, 0.04), _u(rng, 0.01, 0.04)]
        pts = box_points((section[0], section[1], L))
    kind = "cylinder" if round_ else "box"
    dims = " x ".join(f"{s * 100:.1f}" for s in section)
    return [pts], {"length": L, "section": section, "round": round_}, \
        f"{kind} bar {L * 100:.1f} cm long, section {dims} cm"


def _body(rng, lo, hi, h_range=None, h_ratio=None):
    """A box or cylinder body standing on z = 0 in D, ``lo``-``hi`` across and ``h_range``
    high (at most ``h_ratio`` times its narrowest width); its points, size and +x face's x."""
    box = bool(rng.random() < 0.5)
    sx = _u(rng, lo, hi)
    sy = _u(rng, lo, hi) if box else sx
    h = _u(rng, *(h_range or (lo, hi)))
    if h_ratio is not None:
        h = min(h, h_ratio * min(sx, sy))
    if box:
        return "box", box_points((sx, sy, h), (0, 0, h / 2)), [sx, sy, h], sx / 2
    return "cylinder", cylinder_points(sx / 2, h, (0, 0, h / 2)), [sx, sx, h], \
        flat_radius(sx / 2)


def _straight(rng, kind, x_s, h):
    sec, round_ = _section(rng)
    s = max(sec)
    if kind == "side_bar":
        L, tilt, z0 = _u(rng, 0.05, 0.12), _u(rng, 0, 25), _u(rng, 0.3, 0.85) * h
    elif kind == "rising":
        L, tilt, z0 = _u(rng, 0.08, 0.16), _u(rng, 35, 70), _u(rng, 0.5, 0.9) * h
    else:  # knob
        L, tilt, z0 = _u(rng, 0.01, 0.03), 0.0, _u(rng, 0.3, 0.7) * h
        sec = [_u(rng, 0.015, 0.035)] if round_ else [_u(rng, 0.015, 0.035)] * 2
        s = max(sec)
    z0 = float(np.clip(z0, s / 2, h - s / 2))
    sink = SINK if kind == "knob" else min(0.01, x_s)
    p0 = np.array([x_s - sink, 0.0, z0])
    e = math.radians(tilt)
    p1 = np.array([x_s + L * math.cos(e), 0.0, z0 + L * math.sin(e)])
    return [bar_points(p0, p1, sec, round_)], {"length": L, "tilt_deg": tilt,
                                               "section": sec, "round": round_}


HANDLES = ("loop", "side_bar", "rising", "knob")


def handled(rng):
    body, pts, size, x_s = _body(rng, 0.04, 0.14)
    kind = HANDLES[int(rng.integers(len(HANDLES)))]
    if kind == "loop":
        pieces, hp = _loop(rng, x_s, size[2])
    else:
        pieces, hp = _straight(rng, kind, x_s, size[2])
    dims = " x ".join(f"{s * 100:.1f}" for s in size)
    return [pts] + pieces, {"body": body, "body_size": size, "handle": kind, **hp}, \
        f"{body} body {dims} cm with a {kind.replace('_', ' ')} handle"


def lidded(rng):
    body, pts, size, _ = _body(rng, 0.045, 0.14, (0.02, 0.06), 0.6)
    h = size[2]
    kw, kh = min(_u(rng, 0.015, 0.04), 0.5 * min(size[:2])), _u(rng, 0.01, 0.03)
    off = rng.uniform(-0.1, 0.1, 2) * np.array(size[:2])   # the knob stays on the lid
    round_ = bool(rng.random() < 0.5)
    c = (off[0], off[1], h + (kh - SINK) / 2)
    knob = (cylinder_points(kw / 2, kh + SINK, c) if round_
            else box_points((kw, kw, kh + SINK), c))
    dims = " x ".join(f"{s * 100:.1f}" for s in size)
    return [pts, knob], {"body": body, "body_size": size, "knob_size": [kw, kh],
                         "knob_round": round_}, \
        f"low {body} body {dims} cm with a {kw * 100:.1f} cm lid knob"


FAMILIES = {"hull": hull, "slab": slab, "bar": bar, "handled": handled, "lidded": lidded,
            "chunk": chunk, "upright": upright, "stand": stand}


# --- finishing -------------------------------------------------------------------------------

def standing_face(points, com) -> dict | None:
    """The face under the design frame's base (outward normal -z of D) when it is steady
    (tips over only when tilted ``MIN_TIP_DEG`` or more), else None: an ``upright`` object
    stands on its base, where ``rest_face`` would lay a tall one on its side."""
    base = min(support_faces(points, com), key=lambda f: f["normal"][2])
    return base if base["normal"][2] < -1 + 1e-6 and tip_angle_deg(base) >= MIN_TIP_DEG \
        else None


def make_object(family: str, rng: np.random.Generator) -> GeneratedObject:
    """One object of ``family`` drawn with ``rng`` (see the module doc)."""
    mass = float(np.exp(rng.uniform(*np.log(MASS_RANGE))))
    pieces, params, description = FAMILIES[family](rng)
    colour = list(PALETTE[int(rng.integers(len(PALETTE)))])
    parts = [hull_mesh(p) for p in pieces]
    vol, m1, _ = union_moments(parts)
    com = m1 / vol
    parts = [hull_mesh(np.round(v - com, 6) + 0.0) for v, _ in parts]  # O at the COM, um
    vol, m1, m2 = union_moments(parts)
    com, inertia = central_inertia(vol, m1, m2, mass)
    inertia[np.abs(inertia) < 1e-9 * np.trace(inertia)] = 0.0   # rounding noise
    allv = np.vstack([v for v, _ in parts])
    face = (standing_face(allv, com) if params.get("stands") else None) \
        or rest_face(allv, com)
    R = rest_rotation(allv, face)
    rpy = tuple(round(float(a), 6) + 0.0 for a in rpy_deg(R))
    size = np.ptp(allv @ R.T, axis=0)
    feet = np.round(feet_centres(face["vertices"], com, R, FOOT_R, LIFT), 6) + 0.0
    return GeneratedObject(family, parts, mass, inertia, rpy, size, params, description,
                           [colour] * len(parts), vol, feet)
