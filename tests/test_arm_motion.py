"""The arm's grasp motion (systems/arm_motion.py): IK keyframes and waypoints, timing within
the joints' velocity limits; and the evaluation's --robot protocol."""

import numpy as np
import pytest

from partgrasp_drake.world.schedule import Phase, SequencerConfig
from partgrasp_drake.world.transforms import make_pose, rotation_angle

DOWN = np.diag([1.0, -1.0, -1.0])


@pytest.fixture(scope="module")
def kinematics():
    from partgrasp_drake.systems.arm import arm_kinematics_for
    from partgrasp_drake.systems.scene_config import SceneConfig

    return arm_kinematics_for(SceneConfig(robot="arm"))


def test_motion_passes_through_the_grasp_and_stays_within_speed_limits(kinematics):
    from partgrasp_drake.systems.arm_motion import arm_sequencer_config, plan_arm_motion

    k = kinematics
    cfg = arm_sequencer_config(SequencerConfig(), 0.5)  # too fast for the arm: stretched
    X = make_pose([0.05, 0.0, 0.08], R=DOWN)
    m = plan_arm_motion(k, X, 0.08, cfg)
    assert not m.aborted and m.config.durations.to_safe_height > 0.5
    assert m.end_time() > cfg.end_time()
    times = m.config.phase_times()
    phase, q, q_dot, wsg = m.sample_many([times[Phase.CLOSE][0], times[Phase.LIFT][1]])
    X_grasp, X_lift = k.fk(q[0]), k.fk(q[1])
    X_exec = m.X_WG_executed
    assert np.linalg.norm(X_grasp[:3, 3] - X[:3, 3]) < 1e-3
    assert np.degrees(rotation_angle(X_grasp[:3, :3], X_exec[:3, :3])) < 1.0
    np.testing.assert_allclose(X_lift[:3, 3], X[:3, 3] + [0, 0, cfg.lift_height], atol=1e-3)
    t = np.arange(0.0, m.end_time() + 0.05, 0.002)
    phase, q, q_dot, wsg = m.sample_many(t)
    vmax = k.plant.GetVelocityUpperLimits()
    assert np.all(np.abs(q_dot) <= vmax + 1e-9)
    # The commands are continuous (no jump between samples 2 ms apart) and at rest at the
    # end; the approach moves G along +z of G.
    assert np.max(np.abs(np.diff(q, axis=0))) < 0.02
    assert np.allclose(q_dot[-1], 0.0)
    a0, a1 = times[Phase.APPROACH]
    mid = k.fk(m.sample((a0 + a1) / 2)[1])[:3, 3]
    off_line = (mid - X[:3, 3]) - ((mid - X[:3, 3]) @ X_exec[:3, 2]) * X_exec[:3, 2]
    assert np.linalg.norm(off_line) < 3e-3
    # One sample is the same as many.
    one = m.sample(1.234)
    many = m.sample_many([1.234])
    np.testing.assert_array_equal(one[1], many[1][0])


def test_an_unreachable_grasp_aborts_the_motion(kinematics):
    from partgrasp_drake.systems.arm_motion import plan_arm_motion

    m = plan_arm_motion(kinematics, make_pose([0.0, 0.7, 0.08], R=DOWN), 0.08,
                        SequencerConfig())
    assert m.aborted and m.unreachable
    phase, q, _, wsg = m.sample(1.0)
    assert phase == Phase.ABORTED
    np.testing.assert_allclose(q, kinematics.home)


def test_robot_protocol_is_checked_and_gantry_digests_ignore_the_arm(monkeypatch):
    from partgrasp_drake.errors import ConfigError
    from partgrasp_drake.sim.evaluate import Protocol, config_digests
    from partgrasp_drake.systems import scene_config

    with pytest.raises(ConfigError, match=r"^--robot: expected one of \['gantry', 'arm'\]"):
        Protocol(robot="crane").validate()
    gantry = config_digests("antipodal")
    arm = config_digests("antipodal", robot="arm")
    assert arm["scene_config_sha256"] != gantry["scene_config_sha256"]
    assert arm["planner_config_sha256"] != gantry["planner_config_sha256"]
    # The arm's defaults are not part of a gantry run's parameters (they are of an arm's).
    made = scene_config.SceneConfig

    def with_other_arm(**kw):
        config = made(**kw)
        config.arm.move_time = 3.0
        return config
    monkeypatch.setattr(scene_config, "SceneConfig", with_other_arm)
    assert config_digests("antipodal") == gantry
    assert config_digests("antipodal", robot="arm")["scene_config_sha256"] \
        != arm["scene_config_sha256"]


def test_arm_runs_take_reachability_options_and_name_a_bad_one(tmp_path):
    """``planner_options`` of an arm run reach its planner's reachability stage: a field
    it lacks is refused by name before any trial runs (the gantry's config, which has
    no reachability, used to refuse every such option)."""
    from partgrasp_drake.errors import ConfigError
    from partgrasp_drake.sim.evaluate import Protocol, config_digests, evaluate

    objects = tmp_path / "objects.yaml"
    objects.write_text("objects:\n  - {name: tumbler, model: "
                       "package://partgrasp_drake/objects/novel/tumbler.sdf}\n")
    with pytest.raises(ConfigError, match=r"^planner\.reachability\.bogus: no such field"):
        evaluate(None, objects, 1, 0, "part", tmp_path / "r.jsonl",
                 protocol=Protocol(robot="arm"), show_progress=False,
                 planner_options={"reachability": {"bogus": 1}})
    assert not (tmp_path / "r.jsonl").exists()
    opts = {"reachability": {"max_checks": 5}}
    assert config_digests("part", opts, robot="arm") != config_digests("part", robot="arm")


def test_arm_verdict_names_unreachable_and_arm_collisions():
    from types import SimpleNamespace

    from partgrasp_drake.sim.judge import FAILURE_REASONS, TrialResult
    from partgrasp_drake.sim.trial import _arm_verdict

    def scene(obj, table):
        data = np.array([[0.0, obj], [0.0, table]])  # two samples of the arm's flags
        return SimpleNamespace(arm_log=SimpleNamespace(
            FindLog=lambda context: SimpleNamespace(data=lambda: data)))

    failed = TrialResult(False, "missed", message="not between the pads")
    held = TrialResult(True, None)
    motion = SimpleNamespace(unreachable=False)
    r = _arm_verdict(failed, scene(1.0, 0.0), motion, None)
    assert r.failure_reason == "arm_collision" and "object" in r.message
    assert r.extra == {"arm_touched_object": True, "arm_touched_table": False}
    r = _arm_verdict(held, scene(0.0, 1.0), motion, None)  # held anyway: a success
    assert r.success and r.extra["arm_touched_table"]
    r = _arm_verdict(failed, scene(0.0, 0.0), motion, None)
    assert r.failure_reason == "missed"
    aborted = TrialResult(False, "no_grasp")
    r = _arm_verdict(aborted, scene(0.0, 0.0), SimpleNamespace(unreachable=True), None)
    assert r.failure_reason == "unreachable"
    assert {"unreachable", "arm_collision"} <= set(FAILURE_REASONS)
    gantry = SimpleNamespace(arm_log=None)
    assert _arm_verdict(failed, gantry, None, None) is failed


def _side_grasp():
    """A low side grasp whose column above the pre-grasp is out of the arm's reach higher
    up, so that the descent starts low (the closing line level, the hand coming from the
    base's side; as on the generated upright validation objects)."""
    z = np.array([-0.67, 0.74, 0.0])
    z /= np.linalg.norm(z)
    y = np.array([0.0, 0.0, 1.0])
    return make_pose([-0.03, -0.034, 0.082], R=np.column_stack([np.cross(y, z), y, z]))


def test_first_move_goes_around_points_that_the_straight_move_sweeps(kinematics):
    from partgrasp_drake.systems.arm_motion import (ArmSegment, first_move, path_clear,
                                                   plan_arm_motion)
    from partgrasp_drake.world.gripper import DEFAULT_GRIPPER

    k, cfg, w = kinematics, SequencerConfig(), 0.11
    m = plan_arm_motion(k, _side_grasp(), 0.1, cfg)
    assert not m.aborted
    first = np.asarray(m.segments[0].path)
    assert len(first) == 2   # no obstacles given: straight in joint space
    home, above = first
    assert k.fk(above)[2, 3] < cfg.safe_height   # the descent starts low
    # Points where the straight move's open fingers pass, 80 % of the way there.
    q_mid = ArmSegment(Phase.TO_SAFE_HEIGHT, 0.0, 1.0, first, 0.0).at(np.array([0.8]))[0][0]
    X = k.fk(q_mid)
    finger = DEFAULT_GRIPPER.finger_boxes(w)[0]
    p_G = finger.center + np.random.default_rng(0).uniform(-1, 1, (30, 3)) * finger.half_extents
    pts = X[:3, 3] + p_G @ X[:3, :3].T
    assert not path_clear(k, first, pts, DEFAULT_GRIPPER, w)
    assert path_clear(k, first, pts + [0.0, 0.0, 2.0], DEFAULT_GRIPPER, w)  # far away
    path = first_move(k, home, above, cfg.safe_height, pts, DEFAULT_GRIPPER, w)
    assert len(path) == 3 and path_clear(k, path, pts, DEFAULT_GRIPPER, w)
    np.testing.assert_array_equal(path[0], home)
    np.testing.assert_array_equal(path[-1], above)
    # The motion planned with those points takes that way.
    m2 = plan_arm_motion(k, _side_grasp(), 0.1, cfg, obstacles=pts)
    np.testing.assert_allclose(np.asarray(m2.segments[0].path), path)
    # Points nowhere near the move leave it straight.
    far = first_move(k, home, above, cfg.safe_height, pts + [0.0, 0.0, 2.0], DEFAULT_GRIPPER, w)
    assert len(far) == 2
