"""Pieces the object families share (``object_families``, ``tall_families``): the uniform
draw, how deep joined parts sink into a body, and the loop handle (a bent bar of convex
pieces)."""

from __future__ import annotations

import math

import numpy as np

SINK = 0.002                # m: how deep a handle's end goes into the body


def _u(rng, lo, hi) -> float:
    return float(rng.uniform(lo, hi))


def _section(rng, lo=0.01, hi=0.03):
    if rng.random() < 0.5:
        return [_u(rng, lo, hi)], True
    return [_u(rng, lo, hi), _u(rng, 0.8 * lo, hi)], False


def _loop(rng, x_s, h):
    """A bent bar in the x-z plane from the body's side back to it: convex pieces sharing
    their end cross-sections."""
    w, th, reach = _u(rng, 0.008, 0.02), _u(rng, 0.006, 0.012), _u(rng, 0.02, 0.05)
    span = _u(rng, 0.45, 0.85) * (h - th)
    z_a = th / 2 + _u(rng, 0, 1) * (h - th - span)
    a, b, zc = reach - th / 2, span / 2, z_a + span / 2
    k = int(rng.integers(3, 6))
    phis = np.linspace(-math.pi / 2, math.pi / 2, k + 1)

    def section(phi, x_shift=0.0):
        c = np.array([x_s + a * math.cos(phi) - x_shift, 0.0, zc + b * math.sin(phi)])
        T = np.array([-a * math.sin(phi), 0.0, b * math.cos(phi)])
        T /= np.linalg.norm(T)
        N = np.array([T[2], 0.0, -T[0]])
        return np.array([c + sn * N * th / 2 + sy * np.array([0, w / 2, 0])
                         for sn in (-1, 1) for sy in (-1, 1)])

    pieces = []
    for i in range(k):
        p = [section(phis[i]), section(phis[i + 1])]
        if i == 0:
            p.append(section(phis[0], SINK))
        if i == k - 1:
            p.append(section(phis[-1], SINK))
        pieces.append(np.vstack(p))
    return pieces, {"pieces": k, "width": w, "thickness": th, "reach": reach, "span": span}
