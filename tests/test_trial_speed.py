"""The faster per-step paths of a trial give the trial of the plain ones, bit for bit.

The sequencer's step table (``GraspSequencer(step=...)``) against the live motion, and the
trial monitor's int-indexed contact classification against the set-based code it replaced
(``_reference_sample`` below).
"""

import numpy as np
import pytest

from partgrasp_drake.sim.trial import TrialWorld
from partgrasp_drake.systems import scene as scene_module
from partgrasp_drake.systems.monitor import _FLAGS, SAMPLE_SIZE
from partgrasp_drake.systems.scene import SceneConfig
from partgrasp_drake.systems.sequencer import GraspSequencer
from partgrasp_drake.world.transforms import make_pose

POC = "package://partgrasp_drake/objects/poc/"
SIDE = make_pose((0, 0, 0), rpy=np.radians([90.0, 0.0, 90.0]))


def _config(model="cylinder_medium", yaw=30.0):
    cfg = SceneConfig()
    cfg.object.model = POC + model + ".sdf"
    cfg.object.yaw_deg = yaw
    return cfg


def _reference_sample(monitor, context, scene):
    """TrialMonitor's sample as the code before the int-indexed kinds computed it."""
    poses = monitor._poses.Eval(context)
    flags = dict.fromkeys(_FLAGS, False)
    touch = None
    contacts = monitor._contacts.Eval(context)
    pairs = [(c.bodyA_index(), c.bodyB_index(), c.contact_point) for c in
             (contacts.point_pair_contact_info(i)
              for i in range(contacts.num_point_pair_contacts()))]
    # The objects rest on the table through hydroelastic contact (systems.table_contact).
    inspector = scene.scene_graph.model_inspector()

    def body(gid):
        return scene.plant.GetBodyFromFrameId(inspector.GetFrameId(gid)).index()

    pairs += [(body(s.id_M()), body(s.id_N()), s.centroid) for s in
              (contacts.hydroelastic_contact_info(i).contact_surface()
               for i in range(contacts.num_hydroelastic_contacts()))]
    for a, b, point in pairs:
        for x, y in ((a, b), (b, a)):
            if y in monitor._object:
                flags["left_touches_object"] |= x == monitor._left
                flags["right_touches_object"] |= x == monitor._right
                flags["palm_touches_object"] |= x == monitor._palm
                flags["object_touches_table"] |= x in monitor._table
                if touch is None and x in monitor._gripper:
                    touch = point
            elif y in monitor._table and x in monitor._gripper:
                flags["gripper_touches_table"] = True
    q = monitor._gripper_state.Eval(context)
    return np.concatenate([
        [monitor._phase.Eval(context)[0]],
        poses[int(monitor._object_body)].GetAsMatrix4().ravel(),
        poses[int(monitor._palm)].GetAsMatrix4().ravel(),
        [q[1] - q[0]], [float(flags[f]) for f in _FLAGS],
        np.full(3, np.nan) if touch is None else np.asarray(touch(), float)])


@pytest.mark.sim
def test_monitor_sample_equals_the_reference_through_a_trial():
    cfg = _config()
    world = TrialWorld(cfg)
    world._reset(cfg, SIDE, 0.09)
    sim = world.simulator
    sim.Initialize()
    monitor = world.scene.monitor
    seen = np.zeros(len(_FLAGS), bool)
    for t in np.arange(0.01, cfg.sequencer.end_time(), 0.01):
        sim.AdvanceTo(t)
        ctx = monitor.GetMyContextFromRoot(sim.get_context())
        got = np.array(monitor.get_output_port().Eval(ctx))
        assert got.shape == (SAMPLE_SIZE,)
        np.testing.assert_array_equal(got, _reference_sample(monitor, ctx, world.scene))
        seen |= got[34:34 + len(_FLAGS)] > 0.5
    # The trial went through contacts of both fingers and of the object with the table.
    assert seen[0] and seen[1] and seen[4]


@pytest.mark.sim
@pytest.mark.parametrize("model, width", [("cylinder_medium", 0.09), ("box", 0.075)])
def test_stepped_sequencer_gives_the_same_trial(monkeypatch, model, width):
    cfg = _config(model)
    X_OG = SIDE if model != "box" else make_pose((0, 0, 0.04), rpy=np.radians([180, 0, 0]))
    logs, results = [], []
    for stepped in (True, False):
        if not stepped:  # the sequencer without its table: every output computed live
            monkeypatch.setattr(scene_module, "GraspSequencer",
                                lambda config, step=None: GraspSequencer(config))
        world = TrialWorld(cfg)
        assert (world.scene.sequencer._step is not None) == stepped
        results.append(world.run(cfg, X_OG=X_OG, grasp_width=width))
        log = world.scene.monitor_log.FindLog(world.simulator.get_context())
        logs.append((log.sample_times().copy(), log.data().copy()))
    np.testing.assert_array_equal(logs[0][0], logs[1][0])
    np.testing.assert_array_equal(logs[0][1], logs[1][1])
    assert results[0].success == results[1].success
    assert results[0].failure_reason == results[1].failure_reason


@pytest.mark.sim
def test_the_default_plant_steps_by_a_discrete_update_and_judges_as_the_sampled_one():
    # Sampled output ports live in an abstract state that the step updates (an
    # unrestricted update, followed by the simulator's witness-function search); the
    # default plant computes its outputs from the current state instead (issue 10).
    fast = _config()
    world = TrialWorld(fast)
    plant_context = world.scene.plant.GetMyContextFromRoot(world.simulator.get_context())
    assert plant_context.num_abstract_states() == 0
    sampled = _config()
    sampled.plant.use_sampled_output_ports = True
    a = world.run(fast, X_OG=SIDE, grasp_width=0.09)
    b = TrialWorld(sampled).run(sampled, X_OG=SIDE, grasp_width=0.09)
    assert a.success and b.success
    assert a.lift_height == pytest.approx(b.lift_height, abs=1e-3)
    assert a.slip_distance == pytest.approx(b.slip_distance, abs=1e-3)
