"""The ``box`` generator: the naive centroid grasp's relatives, for a ranker to choose."""

import numpy as np

from partgrasp_drake.plan.generators.box import box_depths, box_grasps
from partgrasp_drake.plan.generators.common import BaselineConfig
from partgrasp_drake.world.gripper import DEFAULT_GRIPPER

from conftest import box_cloud, observed


def test_a_box_narrower_than_the_stroke_both_ways_is_grasped_across_both_axes():
    obs = observed(box_cloud([0.0, 0.0, 0.04], [0.05, 0.07, 0.08]))
    got = box_grasps(obs)
    closing = {tuple(np.round(np.abs(k.X_WG[:3, 0]), 1)) for k in got}
    assert closing == {(1.0, 0.0, 0.0), (0.0, 1.0, 0.0)}
    assert all(k.method == "box" and k.score is None for k in got)
    assert all(np.allclose(k.X_WG[:3, 2], [0, 0, -1]) for k in got)  # top-down
    assert all(k.width <= DEFAULT_GRIPPER.stroke + 1e-12 for k in got)
    # Wide open, and also just wider than the box across it (at the centre).
    widths = sorted({round(k.width, 3) for k in got})
    assert widths[-1] == round(DEFAULT_GRIPPER.stroke, 3) and widths[0] < 0.09
    # Fingertips never below the cloud's bottom plus the clearance.
    bottom = obs.points[:, 2].min()
    tips = [k.X_WG[2, 3] - DEFAULT_GRIPPER.tip_z for k in got]
    assert min(tips) >= bottom + BaselineConfig().box_tip_clearance - 1e-9
    assert sorted(k.rank_key for k in got) == [k.rank_key for k in got]


def test_a_side_wider_than_the_stroke_is_not_grasped_across():
    got = box_grasps(observed(box_cloud([0.0, 0.0, 0.04], [0.05, 0.2, 0.08])))
    assert got and all(abs(k.X_WG[1, 0]) < 0.05 for k in got)  # closes along x only
    # Long along the fingers: also a quarter of the way to each end.
    assert len({round(k.X_WG[1, 3], 3) for k in got}) == 3


def test_depths_are_distinct_and_keep_the_tips_above_the_bottom():
    c, g = BaselineConfig(), DEFAULT_GRIPPER
    for h in (0.01, 0.03, 0.08, 0.2):
        d = box_depths(h, c, g)
        assert d and all(x >= 0 for x in d)
        assert all(abs(a - b) >= 0.008 for i, a in enumerate(d) for b in d[i + 1:])
        if h > g.tip_z + c.box_tip_clearance + c.centroid_depth:
            assert max(d) <= h - g.tip_z - c.box_tip_clearance + 1e-12
    assert len(box_depths(0.2, c, g)) == 3
