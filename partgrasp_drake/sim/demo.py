"""``partgrasp demo``: the whole method, headless.

1. Learn the proof-of-concept dictionary (``examples/poc/demos.yaml``, shipped
   in the package too) and draw its figures (Fig. 5c, 7, 8, 9): how learning
   works, in a few seconds.
2. Grasp a novel object, one never seen in training, from one depth snapshot
   with the default dictionary (learned from the training library and shipped
   with the package) or the one given:
   camera -> cloud -> PartGraspPlanner -> GraspSequencer -> gripper.
3. Write the trial record, a picture of the chosen grasp on the observed cloud
   (like the paper's Fig. 10) and a Meshcat HTML replay.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np

from .._io import write_json_atomic

log = logging.getLogger(__name__)


def poc_demos_path() -> Path:
    """The proof-of-concept demonstrations file (from a checkout or the installed package)."""
    here = Path(__file__).resolve().parents[1]
    for p in (here.parent / "examples" / "poc" / "demos.yaml", here / "_poc" / "demos.yaml"):
        if p.is_file():
            return p
    raise FileNotFoundError("the proof-of-concept demos.yaml is missing from this installation")


#: What ``run_demo`` writes into its output folder: files, and the figures' folder.
DEMO_FILES = ("dictionary.npz", "trial.json", "trial.html", "fig10_grasp_on_cloud.png")
DEMO_DIRS = ("figures",)


def check_demo_output(output, dictionary_path=None) -> Path:
    """Refuses, before any work and with one line, an output folder ``run_demo`` cannot
    write into (a file, under a file, read-only, one of its files a folder) or one whose
    ``dictionary.npz`` is the ``--dictionary`` to grasp with."""
    from .results import check_distinct, check_output_dir

    output = check_output_dir(output, DEMO_FILES, DEMO_DIRS)
    check_distinct({"--output": output / "dictionary.npz"}, {"--dictionary": dictionary_path})
    return output


def run_demo(output: Path, object_model: str, object_pose, seed: int = 0,
             dictionary_path=None, robot: str = "gantry") -> str:
    """Runs the demo into ``output`` and returns its summary lines. ``robot``: what carries
    the gripper in the grasp's scene (``SceneConfig.robot``: ``gantry`` or ``arm``; with
    the arm the planner keeps only the grasps it can reach and the replay shows it)."""
    from ..learn.dictionary import PartDictionary
    from ..learn.figures import plot_grasp_on_cloud
    from ..learn.learning import learn_dictionary
    from ..systems.planner import PartGraspPlanner, planner_config_for
    from ..systems.scene_config import SceneConfig
    from ..world.objects import load_object
    from ..world.transforms import transform_points
    from .trial import run_trial

    t0 = time.perf_counter()
    output = check_demo_output(output, dictionary_path)
    # The inputs of the grasp, too, fail now rather than after the learning.
    dictionary = (PartDictionary.load(dictionary_path) if dictionary_path
                  else PartDictionary.default())
    load_object(object_model)
    output.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    log.info("learning the proof-of-concept dictionary ...")
    learner, figures = learn_dictionary(poc_demos_path(), output / "dictionary.npz",
                                        figures=output / "figures", seed=seed)
    poc = learner.dictionary_
    t_learn = time.perf_counter() - t_start

    config = SceneConfig(robot=robot)
    try:
        config.validate()
    except ValueError as e:
        from ..errors import ConfigError

        raise ConfigError(str(e)) from None
    config.object.model = object_model
    config.object.x, config.object.y, config.object.yaw_deg = (float(v) for v in object_pose)
    pc = planner_config_for(config, "part")
    pc.matching.seed = seed
    planner = PartGraspPlanner(dictionary, pc)
    log.info("grasping %s from one snapshot ...", object_model)
    result = run_trial(config, grasp_source=planner, record=output / "trial.html")
    record = result.to_dict()
    write_json_atomic(output / "trial.json", record)
    # What the planner decided, as its output ports said at the end of the trial.
    plan = result.plan or {}
    status, best = plan, plan.get("best")

    picture = output / "fig10_grasp_on_cloud.png"
    cloud = result.snapshot_cloud if result.snapshot_cloud is not None else np.zeros((1, 3))
    if best and best["prototype"] >= 0:
        proto = dictionary[best["prototype"]]
        X_WG = np.asarray(best["X_WG"])
        title = (f"prototype {best['prototype']} ({proto.grasp_type}, {proto.roi.name}) on the "
                 f"observed cloud: fit cost {best['score']:.3f}")
        plot_grasp_on_cloud(cloud, X_WG, best["width"], picture, title,
                            transform_points(X_WG, proto.points))
    elif best:  # a geometric generator's grasp: no prototype, no fit cost
        plot_grasp_on_cloud(cloud, np.asarray(best["X_WG"]), best["width"], picture,
                            f"{best['method']} grasp on the observed cloud")
    else:
        plot_grasp_on_cloud(cloud, np.eye(4), pc.gripper.stroke, picture,
                            f"no grasp: {status.get('message', 'not planned')}")
    lines = [
        f"proof of concept: {len(poc)} prototypes from {len(learner.candidates_)} candidates "
        f"({t_learn:.1f} s) -> {output / 'dictionary.npz'}",
        f"figures: {', '.join(str(f) for f in figures)}",
        f"grasping with: {dictionary_path or 'the default dictionary'} ({len(dictionary)} "
        f"prototypes from {len(dictionary.candidates)} candidates of {len(dictionary.grasps)} "
        "grasps)",
        f"novel object: {object_model}" + (" (grasped by the arm)" if robot == "arm" else ""),
        f"plan: {status['code']} ({status['message']}), {status['planning_ms']:.0f} ms"
        if status else "plan: -",
    ]
    if best:
        by = (f"prototype {best['prototype']}, fit cost {best['score']:.3f}"
              if best["score"] is not None else f"{best['method']} (no fit cost)")
        lines.append(f"chosen grasp: {by}, opening {best['width'] * 1000:.0f} mm")
    lines += [
        f"trial: {'SUCCESS' if result.success else 'FAILED (' + str(result.failure_reason) + ')'}"
        f", lifted {result.lift_height * 100:.1f} cm -> {output / 'trial.json'}",
        f"picture: {picture}",
        f"replay: {output / 'trial.html'} (open in a browser; works offline)",
        f"total {time.perf_counter() - t0:.1f} s",
    ]
    return "\n".join(lines)


__all__ = ["run_demo", "check_demo_output", "poc_demos_path"]
