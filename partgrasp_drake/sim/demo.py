"""``partgrasp demo``: the whole method on the proof of concept, headless.

1. Learn the proof-of-concept dictionary (``examples/poc/demos.yaml``, shipped
   in the package too) and draw its figures (Fig. 5c, 7, 8, 9).
2. Grasp a novel object, one never seen in training, from one depth snapshot:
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


def run_demo(output: Path, object_model: str, object_pose, seed: int = 0) -> str:
    from ..cli import learn_dictionary
    from ..figures import plot_grasp_on_cloud
    from ..systems.planner import PartGraspPlanner, PlannerConfig
    from ..systems.scene import SceneConfig, camera_poses
    from ..transforms import transform_points
    from .trial import run_trial

    output = Path(output)
    output.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    log.info("learning the proof-of-concept dictionary ...")
    learner, figures = learn_dictionary(poc_demos_path(), output / "dictionary.npz",
                                        figures=output / "figures", seed=seed)
    dictionary = learner.dictionary_
    t_learn = time.perf_counter() - t0

    config = SceneConfig()
    config.object.model = object_model
    config.object.x, config.object.y, config.object.yaw_deg = (float(v) for v in object_pose)
    pc = PlannerConfig(method="part")
    pc.matching.seed = seed
    pc.matching.view_points = tuple(tuple(X.translation()) for X in camera_poses(config))
    planner = PartGraspPlanner(dictionary, pc)
    log.info("grasping %s from one snapshot ...", object_model)
    result = run_trial(config, grasp_source=planner, record=output / "trial.html")
    cands, status = planner.last_plan or ([], None)
    record = result.to_dict()
    record["plan"] = {**(status.to_dict() if status else {}),
                      **({"best": cands[0].to_dict()} if cands else {})}
    write_json_atomic(output / "trial.json", record)

    picture = output / "fig10_grasp_on_cloud.png"
    if cands:
        best = cands[0]
        proto = dictionary[best.prototype]
        title = (f"prototype {best.prototype} ({proto.grasp_type}, {proto.roi.name}) on the "
                 f"observed cloud: fit cost {best.score:.3f}")
        plot_grasp_on_cloud(planner.last_cloud, best.X_WG, best.width, picture, title,
                            transform_points(best.X_WG, proto.points))
    else:
        plot_grasp_on_cloud(planner.last_cloud if planner.last_cloud is not None
                            else np.zeros((1, 3)), np.eye(4), 0.11, picture,
                            f"no grasp: {status.message if status else 'not planned'}")
    lines = [
        f"dictionary: {len(dictionary)} prototypes from {len(learner.candidates_)} candidates "
        f"({t_learn:.1f} s) -> {output / 'dictionary.npz'}",
        f"figures: {', '.join(str(f) for f in figures)}",
        f"novel object: {object_model}",
        f"plan: {status.code if status else '-'} ({status.message if status else ''}), "
        f"{status.planning_ms:.0f} ms" if status else "plan: -",
    ]
    if cands:
        lines.append(f"chosen grasp: prototype {cands[0].prototype}, fit cost "
                     f"{cands[0].score:.3f}, opening {cands[0].width * 1000:.0f} mm")
    lines += [
        f"trial: {'SUCCESS' if result.success else 'FAILED (' + str(result.failure_reason) + ')'}"
        f", lifted {result.lift_height * 100:.1f} cm -> {output / 'trial.json'}",
        f"picture: {picture}",
        f"replay: {output / 'trial.html'} (open in a browser; works offline)",
        f"total {time.perf_counter() - t0:.1f} s",
    ]
    return "\n".join(lines)


__all__ = ["run_demo", "poc_demos_path"]
