"""TrialWorld: a diagram built once and reset per trial gives what a fresh build gives."""

import numpy as np
import pytest

from partgrasp_drake.errors import ConfigError
from partgrasp_drake.world.object_sets import EvalObject
from partgrasp_drake.sim.evaluate import Protocol, make_planner, trial_scene
from partgrasp_drake.sim.trial import TrialWorld, run_trial, world_key
from partgrasp_drake.systems.scene import SceneConfig
from partgrasp_drake.world.transforms import make_pose

from conftest import without_timings

POC = "package://partgrasp_drake/objects/poc/"
SIDE = make_pose((0, 0, 0), rpy=np.radians([90.0, 0.0, 90.0]))
TIMING = {"wall_time", "build_time"}  # not in to_dict when absent: popped first


def _same(a, b):
    da, db = a.to_dict(), b.to_dict()
    for k in TIMING:
        da.pop(k), db.pop(k)
    assert without_timings(da) == without_timings(db)


def _config(x, y, yaw):
    cfg = SceneConfig()
    cfg.object.model = POC + "cylinder_medium.sdf"
    cfg.object.x, cfg.object.y, cfg.object.yaw_deg = x, y, yaw
    return cfg


def test_world_key_ignores_only_what_the_context_holds():
    a, b = _config(0.0, 0.0, 0.0), _config(0.03, -0.02, 75.0)
    assert world_key(a) == world_key(b)
    c = _config(0.0, 0.0, 0.0)
    c.pad_friction = 0.5
    assert world_key(a) != world_key(c)
    d = _config(0.0, 0.0, 0.0)
    d.object.model = POC + "box.sdf"
    assert world_key(a) != world_key(d)
    world = TrialWorld(a)
    with pytest.raises(ConfigError, match="differs from the world"):
        world.run(c, X_OG=SIDE, grasp_width=0.09)


def test_a_config_changed_after_it_was_accepted_is_checked_again():
    # ``accepts`` remembers the last config object it accepted: a change to that same
    # object must not slip through the memo.
    a = _config(0.0, 0.0, 0.0)
    world = TrialWorld(a)
    assert world.accepts(a) and world.accepts(a)
    a.object.x = 0.02            # placement: still the same world
    assert world.accepts(a)
    a.pad_friction = 0.5         # physics: another world
    assert not world.accepts(a)
    a.pad_friction = None
    assert world.accepts(a)


@pytest.mark.sim
def test_scripted_trials_in_one_world_equal_fresh_builds():
    configs = [_config(0.0, 0.0, 0.0), _config(0.03, -0.02, 75.0), _config(-0.02, 0.01, 200.0)]
    widths = [0.09, 0.09, 0.02]  # the last one too narrow: a different outcome in between
    world = TrialWorld(configs[0])
    reused = [world.run(c, X_OG=SIDE, grasp_width=w) for c, w in zip(configs, widths)]
    fresh = [run_trial(c, X_OG=SIDE, grasp_width=w) for c, w in zip(configs, widths)]
    for a, b in zip(reused, fresh):
        _same(a, b)
    assert reused[0].success and not reused[2].success
    assert reused[1].X_WO != reused[0].X_WO
    # Where the fingers first touched, in the object's frame: on the cylinder's side.
    touch = reused[0].first_touch
    assert touch["phase"] in ("approach", "close") and touch["by"]
    r = np.hypot(*touch["p_O"][:2])
    assert 0.025 < r < 0.045 and abs(touch["p_O"][2]) < 0.08
    # Too narrow: the fingertips land on it before closing.
    assert reused[2].first_touch["phase"] in ("to_pregrasp", "approach")


@pytest.mark.sim
def test_planned_trials_in_one_world_equal_fresh_builds():
    """Random camera poses and depth-noise seeds change between the trials of one world."""
    obj = EvalObject(name="cyl", model=POC + "cylinder_medium.sdf", group="easy")
    protocol = Protocol(camera="random", pad_friction=0.5, depth_noise=0.002, dropout=0.02)
    planner = make_planner(None, "antipodal")
    configs = [trial_scene(obj, s, protocol) for s in (11, 12)]
    world = TrialWorld(configs[0], grasp_source=planner.clone())
    reused = [world.run(c) for c in configs]
    fresh = [run_trial(c, grasp_source=planner.clone()) for c in configs]
    for a, b in zip(reused, fresh):
        _same(a, b)
        np.testing.assert_array_equal(a.snapshot_cloud, b.snapshot_cloud)
    assert not np.array_equal(reused[0].snapshot_cloud.shape, reused[1].snapshot_cloud.shape) \
        or not np.allclose(reused[0].snapshot_cloud, reused[1].snapshot_cloud)
