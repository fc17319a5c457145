"""The ``bar-pinch`` generator: top-down pinches across narrow raised features."""

import numpy as np

from partgrasp_drake.plan.generators.bar_pinch import bar_pinch_grasps
from partgrasp_drake.world.gripper import GripperModel

from conftest import box_cloud, observed, single_view

CASSEROLE = "package://partgrasp_drake/objects/novel/casserole.sdf"


def test_bar_pinch_takes_a_dishs_end_handles_not_its_body():
    """The casserole (novel set: a 22 x 14 cm dish, loop handles 3.5 cm off its ends) seen
    from above: pinches on the handles at both ends, none on the body."""
    camera = np.array([0.0, 0.0, 0.6])
    cloud, X_WO = single_view(CASSEROLE, camera=camera, spacing=0.002)
    cands = bar_pinch_grasps(observed(cloud, views=(camera,)))
    x = np.array([c.X_WG[0, 3] - X_WO[0, 3] for c in cands])
    assert (x > 0.13).any() and (x < -0.13).any(), x
    assert (np.abs(x) > 0.125).all()
    for c in cands:
        np.testing.assert_allclose(c.X_WG[:3, 2], [0, 0, -1], atol=1e-9)
        assert c.method == "bar-pinch" and c.width <= 0.11 + 1e-12


def test_bar_pinch_takes_a_bar_lying_flat_but_no_corner_of_a_wide_box():
    # A 2 cm x 2 cm x 20 cm bar lying along y: pinched across x, away from its ends.
    bar = observed(box_cloud([0.0, 0.0, 0.01], [0.02, 0.2, 0.02]), views=np.zeros((0, 3)))
    cands = bar_pinch_grasps(bar)
    assert cands
    for c in cands:
        assert abs(c.X_WG[0, 0]) > 0.99 and abs(c.X_WG[0, 3]) < 0.003
        assert 0.04 <= c.width <= 0.05  # 2 cm, its points spread by a bin, 1 cm a side
        assert abs(c.X_WG[1, 3]) < 0.095  # the pads on the bar, not past its ends
    # A box wider than the opening both ways: nothing (its corners are not bars).
    wide = observed(box_cloud([0.0, 0.0, 0.05], [0.2, 0.15, 0.1]), views=np.zeros((0, 3)))
    assert bar_pinch_grasps(wide) == []
    # A smaller stroke: the same bar still fits, opened no wider than the stroke.
    small = GripperModel(stroke=0.05)
    assert all(c.width <= 0.05 for c in bar_pinch_grasps(bar, gripper=small))
