"""One grasp trial with the arm, end to end: camera, planner with the reachability stage,
the arm's IK sequencer and PD joints, the judge."""

import numpy as np
import pytest

from partgrasp_drake.systems.scene_config import ObjectConfig, SceneConfig

BOTTLE = "package://partgrasp_drake/objects/novel/wine_bottle.sdf"


@pytest.mark.sim
@pytest.mark.slow
def test_arm_plans_a_reachable_grasp_and_lifts_the_object():
    from partgrasp_drake.sim.trial import run_trial
    from partgrasp_drake.systems.arm import arm_kinematics_for
    from partgrasp_drake.systems.planner import PartGraspPlanner, planner_config_for

    scene = SceneConfig(robot="arm", object=ObjectConfig(model=BOTTLE))
    planner = PartGraspPlanner(None, planner_config_for(scene))
    result = run_trial(scene, grasp_source=planner)
    assert result.success, (result.failure_reason, result.message)
    assert result.lift_height >= 0.10
    assert result.plan["code"] == "planned"
    assert [s["name"] for s in result.plan["stages"]][-2:] == ["reachability", "choose"]
    # The sim lasted the arm's longer first move (arm.move_time replaces to_safe_height).
    assert result.sim_time >= scene.sequencer.end_time() + scene.arm.move_time \
        - scene.sequencer.durations.to_safe_height
    kin = arm_kinematics_for(scene)
    assert kin.reach(np.array(result.X_WG), 0.10, 0.15) is not None or kin.reach(
        np.array(result.X_WG) @ np.diag([-1.0, -1.0, 1.0, 1.0]), 0.10, 0.15) is not None


@pytest.mark.sim
def test_an_unreachable_scripted_grasp_is_refused_as_unreachable():
    from partgrasp_drake.sim.trial import run_trial
    from partgrasp_drake.world.transforms import make_pose

    scene = SceneConfig(robot="arm")
    # A side grasp from the far side of the table: the wrist would be 0.9 m out.
    R = np.column_stack([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])  # z_G = -y_W, toward the base
    result = run_trial(scene, X_OG=make_pose([0.0, 0.0, 0.06], R=R), grasp_width=0.08)
    assert not result.success and result.failure_reason == "unreachable"
    assert result.phase_reached in ("aborted", "wait")


@pytest.mark.sim
@pytest.mark.slow
def test_evaluate_with_the_arm_names_it_in_the_run(tmp_path):
    import json

    from partgrasp_drake.sim.evaluate import Protocol, evaluate

    objects = tmp_path / "objects.yaml"
    objects.write_text("objects:\n  - {name: tumbler, group: limit, place: [0.0, 0.14, 0],\n"
                       "     model: package://partgrasp_drake/objects/novel/tumbler.sdf}\n")
    out = tmp_path / "r.jsonl"
    summary = evaluate(None, objects, 1, 0, "part", out, protocol=Protocol(robot="arm"),
                       show_progress=False)
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    trial = next(r for r in rows if "object" in r)
    assert trial["failure_reason"] not in ("unreachable", "arm_collision")
    assert "reachability" in [s["name"] for s in trial["stages"]]
    header = json.dumps(rows[0])
    assert '"robot": "arm"' in header
    assert summary is not None


@pytest.mark.sim
@pytest.mark.slow
def test_the_arm_example_closes_the_loop():
    import subprocess
    import sys
    from pathlib import Path

    example = Path(__file__).resolve().parents[1] / "examples" / "planner_with_an_arm.py"
    r = subprocess.run([sys.executable, str(example)], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.startswith("planned") and "reachability" in r.stdout
    assert ": lifted" in r.stdout


@pytest.mark.sim
def test_the_arm_sequencer_sees_the_planners_snapshot():
    """The arm's first move keeps clear of the points the planner was given: the scene
    wires the camera snapshot into the sequencer's ``point_cloud`` input."""
    from partgrasp_drake.systems.planner import PartGraspPlanner, planner_config_for
    from partgrasp_drake.systems.scene import build_scene

    scene = SceneConfig(robot="arm", object=ObjectConfig(model=BOTTLE))
    built = build_scene(scene, grasp_source=PartGraspPlanner(None, planner_config_for(scene)))
    context = built.diagram.CreateDefaultContext()
    port = built.sequencer.GetInputPort("point_cloud")
    assert port.HasValue(built.sequencer.GetMyContextFromRoot(context))
    bare = build_scene(SceneConfig(robot="arm", cameras=[]), X_OG=np.eye(4))
    ctx = bare.diagram.CreateDefaultContext()
    assert not bare.sequencer.GetInputPort("point_cloud").HasValue(
        bare.sequencer.GetMyContextFromRoot(ctx))
