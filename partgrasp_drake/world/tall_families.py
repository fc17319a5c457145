"""The tall families of ``object_families``: ``upright`` (bottles, thermoses, vases) and
``stand`` (a base, a stem and a top: lamps, candlesticks). Their sizes are stated in
``object_families``' module doc; both stand on their base (``params["stands"]``)."""

from __future__ import annotations

import math

import numpy as np

from .family_parts import SINK, _loop, _u
from .object_meshes import box_points, cylinder_points, flat_radius


def _ring(r, z, n):
    """``n`` points on a circle of radius ``r`` at height ``z`` (one facing +x, as
    ``cylinder_points``)."""
    th = math.pi / n + 2 * math.pi * np.arange(n) / n
    return np.column_stack([r * np.cos(th), r * np.sin(th), np.full(n, z)])


TOPS = ("plain", "neck", "flare")


def upright(rng):
    round_ = bool(rng.random() < 0.6)
    w = _u(rng, 0.045, 0.10)
    d = w if round_ else _u(rng, 0.6, 1.0) * w
    H = _u(rng, 0.12, min(0.28, 4.0 * min(w, d)))
    body = (cylinder_points(w / 2, H, (0, 0, H / 2)) if round_
            else box_points((w, d, H), (0, 0, H / 2)))
    r = min(w, d) / 2   # the top's circle: inside a box's top, on a cylinder's corners
    pieces, top = [body], TOPS[int(rng.choice(3, p=[0.35, 0.4, 0.25]))]
    n = 16
    params = {"body": "cylinder" if round_ else "box", "body_size": [w, d, H], "top": top}
    if top == "neck":   # a shoulder narrowing to a neck: a bottle, a thermos
        nr = max(0.0075, _u(rng, 0.35, 0.7) * r)
        sh, nl = _u(rng, 0.01, 0.04), _u(rng, 0.02, 0.08)
        pieces.append(np.vstack([_ring(r, H - SINK, n), _ring(nr, H + sh, n)]))
        pieces.append(cylinder_points(nr, nl + SINK, (0, 0, H + sh + (nl - SINK) / 2), n=n))
        params.update(neck_diameter=2 * nr, shoulder=sh, neck_length=nl)
    elif top == "flare":  # a wider rim or shade: a vase, a lamp
        fr, fh = min(0.07, _u(rng, 1.15, 1.6) * r), _u(rng, 0.02, 0.06)
        pieces.append(np.vstack([_ring(r, H - SINK, n), _ring(fr, H + fh, n)]))
        params.update(flare_diameter=2 * fr, flare_height=fh)
    handle = bool(rng.random() < 0.3)
    params["handle"] = handle
    if handle:   # a loop on its side: a pitcher, a jug
        x_s = flat_radius(w / 2) if round_ else w / 2
        loop, hp = _loop(rng, x_s, H)
        pieces += loop
        params.update({f"handle_{k}": v for k, v in hp.items()})
    params["stands"] = True
    dims = " x ".join(f"{s * 100:.1f}" for s in params["body_size"])
    extra = {"plain": "", "neck": ", a neck", "flare": ", a flared top"}[top]
    return pieces, params, (f"upright {params['body']} {dims} cm{extra}"
                            f"{' and a loop handle' if handle else ''}")


STAND_TOPS = ("shade", "disc", "cap")


def stand(rng):
    """A wide base, a thin stem and a top: a lamp, a candlestick, a trophy."""
    rb, hb = _u(rng, 0.04, 0.08), _u(rng, 0.01, 0.025)
    rs, L = _u(rng, 0.0075, 0.0175), _u(rng, 0.10, 0.22)
    round_base = bool(rng.random() < 0.6)
    base = (cylinder_points(rb, hb, (0, 0, hb / 2)) if round_base
            else box_points((2 * rb, 2 * rb, hb), (0, 0, hb / 2)))
    stem = cylinder_points(rs, L + 2 * SINK, (0, 0, hb + L / 2), n=12)
    z0, n = hb + L, 16
    top = STAND_TOPS[int(rng.choice(3, p=[0.5, 0.3, 0.2]))]
    if top == "shade":   # a frustum widening upward, beyond the stroke: a lamp's shade
        r_lo, r_hi, th = _u(rng, 0.025, 0.05), _u(rng, 0.06, 0.10), _u(rng, 0.05, 0.12)
        cap = np.vstack([_ring(r_lo, z0 - SINK, n), _ring(r_hi, z0 + th, n)])
    elif top == "disc":  # a flat wide disc: a tray, a plate on a stand
        r_hi, th = _u(rng, 0.06, 0.09), _u(rng, 0.01, 0.025)
        r_lo = r_hi
        cap = cylinder_points(r_hi, th + SINK, (0, 0, z0 + (th - SINK) / 2), n=n)
    else:                # a small knob or bulb on the stem: a candlestick, a finial
        r_hi, th = _u(rng, 0.015, 0.035), _u(rng, 0.02, 0.05)
        r_lo = r_hi
        cap = cylinder_points(r_hi, th + SINK, (0, 0, z0 + (th - SINK) / 2), n=n)
    params = {"base_radius": rb, "base_height": hb, "base_round": round_base,
              "stem_diameter": 2 * rs, "stem_length": L, "top": top,
              "top_diameter": 2 * r_hi, "top_bottom_diameter": 2 * r_lo, "top_height": th,
              "stands": True}
    return [base, stem, cap], params, (
        f"stand: a {2 * rb * 100:.1f} cm base, a {2 * rs * 100:.1f} x {L * 100:.1f} cm stem "
        f"and a {2 * r_hi * 100:.1f} cm {top}")
