"""``partgrasp validate-demos``: demonstrations are experience -- keep the grasps that work.

Each demonstrated grasp is executed in the Drake world (the object at rest
on the table at the workspace centre, the grasp ``X_OG`` as given, opened to
its width), ``trials`` times with small pose noise on the grasp (seeded per
grasp and trial). A grasp is kept when every one of its trials lifts and
holds the object (the paper's "successfully executed grasps"); a grasp that
fails is never kept. The kept grasps are written in the same format, and the
rejections counted by failure reason.

Trial records go to a results file (``ResultsFile``) as they finish, so a
killed run resumes where it stopped and never mixes two runs' parameters.
"""

from __future__ import annotations

import logging
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._io import check_output_path, write_text_atomic
from .._progress import progress
from ..learn.demos import Demonstrations, dump_demos, load_demos
from ..errors import ConfigError
from ..learn.parts import load_roi_config
from ..world.transforms import make_pose
from .results import (ResultsFile, check_distinct, check_results_path, file_sha256,
                      models_sha256)
from .runner import run_tasks

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class GraspNoise:
    """Pose noise of validation trials: Gaussian, per axis, on G in the object frame."""

    position_sigma: float = 0.002    # metres
    angle_sigma_deg: float = 2.0     # degrees, roll, pitch and yaw


def noisy_grasp(X_OG: np.ndarray, seed: int, noise: GraspNoise) -> np.ndarray:
    """``X_OG`` moved by a small seeded random rigid motion expressed in G."""
    rng = np.random.default_rng(seed)
    delta = make_pose(rng.normal(0.0, noise.position_sigma, 3),
                      rpy=np.radians(rng.normal(0.0, noise.angle_sigma_deg, 3)))
    return np.asarray(X_OG, float) @ delta


def _trial_seed(seed: int, grasp: int, trial: int) -> int:
    return (int(seed) * 1_000_003 + grasp * 1009 + trial) % (2 ** 32)


def run_validation_trial(task) -> dict:
    """One trial of one grasp (a task of ``validate_demos``); returns its record."""
    from ..systems.scene_config import SceneConfig
    from .trial import shared_world

    grasp, trial, obj, model, X_OG, width = task
    config = SceneConfig(cameras=[])  # a scripted grasp needs no camera
    config.object.model = str(model)
    # Demonstrations come object by object: one diagram per object, reset per grasp.
    result = shared_world(config).run(config, X_OG=np.asarray(X_OG), grasp_width=width)
    return {"grasp": grasp, "trial": trial, "object": obj, "success": bool(result.success),
            "failure_reason": result.failure_reason, "message": result.message,
            "lift_height": result.lift_height}


def validate_demos(demos_path, output, trials: int = 1, workers: int = 1,
                   scheduler: str | None = None, seed: int = 0, results=None,
                   resume: bool = False, noise: GraspNoise = GraspNoise(),
                   show_progress: bool = True) -> dict:
    """Executes every grasp of ``demos_path``; writes the kept ones to ``output``.

    ``results`` is the trial-records file (default: ``OUTPUT.trials.jsonl``).
    Returns a report: grasps in and kept, trials, rejections by failure reason.
    """
    if trials < 1:
        raise ConfigError(f"--trials: expected >= 1, got {trials}")
    if workers < 1:
        raise ConfigError(f"--workers: expected >= 1, got {workers}")
    output = Path(output)
    results = Path(results) if results else output.with_name(output.name + ".trials.jsonl")
    # The kept demonstrations replace neither the input nor the trial records.
    check_distinct({"-o": output, "the trial records": results}, {"DEMOS": demos_path})
    check_output_path(output)
    check_results_path(results, resume)
    demos = load_demos(demos_path)
    rois = load_roi_config()
    used = {name: path for name, path in demos.objects.items()
            if any(g.object == name for g in demos.grasps)}
    run = {"command": "validate-demos", "demos_sha256": file_sha256(demos_path),
           "models_sha256": models_sha256(used),
           "trials": trials, "seed": seed, "noise": [noise.position_sigma,
                                                     noise.angle_sigma_deg]}
    tasks = []
    for gi, g in enumerate(demos.grasps):
        width = g.width if g.width is not None else rois[g.grasp_type].default_width
        for t in range(trials):
            X = noisy_grasp(g.X_OG, _trial_seed(seed, gi, t), noise)
            tasks.append((gi, t, g.object, str(demos.objects[g.object]), X.tolist(), width))
    with ResultsFile(results, run, resume) as sink:
        done = {(r["grasp"], r["trial"]) for r in sink.records}
        todo = [t for t in tasks if (t[0], t[1]) not in done]
        if done:
            log.info("resuming: %d trials already done, %d to run", len(done), len(todo))
        with progress(len(tasks), "validate-demos", initial=len(tasks) - len(todo),
                      enabled=show_progress) as bar:
            for _, record in run_tasks(run_validation_trial, todo, workers, scheduler):
                sink.append(record)
                bar.update(note="ok" if record["success"] else record["failure_reason"])
        records = sink.records
    by_grasp = {}
    for r in records:
        by_grasp.setdefault(r["grasp"], []).append(r)
    kept = [gi for gi in range(len(demos.grasps))
            if len(by_grasp.get(gi, [])) == trials and all(r["success"] for r in by_grasp[gi])]
    # A rejected grasp counts once, under the reason of its first failed trial.
    reasons = Counter(next(r["failure_reason"] for r in sorted(by_grasp[gi],
                                                               key=lambda r: r["trial"])
                           if not r["success"])
                      for gi in range(len(demos.grasps)) if gi not in set(kept))
    kept_demos = Demonstrations({name: path for name, path in demos.objects.items()
                                 if any(demos.grasps[gi].object == name for gi in kept)},
                                [demos.grasps[gi] for gi in kept], demos.source)
    write_text_atomic(output, dump_demos(kept_demos, output.parent, header=(
        f"Validated by `partgrasp validate-demos {demos_path} --trials {trials} --seed {seed}`: "
        f"{len(kept)} of {len(demos.grasps)} grasps kept.")))
    return {"grasps": len(demos.grasps), "kept": len(kept), "trials": len(records),
            "trials_per_grasp": trials, "rejected": dict(sorted(reasons.items())),
            "output": str(output), "results": str(results),
            "per_object": _per_object(demos, kept)}


def _per_object(demos, kept) -> dict:
    out = {}
    for gi, g in enumerate(demos.grasps):
        o = out.setdefault(g.object, [0, 0])
        o[0] += gi in kept
        o[1] += 1
    return {k: f"{a}/{b}" for k, (a, b) in out.items()}


def format_report(report: dict) -> str:
    lines = [f"kept {report['kept']} of {report['grasps']} grasps "
             f"({report['trials_per_grasp']} trial(s) each, {report['trials']} trials)"]
    if report["rejected"]:
        lines.append("rejected by reason: " + ", ".join(f"{k} {v}"
                                                        for k, v in report["rejected"].items()))
    lines.append(f"kept demonstrations: {report['output']}")
    lines.append(f"trial records: {report['results']}")
    return "\n".join(lines)


__all__ = ["validate_demos", "format_report", "noisy_grasp", "GraspNoise"]
