"""GraspSequencer and the grasp motion it executes: phases and commands at given times."""

import math

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from partgrasp_drake.world.gripper import DEFAULT_GRIPPER
from partgrasp_drake.world.schedule import (Phase, SequencerConfig, angular_velocity_from_rpy_dot,
                                      phase_name, plan_grasp_motion, pose_from_q, unwrap_near)
from partgrasp_drake.systems.sequencer import GraspSequencer
from partgrasp_drake.world.transforms import make_pose, rotation_angle

# A side grasp: approach along +y of W, closing along x of W, 8 cm above the table.
X_WG_SIDE = make_pose((0.02, -0.01, 0.08), rpy=np.radians([-90.0, 0.0, 0.0]))


def _mid(config, phase):
    t0, t1 = config.phase_times()[phase]
    return 0.5 * (t0 + t1)


def test_phase_names_and_times():
    assert phase_name(Phase.CLOSE) == "close"
    assert phase_name(4.0) == "close"
    assert phase_name(42).startswith("unknown")
    cfg = SequencerConfig()
    times = cfg.phase_times()
    order = [Phase.TO_SAFE_HEIGHT, Phase.TO_PREGRASP, Phase.APPROACH, Phase.CLOSE, Phase.LIFT,
             Phase.HOLD]
    assert list(times) == order
    assert times[Phase.TO_SAFE_HEIGHT][0] == cfg.latch_time
    for a, b in zip(order, order[1:]):
        assert times[a][1] == pytest.approx(times[b][0])
    assert times[Phase.HOLD][1] - times[Phase.HOLD][0] == pytest.approx(1.0)
    assert cfg.end_time() == pytest.approx(times[Phase.HOLD][1])


def test_motion_waypoints():
    cfg = SequencerConfig()
    m = plan_grasp_motion(X_WG_SIDE, 0.07, cfg)
    times = cfg.phase_times()

    phase, q, q_dot, wsg = m.sample(0.0)
    assert phase == Phase.WAIT and wsg == cfg.open_width == DEFAULT_GRIPPER.stroke
    np.testing.assert_allclose(q, cfg.home_q())

    X_grasp = m.X_WG_executed
    # End of the approach: at the grasp, fingers at the grasp width, at rest.
    phase, q, q_dot, wsg = m.sample(times[Phase.APPROACH][1] - 1e-9)
    assert phase == Phase.APPROACH and wsg == pytest.approx(0.07)
    np.testing.assert_allclose(pose_from_q(q), X_grasp, atol=1e-6)
    np.testing.assert_allclose(q_dot, 0.0, atol=1e-4)
    # Start of the approach: the pre-grasp, 10 cm back along -z of G, same orientation.
    phase, q, _, _ = m.sample(times[Phase.APPROACH][0])
    assert phase == Phase.APPROACH
    X_pre = pose_from_q(q)
    np.testing.assert_allclose(X_pre[:3, 3], X_grasp[:3, 3] - 0.10 * X_grasp[:3, 2],
                               atol=1e-9)
    assert rotation_angle(X_pre[:3, :3], X_grasp[:3, :3]) < 1e-9
    # Closing squeezes with a negative command; the pose stays.
    phase, q, _, wsg = m.sample(_mid(cfg, Phase.CLOSE))
    assert phase == Phase.CLOSE and wsg == cfg.close_command < 0
    np.testing.assert_allclose(pose_from_q(q), X_grasp, atol=1e-9)
    # Lift 15 cm straight up, then hold, then done.
    phase, q, _, _ = m.sample(_mid(cfg, Phase.HOLD))
    assert phase == Phase.HOLD
    np.testing.assert_allclose(q[:3], X_grasp[:3, 3] + [0, 0, 0.15], atol=1e-9)
    assert m.sample(cfg.end_time() + 0.1)[0] == Phase.DONE


def test_rotation_happens_only_high_up():
    cfg = SequencerConfig()
    m = plan_grasp_motion(X_WG_SIDE, 0.07, cfg)
    grasp_rpy = m.segments[-1].q1[3:]
    t_end_approach = cfg.phase_times()[Phase.APPROACH][1]
    for t in np.linspace(cfg.latch_time, t_end_approach, 200):
        phase, q, _, _ = m.sample(t)
        if not np.allclose(q[3:], grasp_rpy, atol=1e-9):
            assert phase == Phase.TO_SAFE_HEIGHT
            assert q[2] >= min(cfg.home_xyz[2], cfg.safe_height) - 1e-9
        if phase in (Phase.TO_PREGRASP, Phase.APPROACH):
            np.testing.assert_allclose(q[3:], grasp_rpy, atol=1e-9)


def test_velocity_is_the_derivative_of_the_pose():
    cfg = SequencerConfig()
    m = plan_grasp_motion(X_WG_SIDE, 0.07, cfg)
    t, h = _mid(cfg, Phase.TO_SAFE_HEIGHT), 1e-6
    _, q, q_dot, _ = m.sample(t)
    X0, X1 = pose_from_q(m.sample(t - h)[1]), pose_from_q(m.sample(t + h)[1])
    np.testing.assert_allclose((X1[:3, 3] - X0[:3, 3]) / (2 * h), q_dot[:3], atol=1e-5)
    R_dot = (X1[:3, :3] - X0[:3, :3]) / (2 * h)
    W = R_dot @ pose_from_q(q)[:3, :3].T  # skew(w)
    w = angular_velocity_from_rpy_dot(q[3:], q_dot[3:])
    np.testing.assert_allclose([W[2, 1], W[0, 2], W[1, 0]], w, atol=1e-5)
    # Drake agrees on the rate map.
    w_drake = RollPitchYaw(q[3:]).CalcAngularVelocityInParentFromRpyDt(q_dot[3:])
    np.testing.assert_allclose(w, w_drake, atol=1e-12)


def test_gripper_symmetry_picks_the_closer_twin():
    cfg = SequencerConfig()  # home: pointing down, closing along x of W
    X = make_pose((0, 0, 0.1), rpy=np.radians([180.0, 0.0, 170.0]))  # top grasp, turned 170°
    m = plan_grasp_motion(X, 0.05, cfg)
    # Executed as its half-turn twin about z of G: only 10° of yaw to go.
    R_home = make_pose(rpy=np.radians(cfg.home_rpy_deg))[:3, :3]
    assert rotation_angle(m.X_WG_executed[:3, :3], R_home) == pytest.approx(math.radians(10))
    np.testing.assert_allclose(m.X_WG_executed[:3, 2], X[:3, 2], atol=1e-12)  # same approach
    np.testing.assert_allclose(m.X_WG_executed[:3, 0], -X[:3, 0], atol=1e-12)  # fingers swapped
    np.testing.assert_allclose(m.X_WG, X)
    cfg.use_gripper_symmetry = False
    assert np.allclose(plan_grasp_motion(X, 0.05, cfg).X_WG_executed, X)


def test_unwrap_near():
    np.testing.assert_allclose(unwrap_near([-math.pi + 0.1], [math.pi]), [math.pi + 0.1])
    np.testing.assert_allclose(unwrap_near([0.3, -0.2], [0.0, 4 * math.pi]),
                               [0.3, 4 * math.pi - 0.2])


def test_bad_sequencer_config():
    cfg = SequencerConfig()
    cfg.durations.approach = 0.0
    with pytest.raises(ValueError, match="durations.approach"):
        cfg.validate()
    with pytest.raises(ValueError, match="latch_time"):
        GraspSequencer(SequencerConfig(latch_time=0.0))


# --- the LeafSystem ------------------------------------------------------------------------

def _sequencer_sim(config, X_WG, width, ok=None, step=None):
    builder = DiagramBuilder()
    seq = builder.AddSystem(GraspSequencer(config, step=step))
    for name in ("X_WG", "grasp_width", "grasp_ok"):
        builder.ExportInput(seq.GetInputPort(name), name)
    diagram = builder.Build()
    sim = Simulator(diagram)
    root = sim.get_mutable_context()
    diagram.GetInputPort("X_WG").FixValue(root, AbstractValue.Make(RigidTransform(X_WG)))
    diagram.GetInputPort("grasp_width").FixValue(root, [width])
    if ok is not None:
        diagram.GetInputPort("grasp_ok").FixValue(root, [ok])
    sim.Initialize()
    return sim, diagram, seq


def _outputs(seq, sim):
    ctx = seq.GetMyContextFromRoot(sim.get_context())
    return (int(seq.GetOutputPort("phase").Eval(ctx)[0]),
            seq.GetOutputPort("X_WG_command").Eval(ctx).GetAsMatrix4(),
            seq.GetOutputPort("V_WG_command").Eval(ctx),
            float(seq.GetOutputPort("wsg_position").Eval(ctx)[0]))


def test_sequencer_system_latches_once_and_follows_the_phases():
    cfg = SequencerConfig()
    sim, diagram, seq = _sequencer_sim(cfg, X_WG_SIDE, 0.07)
    phase, X, _, wsg = _outputs(seq, sim)
    assert phase == Phase.WAIT and wsg == pytest.approx(DEFAULT_GRIPPER.stroke)
    assert seq.latched_motion(seq.GetMyContextFromRoot(sim.get_context())) is None

    expected = plan_grasp_motion(X_WG_SIDE, 0.07, cfg)
    for phase in (Phase.TO_SAFE_HEIGHT, Phase.TO_PREGRASP, Phase.APPROACH, Phase.CLOSE):
        t = _mid(cfg, phase)
        sim.AdvanceTo(t)
        got_phase, X, V, wsg = _outputs(seq, sim)
        ph, q, q_dot, w = expected.sample(t)
        assert got_phase == phase == ph
        np.testing.assert_allclose(X, pose_from_q(q), atol=1e-9)
        np.testing.assert_allclose(V.translational(), q_dot[:3], atol=1e-9)
        assert wsg == pytest.approx(w)
        if phase == Phase.TO_PREGRASP:
            # Inputs changing after the latch change nothing.
            diagram.GetInputPort("X_WG").FixValue(sim.get_mutable_context(),
                                                  AbstractValue.Make(RigidTransform()))
            diagram.GetInputPort("grasp_width").FixValue(sim.get_mutable_context(), [0.01])
    sim.AdvanceTo(cfg.end_time() + 0.05)
    assert _outputs(seq, sim)[0] == Phase.DONE


@pytest.mark.parametrize("ok, invalid", [(0.0, False), (1.0, True)])
def test_sequencer_aborts_without_a_grasp(ok, invalid):
    cfg = SequencerConfig()
    X_WG = X_WG_SIDE.copy()
    if invalid:
        X_WG[0, 3] = np.nan  # e.g. a planner that found nothing
    sim, _, seq = _sequencer_sim(cfg, X_WG, 0.07, ok=ok)
    sim.AdvanceTo(_mid(cfg, Phase.APPROACH))
    phase, X, _, wsg = _outputs(seq, sim)
    assert phase == Phase.ABORTED
    np.testing.assert_allclose(X, pose_from_q(cfg.home_q()), atol=1e-12)
    assert wsg == pytest.approx(cfg.open_width)


def test_gimbal_lock_is_handled():
    from partgrasp_drake.world.schedule import rpy_dot_from_angular_velocity, rpy_near
    from partgrasp_drake.systems.gantry import gantry_state_from_pose
    from pydrake.multibody.math import SpatialVelocity
    from pydrake.math import RotationMatrix

    reference = np.array([0.4, 0.0, -0.2])
    for pitch in (math.pi / 2, -math.pi / 2):
        R = make_pose(rpy=[1.0, pitch, 0.3])[:3, :3]
        rpy = rpy_near(R, reference)
        np.testing.assert_allclose(make_pose(rpy=rpy)[:3, :3], R, atol=1e-9)  # same rotation
        # Of all equivalent splits, the one nearest the reference.
        sign = 1.0 if pitch > 0 else -1.0
        np.testing.assert_allclose(rpy[0] + sign * rpy[2], reference[0] + sign * reference[2],
                                   atol=1e-9)
        rates = rpy_dot_from_angular_velocity(rpy, [0.1, -0.2, 0.3])
        assert np.all(np.isfinite(rates))
        X = RigidTransform(RotationMatrix(R), [0.1, 0.2, 0.3])
        x_d = gantry_state_from_pose(X, SpatialVelocity([0.1, -0.2, 0.3], [0, 0, 1]), reference)
        assert np.all(np.isfinite(x_d)) and x_d[8] == 1.0
    # Away from the lock the rates are exact.
    rpy = np.array([0.3, 0.5, -1.0])
    w = angular_velocity_from_rpy_dot(rpy, [0.2, -0.1, 0.4])
    np.testing.assert_allclose(rpy_dot_from_angular_velocity(rpy, w), [0.2, -0.1, 0.4],
                               atol=1e-5)


def test_sequencer_outputs_are_the_same_without_caching():
    # The commands come from a cache entry on (time, latched motion): with Drake's caching
    # off every output is recomputed, and must not change.
    cfg = SequencerConfig()
    times = [0.0, 0.05] + [_mid(cfg, p) for p in (Phase.TO_SAFE_HEIGHT, Phase.APPROACH,
                                                  Phase.LIFT, Phase.HOLD)]
    runs = []
    for caching in (True, False):
        sim, _, seq = _sequencer_sim(cfg, X_WG_SIDE, 0.07)
        if not caching:
            sim.get_mutable_context().DisableCaching()
        out = []
        for t in times:
            sim.AdvanceTo(t)
            phase, X, V, wsg = _outputs(seq, sim)
            out.append((phase, X, V.get_coeffs().copy(), wsg))
        runs.append(out)
    for a, b in zip(*runs):
        assert a[0] == b[0] and a[3] == b[3]
        np.testing.assert_array_equal(a[1], b[1])
        np.testing.assert_array_equal(a[2], b[2])
    assert {o[0] for o in runs[0]} >= {Phase.WAIT, Phase.APPROACH, Phase.HOLD}


@pytest.mark.parametrize("X_WG", [X_WG_SIDE,
                                  make_pose((0.0, 0.03, 0.05), rpy=np.radians([180, 20, 75])),
                                  make_pose((0.05, 0.0, 0.12), rpy=np.radians([-120, 35, -160]))])
def test_gantry_desired_state_is_the_pose_command_as_joint_state(X_WG):
    """The direct joint command equals what GantryPoseController makes of the pose command."""
    from partgrasp_drake.systems.gantry import gantry_state_from_pose

    cfg = SequencerConfig()
    sim, _, seq = _sequencer_sim(cfg, X_WG, 0.07)
    ctx = seq.GetMyContextFromRoot(sim.get_context())
    for phase in (Phase.WAIT, Phase.TO_SAFE_HEIGHT, Phase.TO_PREGRASP, Phase.APPROACH,
                  Phase.LIFT, Phase.HOLD):
        if phase != Phase.WAIT:
            sim.AdvanceTo(_mid(cfg, phase))
        direct = seq.GetOutputPort("gantry_desired_state").Eval(ctx)
        X = seq.GetOutputPort("X_WG_command").Eval(ctx)
        V = seq.GetOutputPort("V_WG_command").Eval(ctx)
        # Unwrapped near the command itself, as a gantry tracking it would measure.
        ref = direct[[5, 4, 3]]
        # (rates to 1e-5: the controller inverts the rate map with a 1e-6 damping)
        np.testing.assert_allclose(direct, gantry_state_from_pose(X, V, ref), atol=1e-5)


@pytest.mark.parametrize("aborted", [False, True])
def test_sample_many_is_sample_bit_for_bit(aborted):
    # The sequencer's table is sample_many on the step times: the very numbers of sample.
    cfg = SequencerConfig()
    rng = np.random.default_rng(3)
    times = np.concatenate([np.arange(2100) * 0.002, rng.uniform(-0.1, 5.0, 300),
                            [t for ts in cfg.phase_times().values() for t in ts]])
    for _ in range(5):
        X_WG = make_pose(rng.uniform(-0.1, 0.1, 3) + [0, 0, 0.1], rpy=rng.uniform(-3, 3, 3))
        m = plan_grasp_motion(X_WG, 0.07, cfg, aborted=aborted)
        phase, q, q_dot, wsg = m.sample_many(times)
        for i, t in enumerate(times):
            ph, q1, q_dot1, w = m.sample(float(t))
            assert phase[i] == int(ph) and wsg[i] == w, t
            assert np.array_equal(q[i], q1) and np.array_equal(q_dot[i], q_dot1), t


@pytest.mark.parametrize("ok", [1.0, 0.0])
def test_stepped_sequencer_outputs_equal_the_live_ones(ok):
    """With ``step`` the step-time outputs come from the latch's table: equal, bit for bit,
    to the live evaluation, on the step times and between them (where the table is not used)."""
    cfg = SequencerConfig()
    step = 0.002
    sims = [_sequencer_sim(cfg, X_WG_SIDE, 0.07, ok=ok, step=s) for s in (None, step)]
    ports = ("gantry_desired_state", "wsg_position", "phase")
    times = np.concatenate([np.arange(int(cfg.end_time() / step) + 60) * step,
                            np.arange(0.0, cfg.end_time() + 0.1, 0.0137)])
    stepped = sims[1][2]
    ctx = stepped.GetMyContextFromRoot(sims[1][0].get_context())
    for sim, _, seq in sims:
        sim.AdvanceTo(cfg.latch_time + 1e-3)
    latched = ctx.get_abstract_state(0).get_value()
    assert len(latched.times) > 0.9 * cfg.end_time() / step  # the table is there
    hits = 0
    for t in sorted(times):
        out = []
        for sim, _, seq in sims:
            sim.get_mutable_context().SetTime(float(t))
            c = seq.GetMyContextFromRoot(sim.get_context())
            out.append([np.array(seq.GetOutputPort(p).Eval(c)) for p in ports])
        for a, b in zip(*out):
            assert np.array_equal(a, b), t
        hits += latched.index(float(t)) >= 0
    assert hits >= len(latched.times) - 1  # every step time after the latch was looked up


def test_sequencer_step_must_be_positive():
    with pytest.raises(ValueError, match="step"):
        GraspSequencer(SequencerConfig(), step=0.0)
