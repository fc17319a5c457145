"""Where the pads touch: lowering grasps to the widest section, and centring the
fingers on the body between them (contacts.py)."""

import numpy as np
import pytest

from partgrasp_drake.plan.contacts import centred_opening, fits_between, widest_section_drop
from partgrasp_drake.world.gripper import DEFAULT_GRIPPER
from partgrasp_drake.world.transforms import make_pose


def _ellipsoid(a=0.06, b=0.04, c=0.028, cut=0.006, spacing=0.003):
    """Surface points of an ellipsoid cut flat ``cut`` below its equator, on the table
    (z = 0): widest ``cut`` above the table, 2b across y."""
    rng = np.random.default_rng(0)
    n = int(4 * np.pi * a * b / spacing**2)
    d = rng.normal(size=(n, 3))
    p = d / np.linalg.norm(d, axis=1, keepdims=True) * (a, b, c)
    p = p[p[:, 2] >= -cut]
    p[:, 2] += cut
    return p


def _cylinder(r=0.035, h=0.12, spacing=0.003):
    t = np.linspace(0, 2 * np.pi, int(2 * np.pi * r / spacing), endpoint=False)
    z = np.arange(0, h, spacing)
    T, Z = np.meshgrid(t, z)
    return np.c_[r * np.cos(T.ravel()), r * np.sin(T.ravel()), Z.ravel()]


def _top_down(z, closing_tilt_deg=0.0):
    """G pointing down at height z, closing along y of W, the closing line tilted
    ``closing_tilt_deg`` out of level."""
    return make_pose((0.0, 0.0, z), rpy=(np.pi, np.radians(closing_tilt_deg), np.pi / 2))


def _pad_bottom(X_WG):
    hz = 0.5 * (abs(X_WG[2, 2]) * DEFAULT_GRIPPER.pad_length_z
                + abs(X_WG[2, 1]) * DEFAULT_GRIPPER.pad_width_y)
    return X_WG[2, 3] - hz


def test_pads_above_a_blobs_widest_section_are_lowered_to_it():
    p = _ellipsoid()
    X = _top_down(0.045)                       # pads 3.0-6.0 cm up: above the equator
    drop = widest_section_drop(p, X, 0.09)
    assert 0.01 < drop <= 0.025
    X[2, 3] -= drop
    # The widest section (6 mm up) is within the lowered pads' span.
    assert _pad_bottom(X) <= 0.008


def test_pads_at_the_widest_section_stay():
    assert widest_section_drop(_ellipsoid(), _top_down(0.018), 0.09) == 0.0


def test_a_straight_side_or_a_body_narrowing_downward_is_not_lowered():
    assert widest_section_drop(_cylinder(), _top_down(0.08), 0.09) == 0.0
    cone = _cylinder()
    cone[:, :2] *= (0.5 + cone[:, 2:] / 0.12)  # a tumbler: wider at the top
    assert widest_section_drop(cone, _top_down(0.08), 0.09) == 0.0


def test_a_tilted_closing_line_or_nothing_between_the_pads_is_left_alone():
    p = _ellipsoid()
    assert widest_section_drop(p, _top_down(0.045, closing_tilt_deg=45), 0.09) == 0.0
    far = _top_down(0.045)
    far[0, 3] = 0.5
    assert widest_section_drop(p, far, 0.09) == 0.0


def test_the_drop_is_bounded():
    p = _ellipsoid()
    assert widest_section_drop(p, _top_down(0.045), 0.09, max_drop=0.005) <= 0.005


def _lying_hex_prism(flats=0.072, length=0.12, spacing=0.003):
    """Surface points of a hexagonal prism lying on a flat face along x of W (its
    corners at mid-height, ``flats / 2`` up): its cross-section is widest at the corners."""
    a = flats / 2
    r = a / np.cos(np.pi / 6)                      # circumradius: the corners
    corners = [(r * np.cos(t), a + r * np.sin(t)) for t in np.radians(np.arange(0, 360, 60))]
    ring = []
    for (y0, z0), (y1, z1) in zip(corners, corners[1:] + corners[:1]):
        s = np.linspace(0, 1, int(np.hypot(y1 - y0, z1 - z0) / spacing), endpoint=False)
        ring += list(zip(y0 + s * (y1 - y0), z0 + s * (z1 - z0)))
    ring = np.array(ring)
    xs = np.arange(-length / 2, length / 2, spacing)
    return np.c_[np.repeat(xs, len(ring)), np.tile(ring[:, 0], len(xs)),
                 np.tile(ring[:, 1], len(xs))], a


def test_a_widest_section_at_the_pads_bottom_edge_is_brought_inside_them():
    p, corner_z = _lying_hex_prism()
    X = _top_down(corner_z + 0.015)           # the pads' bottom edge at the corners
    # Without the margin the pads count as touching the widest section already: the
    # corners are pressed by the pads' bottom edge alone (how lying tins dropped).
    assert widest_section_drop(p, X, 0.09, edge_margin=0.0) == 0.0
    drop = widest_section_drop(p, X, 0.09)
    X[2, 3] -= drop
    assert corner_z - _pad_bottom(X) >= 0.005   # the corners inside the pads, with margin


def test_a_body_already_held_across_its_widest_section_stays_with_the_margin():
    p, corner_z = _lying_hex_prism()
    assert widest_section_drop(p, _top_down(corner_z), 0.09) == 0.0


def _side_on(x=0.0):
    """G at (x, 0, 0.05) approaching along +y of W, closing along x of W."""
    return make_pose((x, 0.0, 0.05), rpy=(-np.pi / 2, 0.0, 0.0))


def _slab(x0, x1, spacing=0.003):
    """Points filling x in [x0, x1] of a slab 4 cm deep (y) and 10 cm tall (z)."""
    g = np.mgrid[x0:x1 + 1e-9:spacing, -0.02:0.02:spacing, 0.0:0.1:spacing]
    return g.reshape(3, -1).T


def test_fingers_open_and_centre_on_a_body_wider_behind_than_seen():
    # Seen 2-4 cm to the right of G, guessed behind down to 5 cm to the left: the left
    # finger, opened for what was seen (7 cm), would hit the hidden side.
    X = _side_on()
    assert abs(X[:3, 0] @ [1, 0, 0]) == pytest.approx(1.0)
    sign = X[0, 0]                               # x of G along +x or -x of W
    body = _slab(-0.05, 0.03) * [sign, 1, 1]
    shift, opening = centred_opening(body, X, 0.07, clearance=0.01, max_shift=0.01)
    assert shift == pytest.approx(-0.01, abs=1e-3)  # toward the hidden side, bounded
    assert opening == pytest.approx(2 * (0.04 + 0.01), abs=4e-3)
    # Moved and opened so, both fingers clear the body by the clearance.
    lo, hi = -0.05 - shift, 0.03 - shift
    assert opening / 2 >= max(-lo, hi) + 0.01 - 4e-3


def test_a_body_already_centred_between_open_fingers_is_left_alone():
    X = _side_on()
    assert centred_opening(_slab(-0.03, 0.03), X, 0.09) is None


def test_the_opening_stays_within_the_stroke_and_far_points_do_not_count():
    X = _side_on()
    wide = _slab(-0.06, 0.06)
    shift, opening = centred_opening(wide, X, 0.08)
    assert opening == pytest.approx(DEFAULT_GRIPPER.stroke) and abs(shift) < 2e-3
    # Points beyond the fingers' depth (y of G: a neighbour beside them) do not count.
    behind = _slab(-0.05, 0.0) + [0, 0.0, 0.15]
    assert centred_opening(np.r_[_slab(-0.02, 0.02), behind], X, 0.07) is None


def test_a_body_leaving_the_fingers_room_fits_between_them_one_filling_the_stroke_does_not():
    X = _side_on()
    sign = X[0, 0]
    assert fits_between(_slab(-0.03, 0.03) * [sign, 1, 1], X)          # 6 cm + 1 cm a side
    assert not fits_between(_slab(-0.05, 0.05) * [sign, 1, 1], X)      # 10 cm: no room
    assert not fits_between(_slab(-0.08, 0.08) * [sign, 1, 1], X)      # seen beyond reach
    # 9 cm, 1 cm off-centre: fits only if the fingers may move that 1 cm.
    off = _slab(-0.035, 0.055) * [sign, 1, 1]
    assert fits_between(off, X, max_shift=0.01) and not fits_between(off, X, max_shift=0.0)
    assert fits_between(off, X, clearance=0.0, max_shift=0.0)
    # Too few points between the fingers to say: it does not object.
    assert fits_between(np.zeros((2, 3)) + X[:3, 3], X)
