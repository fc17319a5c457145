"""Evaluation bookkeeping: seeds, results file, summary (no simulation).

The objects file is tested in test_object_sets.py."""

import json

import numpy as np
import pytest

from partgrasp_drake.errors import ConfigError
from partgrasp_drake.sim.evaluate import (Protocol, format_summary, random_camera, summarize,
                                          trial_placement, trial_seed, wilson_interval)
from partgrasp_drake.sim.results import read_records


def test_trial_seeds_and_placements_are_reproducible_and_in_range():
    s = trial_seed(0, "mug", 3)
    assert s == trial_seed(0, "mug", 3) != trial_seed(0, "mug", 4) != trial_seed(1, "mug", 3)
    xs = [trial_placement(trial_seed(0, "mug", t)) for t in range(200)]
    assert all(abs(x) <= 0.04 and abs(y) <= 0.04 and 0 <= yaw < 360 for x, y, yaw in xs)
    assert max(yaw for _, _, yaw in xs) > 300 and min(yaw for _, _, yaw in xs) < 60


def test_wilson_interval():
    lo, hi = wilson_interval(8, 10)
    assert lo == pytest.approx(0.490, abs=1e-3) and hi == pytest.approx(0.943, abs=1e-3)
    assert wilson_interval(0, 10)[0] == pytest.approx(0) and wilson_interval(10, 10)[1] == pytest.approx(1)
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_results_file_with_a_torn_last_line(tmp_path):
    p = tmp_path / "r.jsonl"
    rows = [{"object": "a", "trial": i, "success": i % 2 == 0} for i in range(3)]
    p.write_text("".join(json.dumps(r) + "\n" for r in rows) + '{"object": "a", "tr')
    assert read_records(p) == rows
    p.write_text('{"object": 1}\nnot json\n{"object": 2}\n')
    with pytest.raises(ConfigError, match=r"r.jsonl:2: not a JSON line"):
        read_records(p)


def test_random_cameras_cover_the_protocol_ranges():
    target = np.array([0.01, -0.02, 0.08])
    eyes = []
    for t in range(300):
        eye, aim = random_camera(trial_seed(0, "mug", t), target)
        d = eye - aim
        r = np.linalg.norm(d)
        el = np.degrees(np.arcsin(d[2] / r))
        assert 0.5 <= r <= 0.8 and 30 <= el <= 55
        assert np.all(np.abs(aim - target) <= 0.02)
        eyes.append(d[:2] / np.linalg.norm(d[:2]))
    az = np.degrees(np.arctan2(*np.array(eyes).T[::-1])) % 360
    # Every side: each quarter of the circle holds some cameras.
    assert all(np.any((az >= q) & (az < q + 90)) for q in (0, 90, 180, 270))
    e1, _ = random_camera(trial_seed(0, "mug", 3), target)
    e2, _ = random_camera(trial_seed(0, "mug", 3), target)
    np.testing.assert_array_equal(e1, e2)


@pytest.mark.parametrize("kw, words", [({"camera": "ceiling"}, "--camera"),
                                       ({"pad_friction": -0.5}, "--pad-friction"),
                                       ({"pad_friction": float("nan")}, "--pad-friction"),
                                       ({"object_friction": 0.0}, "--object-friction")])
def test_bad_protocols_are_refused(kw, words):
    with pytest.raises(ConfigError, match=words):
        Protocol(**kw).validate()


def test_the_protocols_object_friction_reaches_the_scene_and_only_then():
    from partgrasp_drake.sim.evaluate import trial_scene
    from partgrasp_drake.world.object_sets import EvalObject

    obj = EvalObject("can", "package://partgrasp_drake/objects/poc/cylinder_medium.sdf")
    assert trial_scene(obj, 5, Protocol()).object.friction is None
    assert trial_scene(obj, 5, Protocol(object_friction=0.4)).object.friction == 0.4


def test_summary_per_object_and_group():
    rows = ([{"object": "a", "group": "easy", "trial": i, "success": True, "planning_ms": 10.0,
              "failure_reason": None} for i in range(4)]
            + [{"object": "b", "group": "hard", "trial": i, "success": i == 0,
                "planning_ms": 30.0, "failure_reason": None if i == 0 else "missed",
                "pushed_before_close": i < 2} for i in range(4)])
    s = summarize(rows, "part")
    assert (s["trials"], s["successes"], s["success_rate"]) == (8, 5, 5 / 8)
    assert s["planning_ms_median"] == 20.0
    assert s["per_object"]["b"]["failures"] == {"missed": 3}
    assert s["per_group"]["easy"]["success_rate"] == 1.0
    assert s["per_group"]["hard"]["successes"] == 1
    assert (s["pushed"], s["per_group"]["hard"]["pushed_share"]) == (2, 0.5)
    text = format_summary(s)
    assert "[hard]" in text and "ALL" in text and "5/8" in text and "pushed" in text


def test_an_unset_object_friction_leaves_the_scene_digest_as_before_the_field():
    import hashlib
    import json
    from dataclasses import asdict

    from partgrasp_drake.sim.evaluate import config_digests
    from partgrasp_drake.systems.scene_config import SceneConfig

    def without_friction(scene, leave_out):
        d = {k: v for k, v in asdict(scene).items() if k not in leave_out}
        del d["object"]["friction"]
        return hashlib.sha256(json.dumps(d, sort_keys=True, default=repr).encode()).hexdigest()

    for robot, leave_out in (("gantry", ("robot", "arm")), ("arm", ())):
        got = config_digests("part", robot=robot)["scene_config_sha256"]
        assert got == without_friction(SceneConfig(robot=robot), leave_out)
