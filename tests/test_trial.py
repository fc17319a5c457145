"""Grasp trials in Drake: scripted grasps succeed or fail for the right reason."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.perception import PointCloud
from pydrake.systems.framework import LeafSystem

from partgrasp_drake.cli import main
from partgrasp_drake.world.schedule import Phase
from partgrasp_drake.sim.trial import FAILURE_REASONS, TrialCriteria, judge, run_trial
from partgrasp_drake.systems.monitor import Sample
from partgrasp_drake.systems.scene import SceneConfig
from partgrasp_drake.world.transforms import make_pose

POC = "package://partgrasp_drake/objects/poc/"
# Side grasp of an upright cylinder: approach along x of O, close along y of O, at mid-height.
SIDE = make_pose((0, 0, 0), rpy=np.radians([90.0, 0.0, 90.0]))
# Top grasp of the box: approach down, close across its 5 cm side, pads 2 cm below the top.
TOP = make_pose((0, 0, 0.04), rpy=np.radians([180.0, 0.0, 0.0]))


def _config(model, x=0.0, y=0.0, yaw=0.0):
    cfg = SceneConfig()
    cfg.cameras = []  # the scripted trials do not need to see
    cfg.object.model = POC + model
    cfg.object.x, cfg.object.y, cfg.object.yaw_deg = x, y, yaw
    return cfg


@pytest.mark.sim
def test_side_grasp_on_cylinder_succeeds():
    r = run_trial(_config("cylinder_medium.sdf", 0.02, -0.03, 40), X_OG=SIDE, grasp_width=0.09)
    assert r.success, r.message
    assert r.failure_reason is None and r.held_through_hold
    assert r.lift_height >= 0.10 and r.slip_distance < 0.005
    assert not r.touched_object_before_close
    json.dumps(r.to_dict())  # JSON-ready


@pytest.mark.sim
def test_top_grasp_on_box_succeeds():
    r = run_trial(_config("box.sdf", yaw=-25), X_OG=TOP, grasp_width=0.075)
    assert r.success, r.message
    assert r.lift_height >= 0.10 and r.slip_angle_deg < 2.0


@pytest.mark.sim
def test_grasp_shifted_off_the_object_misses():
    shifted = TOP @ make_pose((0.0, 0.08, 0.0))  # 8 cm along y of G: beside the box
    r = run_trial(_config("box.sdf", yaw=-25), X_OG=shifted, grasp_width=0.075)
    assert not r.success
    assert r.failure_reason == "missed", r.message
    assert r.finger_width_after_close < 0.005  # closed on nothing


@pytest.mark.sim
def test_fingers_inside_the_table_collide():
    # The side grasp lowered so that G is 5 mm above the table: palm and fingers reach into it.
    low = make_pose((0, 0, -0.075)) @ SIDE
    r = run_trial(_config("cylinder_medium.sdf"), X_OG=low, grasp_width=0.09)
    assert not r.success
    assert r.failure_reason == "collision_with_table", r.message


class _Candidate:
    def __init__(self, n):
        self.n = n

    def to_dict(self):
        return {"points": self.n}


class CloudTopGrasp(LeafSystem):
    """A stand-in planner: a top grasp at the centre of the cloud's bounding box."""

    def __init__(self, status="planned"):
        super().__init__()
        self.seen = []
        self._status = status
        self._cloud = self.DeclareAbstractInputPort("point_cloud",
                                                    AbstractValue.Make(PointCloud(0)))
        self.DeclareAbstractOutputPort("X_WG", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc_grasp)
        self.DeclareVectorOutputPort("grasp_width", 1,
                                     lambda c, out: out.SetAtIndex(0, 0.09))
        self.DeclareAbstractOutputPort("status", lambda: AbstractValue.Make("planned"),
                                       lambda c, out: out.set_value(self._status))
        self.DeclareAbstractOutputPort(
            "grasp_candidates", lambda: AbstractValue.Make([]),
            lambda c, out: out.set_value([] if self._status != "planned" else
                                         [_Candidate(self._cloud.Eval(c).size())]))

    def _calc_grasp(self, context, output):
        p = self._cloud.Eval(context).xyzs()
        self.seen.append(p.shape[1])
        centre = 0.5 * (p.min(axis=1) + p.max(axis=1))
        top = p[2].max()
        output.set_value(RigidTransform(RollPitchYaw(math.pi, 0, 0),
                                        [centre[0], centre[1], top - 0.025]))


@pytest.mark.sim
def test_grasp_source_gets_the_snapshot_and_drives_the_sequencer():
    cfg = _config("cylinder_medium.sdf", 0.03, 0.02)
    cfg.cameras = SceneConfig().cameras
    planner = CloudTopGrasp()
    r = run_trial(cfg, grasp_source=planner)
    assert r.success, r.message
    assert len(planner.seen) == 1 and planner.seen[0] > 1000  # planned once, on a real cloud
    X_WG = np.array(r.X_WG)
    np.testing.assert_allclose(X_WG[:2, 3], [0.03, 0.02], atol=0.004)
    assert r.grasp_width == pytest.approx(0.09)
    # What it decided, read from its ports, and the cloud it decided on.
    assert r.snapshot_cloud.shape == (planner.seen[0], 3)
    assert r.plan == {"code": "planned", "n_accepted": 1, "best": {"points": planner.seen[0]}}
    d = r.to_dict()
    assert d["plan"] == r.plan and "snapshot_cloud" not in d
    json.dumps(d)


@pytest.mark.sim
def test_grasp_source_without_a_grasp_is_no_grasp():
    cfg = _config("box.sdf")
    cfg.cameras = SceneConfig().cameras
    r = run_trial(cfg, grasp_source=CloudTopGrasp(status="no_grasp"))
    assert not r.success and r.failure_reason == "no_grasp"
    assert r.phase_reached == "aborted"
    assert r.plan == {"code": "no_grasp", "n_accepted": 0, "best": None}


@pytest.mark.sim
def test_trial_is_the_same_with_caching_off():
    # A short trial (caching off is ~15x slower): every value read through a stale cache
    # entry, or kept outside the Context, would show as a difference.
    cfg = _config("box.sdf", yaw=-25)
    d = cfg.sequencer.durations
    d.to_safe_height, d.to_pregrasp, d.approach, d.close, d.lift, d.hold = (
        0.3, 0.2, 0.2, 0.3, 0.2, 0.1)
    cfg.sequencer.lift_height = 0.03
    runs = [run_trial(cfg, X_OG=TOP, grasp_width=0.075, caching=c).to_dict() for c in (True, False)]
    for r in runs:
        r.pop("wall_time"), r.pop("build_time")
    assert runs[0]["phase_reached"] == "done" and runs[0]["finger_width_after_close"] > 0.03
    assert runs[0] == runs[1]


@pytest.mark.sim
def test_cli_simulate_prints_one_json_record_and_writes_offline_html(tmp_path):
    html = tmp_path / "trial.html"
    proc = subprocess.run(
        [sys.executable, "-m", "partgrasp_drake.cli", "simulate",
         "--object", POC + "cylinder_small.sdf", "--grasp", "0 0 0 90 0 90", "--width", "0.08",
         "--object-pose", "0.01 0 15", "--record", str(html)],
        capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    record = json.loads(proc.stdout)  # exactly one JSON document
    assert record["success"] is True and record["failure_reason"] is None
    assert np.array(record["X_WO"]).shape == (4, 4)
    text = html.read_text()
    assert "<html" in text.lower() and len(text) > 100_000  # meshcat's viewer is inlined
    lowered = text.lower()
    for external in ('<script src="http', "<script src='http", '<link rel="stylesheet" href="http'):
        assert external not in lowered


def test_cli_bad_input_is_one_clear_line(capsys, tmp_path):
    assert main(["simulate", "--object", POC + "box.sdf", "--grasp", "0 0 0.04 180"]) == 2
    err = capsys.readouterr().err
    assert "--grasp: expected 6 numbers" in err and "Traceback" not in err
    assert main(["simulate", "--object", str(tmp_path / "no.sdf"), "--grasp", "0 0 0 0 0 0"]) == 2
    assert "no.sdf" in capsys.readouterr().err


# --- judging, on synthetic samples ------------------------------------------------------------

def _sample(t, phase, z=0.05, x=0.0, pads=(False, False), table=False, width=0.06, gz=None):
    X_WO = make_pose((x, 0, z))
    X_WG = make_pose((0, 0, z if gz is None else gz))
    return Sample(t, int(phase), X_WO, X_WG, width, pads[0], pads[1], False, table, True)


def _timeline(lift_dz=0.15, hold_pads=(True, True), drop_at_end=False, closed_width=0.06,
              close_pads=(True, True)):
    # Opened to 9 cm on the way in, closed onto a 6 cm part.
    s = [_sample(0.0, Phase.WAIT), _sample(0.5, Phase.TO_SAFE_HEIGHT, width=0.09),
         _sample(1.0, Phase.APPROACH, width=0.09),
         _sample(1.5, Phase.CLOSE, pads=close_pads, width=closed_width),
         _sample(2.0, Phase.LIFT, pads=(True, True)),
         _sample(2.5, Phase.LIFT, z=0.05 + lift_dz, pads=(True, True))]
    for k in range(5):
        pads = hold_pads if k == 2 else (True, True)
        if drop_at_end and k == 4:
            pads = (False, False)
        s.append(_sample(3.0 + 0.2 * k, Phase.HOLD, z=0.05 + lift_dz, pads=pads,
                         gz=0.05 + lift_dz))
    return s


@pytest.mark.parametrize("samples, reason", [
    (_timeline(), None),
    (_timeline(lift_dz=0.05), "slipped"),
    (_timeline(hold_pads=(True, False)), "slipped"),
    (_timeline(drop_at_end=True), "dropped"),
    # One pad's contact missing at the last close sample: lifted and held is a success...
    (_timeline(close_pads=(True, False)), None),
    # ... and not held after, a miss.
    (_timeline(close_pads=(True, False), drop_at_end=True), "missed"),
    (_timeline(close_pads=(True, False), lift_dz=0.05), "missed"),
    # Fingertips jammed at full opening (on a rim) and raised the body: not a grasp.
    (_timeline(closed_width=0.088), "jammed"),
    ([_sample(0, Phase.WAIT), _sample(0.09, Phase.WAIT, x=0.03)], "object_unstable"),
    ([_sample(0, Phase.WAIT), _sample(1, Phase.APPROACH, table=True)], "collision_with_table"),
    ([_sample(0, Phase.WAIT), _sample(1, Phase.CLOSE, pads=(True, False), width=0.0)], "missed"),
    ([_sample(0, Phase.WAIT), _sample(1, Phase.ABORTED)], "no_grasp"),
])
def test_judge(samples, reason):
    X_WO0 = make_pose((0, 0, 0.05))
    v = judge(samples, X_WO0, TrialCriteria())
    assert v.failure_reason == reason, v.message
    assert v.success == (reason is None)
    assert reason is None or reason in FAILURE_REASONS


@pytest.mark.parametrize("samples", [
    # A push on the way in is the gripper's doing even if no sample caught the contact.
    [_sample(0, Phase.WAIT), _sample(1, Phase.TO_PREGRASP, x=0.03)],
    [_sample(0, Phase.WAIT), _sample(1, Phase.APPROACH, pads=(True, False)),
     _sample(1.1, Phase.APPROACH, x=0.02, pads=(True, False))]])
def test_the_strict_protocol_fails_a_push_before_closing(samples):
    v = judge(samples, make_pose((0, 0, 0.05)), TrialCriteria(push_fails=True))
    assert v.failure_reason == "collision_on_approach" and v.pushed_before_close
    assert judge(samples, make_pose((0, 0, 0.05)), TrialCriteria()).failure_reason \
        != "collision_on_approach"


@pytest.mark.parametrize("hold", [True, False])
def test_a_push_before_closing_is_recorded_and_the_trial_goes_on(hold):
    s = _timeline(drop_at_end=not hold)
    s[2] = _sample(1.0, Phase.APPROACH, x=0.02, pads=(True, False), width=0.09)
    v = judge(s, make_pose((0, 0, 0.05)), TrialCriteria())
    assert v.pushed_before_close and v.push_distance == pytest.approx(0.02)
    assert v.success == hold and v.failure_reason == (None if hold else "dropped")
    assert json.loads(json.dumps(v.to_dict()))["pushed_before_close"] is True


def test_judge_tolerates_a_touch_that_does_not_push():
    s = _timeline()
    s[2] = _sample(1.0, Phase.APPROACH, x=0.002, pads=(True, False), width=0.09)
    v = judge(s, make_pose((0, 0, 0.05)), TrialCriteria())
    assert v.success and v.touched_object_before_close and not v.pushed_before_close
