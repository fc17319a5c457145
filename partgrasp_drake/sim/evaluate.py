"""Evaluation on novel objects: many seeded trials, one JSON line each, and a summary.

Each trial places the object at its rest orientation on the table (lowest
collision point on the table top), x and y uniform within ±4 cm of the
workspace centre and yaw uniform, all drawn from a seed that depends only on
the evaluation seed, the object's name and the trial number. One depth
snapshot is planned on and the best grasp executed. The protocol
(``Protocol``) says from where the snapshot is taken and what the planner is
told:

- ``camera="fixed"``: the scene's default camera (640x480, 45° field of view,
  at (0.45, 0, 0.45) m looking at (0, 0, 0.05) m);
- ``camera="random"``: per trial, azimuth uniform over 360°, elevation
  30–55°, distance 0.5–0.8 m, aimed at the object frame's origin with ±2 cm
  jitter (same seed, same camera);
- ``blind``: the planner gets neither the camera's pose (port) nor its
  position (config);
- ``pad_friction``: the friction of the gripper's fingers and pads;
- ``object_friction``: the object's, in place of its model's (the planner is not told);
- ``depth_noise`` / ``dropout``: Gaussian depth noise (metres) and the fraction
  of pixels without a return, seeded per trial;
- ``robot``: what carries the gripper (``SceneConfig.robot``): ``gantry`` (default) or
  ``arm`` (the planner then keeps only grasps the arm can reach: ``reach.stage``).

Results go to a JSON-lines file as trials finish (``results.ResultsFile``:
each record names the run's parameters, so ``resume`` continues only the same
run and refuses another).
"""

from __future__ import annotations

import logging
import math
import zlib
from dataclasses import asdict, dataclass

import numpy as np

from .._io import check_output_path, write_json_atomic
from .._progress import progress
from ..errors import ConfigError
from ..world.object_sets import EvalObject, load_objects_file
from .judge import TrialCriteria
from .results import (ResultsFile, check_distinct, check_results_path, config_sha256,
                      file_sha256, models_sha256)
from .runner import process_cache, run_tasks
from .stats import format_summary, summarize, wilson_interval  # noqa: F401 (re-exported)

log = logging.getLogger(__name__)

PLACEMENT_RANGE = 0.04  # metres either side of the workspace centre
CAMERAS = ("fixed", "random")
ROBOTS = ("gantry", "arm")


@dataclass(frozen=True)
class Protocol:
    """What a trial's camera is and what the planner is told (see the module doc)."""

    camera: str = "fixed"
    blind: bool = False
    pad_friction: float | None = None
    depth_noise: float = 0.0
    dropout: float = 0.0
    #: Random camera: elevation (degrees) and distance (metres) ranges, aim jitter (metres).
    elevation_deg: tuple[float, float] = (30.0, 55.0)
    distance: tuple[float, float] = (0.5, 0.8)
    aim_jitter: float = 0.02
    robot: str = "gantry"
    object_friction: float | None = None

    def validate(self) -> None:
        if self.robot not in ROBOTS:
            raise ConfigError(f"--robot: expected one of {list(ROBOTS)}, got {self.robot!r}")
        if self.camera not in CAMERAS:
            raise ConfigError(f"--camera: expected one of {list(CAMERAS)}, got {self.camera!r}")
        if self.pad_friction is not None and not (math.isfinite(self.pad_friction)
                                                  and self.pad_friction > 0):
            raise ConfigError(f"--pad-friction: expected a positive number, "
                              f"got {self.pad_friction}")
        if self.object_friction is not None and not (math.isfinite(self.object_friction)
                                                     and self.object_friction > 0):
            raise ConfigError(f"--object-friction: expected a positive number, "
                              f"got {self.object_friction}")
        if not (math.isfinite(self.depth_noise) and 0 <= self.depth_noise <= 0.05):
            raise ConfigError(f"--depth-noise: expected metres in [0, 0.05], "
                              f"got {self.depth_noise}")
        if not (math.isfinite(self.dropout) and 0 <= self.dropout < 1):
            raise ConfigError(f"--dropout: expected a fraction in [0, 1), got {self.dropout}")


def trial_seed(seed: int, object_name: str, trial: int) -> int:
    """The seed of one trial: a function of the evaluation seed, the object and the trial."""
    return zlib.crc32(f"{int(seed)}/{object_name}/{int(trial)}".encode())


def trial_placement(seed: int) -> tuple[float, float, float]:
    """x, y (metres, within ±4 cm) and yaw (degrees, in [0, 360)) of a trial."""
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(-PLACEMENT_RANGE, PLACEMENT_RANGE, size=2)
    return float(x), float(y), float(rng.uniform(0.0, 360.0))


def random_camera(seed: int, target, protocol: Protocol = Protocol()):
    """``(eye, aim)`` of the random camera of a trial, looking at ``target`` (seeded)."""
    rng = np.random.default_rng([seed, 1])  # a stream of its own: placements stay as they were
    az = rng.uniform(0.0, 2 * np.pi)
    el = np.radians(rng.uniform(*protocol.elevation_deg))
    r = rng.uniform(*protocol.distance)
    aim = np.asarray(target, float) + rng.uniform(-protocol.aim_jitter, protocol.aim_jitter, 3)
    eye = aim + r * np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    return eye, aim


def apply_options(config, options: dict | None, where: str = "planner"):
    """Sets nested dataclass fields of ``config`` from a mapping (e.g. ``{"matching":
    {"dissimilarity": "fpfh"}}``); an unknown field is a ``ConfigError`` naming it."""
    from dataclasses import fields, is_dataclass

    for key, value in (options or {}).items():
        names = {f.name for f in fields(config)}
        if key not in names:
            raise ConfigError(f"{where}.{key}: no such field (expected one of {sorted(names)})")
        current = getattr(config, key)
        if is_dataclass(current) and isinstance(value, dict):
            apply_options(current, value, f"{where}.{key}")
        else:
            setattr(config, key, value)
    return config


def config_digests(method: str, options=None, preset: str = "default",
                   robot: str = "gantry") -> dict:
    """Hashes of the planner's effective configuration (its defaults, the evaluation
    scene's facts, ``options``) and of the simulated scene's defaults, for ``run``: a
    results file is resumed only by a run whose defaults are the same. With the gantry
    the scene's ``robot`` and ``arm`` and the planner's ``reachability`` (None) are left
    out: the digests of runs made before the arm existed stay what they were. Raises
    ``ConfigError`` for an option the effective config does not take."""
    from ..systems.planner import planner_config_for
    from ..systems.scene_config import SceneConfig

    scene = SceneConfig(robot=robot)
    planner = apply_options(planner_config_for(scene, method, preset), options)
    planner.validate()  # a bad option is a ConfigError naming it
    if robot == "gantry":
        return {"planner_config_sha256": _digest(planner, ("reachability",)),
                "scene_config_sha256": _digest(scene, ("robot", "arm"), _unset_friction)}
    return {"planner_config_sha256": config_sha256(planner),
            "scene_config_sha256": _digest(scene, (), _unset_friction)}


def _unset_friction(d: dict) -> None:
    """Drops the objects' ``friction`` from a scene's fields when it is None (the model's):
    the digests of runs made before the field existed stay what they were."""
    for o in [d["object"], *(d.get("objects") or [])]:
        if "friction" in o and o["friction"] is None:
            del o["friction"]


def _digest(config, leave_out, edit=None) -> str:
    """``config_sha256`` of ``config`` without the fields ``leave_out``, its fields (a
    mapping) changed in place by ``edit`` first when given."""
    import hashlib
    import json

    d = {k: v for k, v in asdict(config).items() if k not in leave_out}
    if edit is not None:
        edit(d)
    return hashlib.sha256(json.dumps(d, sort_keys=True, default=repr).encode()).hexdigest()


def make_planner(dictionary_path, method: str, blind: bool = False, options=None,
                 preset: str = "default", ranker_path=None, robot: str = "gantry",
                 pad_friction: float | None = None):
    """The planner system for evaluation trials, configured for the evaluation's scene
    from ``preset`` (blind: told no camera position; ``options``: see ``apply_options``;
    ``ranker_path``: a ``GraspRanker`` file whose predicted success orders the grasps;
    ``robot``: the scene's, ``arm`` turning the reachability stage on; ``pad_friction``:
    the scene's, as ``SceneConfig.pad_friction``: a fact about the gripper the ranker reads)."""
    from ..plan.generators import LEARNED
    from ..systems.planner import PartGraspPlanner, planner_config_for
    from ..systems.scene_config import SceneConfig

    config = apply_options(planner_config_for(SceneConfig(robot=robot, pad_friction=pad_friction),
                                              method, preset), options)
    if blind:
        config.view_points = ()
    if ranker_path is None:
        return PartGraspPlanner(dictionary_path if method in LEARNED else None, config)
    from ..learn.dictionary import PartDictionary
    from ..plan.pipeline import GraspPlanner, stages_for
    from ..plan.ranker import GraspRanker

    d = PartDictionary.load(dictionary_path) if method in LEARNED and dictionary_path else None
    stages = stages_for(config, ranker=GraspRanker.load(ranker_path))
    return PartGraspPlanner(_planner=GraspPlanner(d, config, stages=stages))


def trial_scene(obj: EvalObject, s: int, protocol: Protocol):
    """The ``SceneConfig`` of trial seed ``s``: placement, camera, frictions."""
    from ..world.objects import load_object
    from ..systems.scene import object_rest_pose
    from ..systems.perception import DepthNoiseConfig
    from ..systems.scene_config import SceneConfig, look_at_camera_config

    x, y, yaw = trial_placement(s)
    if obj.place is not None:  # around the object's own place, its yaw within ±15°
        x, y, yaw = obj.place[0] + x, obj.place[1] + y, obj.place[2] + (yaw - 180.0) / 12.0
    config = SceneConfig(robot=protocol.robot)
    config.object.model = obj.model
    config.object.x, config.object.y, config.object.yaw_deg = x, y, yaw
    config.object.rest_rpy_deg = list(obj.rest_rpy_deg)
    config.pad_friction = protocol.pad_friction
    config.object.friction = protocol.object_friction
    if protocol.camera == "random":
        X_WO = object_rest_pose(load_object(obj.model), x, y, yaw, obj.rest_rpy_deg,
                                config.table.top_z)
        eye, aim = random_camera(s, X_WO[:3, 3], protocol)
        config.cameras = [look_at_camera_config(eye, aim)]
    if protocol.depth_noise > 0 or protocol.dropout > 0:
        config.depth_noise = {c.name: DepthNoiseConfig(protocol.depth_noise, protocol.dropout,
                                                       seed=s) for c in config.cameras}
    return config


def run_one(obj: EvalObject, trial: int, seed: int, method: str, planner=None,
            record: str | None = None, protocol: Protocol = Protocol()) -> dict:
    """Runs one trial and returns its JSON record."""
    from ..systems.scene_config import camera_poses
    from .trial import run_trial, shared_world

    s = trial_seed(seed, obj.name, trial)
    config = trial_scene(obj, s, protocol)
    if record is not None:
        result = run_trial(config, grasp_source=planner.clone(), record=record,
                           give_camera_poses=not protocol.blind)
    else:  # the diagram is built once per object and reset per trial
        result = shared_world(config, planner, not protocol.blind).run(config)
    # What the planner decided, as its status and grasp_candidates ports said.
    plan = result.plan or {}
    best = plan.get("best")
    return {
        "object": obj.name, "group": obj.group, "trial": trial, "seed": s, "planner": method,
        "X_WO": result.X_WO,
        "camera_eye": [round(float(v), 4) for v in camera_poses(config)[0].translation()],
        "X_WG": best["X_WG"] if best else None,
        "grasp_width": best["width"] if best else None,
        "prototype": best["prototype"] if best else None,
        "score": best["score"] if best else None,
        "chosen_method": plan.get("chosen_method"),
        "predicted_success": best.get("predicted_success") if best else None,
        "planning_ms": plan.get("planning_ms"),
        "plan_status": plan.get("code"),
        "plan_message": plan.get("message"),
        "rejections": plan.get("rejections", {}),
        "stages": plan.get("stages", []),
        "n_object_points": plan.get("n_object_points"),
        "success": bool(result.success), "failure_reason": result.failure_reason,
        "message": result.message,
        "lift_height": result.lift_height, "slip_distance": result.slip_distance,
        "rank_key": best["rank_key"] if best else None,
        "lever_arm": best.get("lever_arm") if best else None,
        "lowered": best.get("lowered") if best else None,
        "centred": best.get("centred") if best else None,
        "unseen_ignored": best.get("unseen_ignored") if best else None,
        "touched_object_before_close": result.touched_object_before_close,
        "pushed_before_close": result.pushed_before_close,
        "push_distance": result.push_distance, "push_angle_deg": result.push_angle_deg,
        "object_displacement_before_close": result.object_displacement_before_close,
        "object_rotation_before_close_deg": result.object_rotation_before_close_deg,
        "first_touch": result.first_touch,
        "finger_width_after_close": result.finger_width_after_close,
        "sim_wall_s": result.wall_time,
    }


def _run_task(task) -> dict:
    """One trial in whatever process runs it; the planner is prepared once per process."""
    obj, trial, seed, method, dictionary_path, protocol, options, preset, ranker = task
    key = ("planner", dictionary_path, method, protocol.blind, repr(options), preset, ranker,
           protocol.robot, protocol.pad_friction)
    planner = process_cache(key, lambda: make_planner(dictionary_path, method, protocol.blind,
                                                      options, preset, ranker,
                                                      protocol.robot, protocol.pad_friction))
    return run_one(obj, trial, seed, method, planner, protocol=protocol)


def check_evaluation_outputs(output, summary_json, resume: bool, objects_path=None,
                             dictionary_path=None) -> None:
    """Refuses, before any work and with one line, a results file (``--output``) or a
    summary (``--summary-json``) that cannot be written (a directory, under a regular
    file, in a read-only folder; an existing results file without ``resume``) or that
    is an input (``--objects``, ``--dictionary``) or the other output."""
    check_distinct({"--output": output, "--summary-json": summary_json},
                   {"--objects": objects_path, "--dictionary": dictionary_path})
    if output:
        check_results_path(output, resume)
    if summary_json:
        check_output_path(summary_json)


def evaluate(dictionary_path, objects_path, trials_per_object: int = 10, seed: int = 0,
             planner: str = "part", output=None, summary_json=None, resume: bool = False,
             workers: int = 1, protocol: Protocol = Protocol(), scheduler: str | None = None,
             show_progress: bool = True, planner_options: dict | None = None,
             preset: str = "default", ranker_path=None) -> dict:
    """Runs the evaluation; returns the summary (see ``stats.summarize``).

    ``preset``: the planner's preset (``PlannerConfig.default``, ``clutter``, ``paper``);
    ``ranker_path``: a ``GraspRanker`` file ordering the accepted grasps (``--ranker``).
    ``planner_options`` override fields of the planner's config (``apply_options``; e.g.
    ``{"matching": {"dissimilarity": "fpfh"}}``); they are part of the run's parameters.
    """
    from ..learn.dictionary import PartDictionary
    from ..plan.generators import LEARNED, METHODS

    if planner not in METHODS:
        raise ConfigError(f"--planner: expected one of {list(METHODS)}, got {planner!r}")
    if trials_per_object < 1:
        raise ConfigError(f"--trials-per-object: expected >= 1, got {trials_per_object}")
    if workers < 1:
        raise ConfigError(f"--workers: expected >= 1, got {workers}")
    check_evaluation_outputs(output, summary_json, resume, objects_path, dictionary_path)
    protocol.validate()
    objects = load_objects_file(objects_path)
    run = {"command": "evaluate", "seed": seed, "planner": planner,
           "trials_per_object": trials_per_object, "objects_sha256": file_sha256(objects_path),
           "models_sha256": models_sha256(objects),
           # ``robot`` only when it is the arm, ``object_friction`` only when set: runs
           # made before them resume as they did.
           "protocol": {k: v for k, v in asdict(protocol).items()
                        if not (k == "robot" and v == "gantry")
                        and not (k == "object_friction" and v is None)},
           # How trials are judged: a results file is resumed only under the same verdicts.
           "criteria": asdict(TrialCriteria())}
    from ..plan.config import preset_config
    base = preset_config(preset)  # an unknown preset fails now
    if preset != "default":  # so that results files made before presets still resume
        run["preset"] = preset
    if ranker_path is not None:
        from ..plan.ranker import GraspRanker

        GraspRanker.load(ranker_path)  # fail now, with a clear message
        run["ranker_sha256"] = file_sha256(ranker_path)
        ranker_path = str(ranker_path)
    if planner_options:
        run["planner_options"] = planner_options
    if ranker_path is None and base.ranks(planner):
        # The run's ranker file is a parameter: a results file is not resumed by another.
        from ..plan.ranker import DEFAULT_RANKER, load_ranker

        load_ranker(base.ranker)  # fail now, with a clear message
        run["ranker_sha256"] = file_sha256(DEFAULT_RANKER if base.ranker == "default"
                                           else base.ranker)
    # A bad option fails here, before any trial: config_digests validates the robot's own
    # planner config with the options applied (the arm's has a reachability).
    run.update(config_digests(planner, planner_options, preset, protocol.robot))
    if planner in LEARNED:
        if dictionary_path is None:  # the shipped default
            from ..learn.dictionary import DEFAULT_DICTIONARY
            dictionary_path = DEFAULT_DICTIONARY
        PartDictionary.load(dictionary_path)  # fail now, with a clear message, if unreadable
        run["dictionary_sha256"] = file_sha256(dictionary_path)
    dictionary_path = str(dictionary_path) if dictionary_path else None
    keys = [(o, t) for o in objects for t in range(trials_per_object)]
    sink = ResultsFile(output, run, resume) if output else None
    done = {(r["object"], r["trial"]): r for r in (sink.records if sink else [])}
    todo = [(o, t, seed, planner, dictionary_path, protocol, planner_options, preset,
             ranker_path) for o, t in keys
            if (o.name, t) not in done]
    if done:
        log.info("resuming: %d trials already done, %d to run", len(done), len(todo))
    rows = list(done.values())
    try:
        with progress(len(keys), f"evaluate {planner}", initial=len(rows),
                      enabled=show_progress) as bar:
            for _, row in run_tasks(_run_task, todo, workers, scheduler):
                if sink is not None:
                    sink.append(row)  # one complete line per trial, on disk before the next
                rows.append(row)
                bar.update(note=f"{row['object']} #{row['trial']} "
                                + ("ok" if row["success"] else row["failure_reason"]))
    finally:
        if sink is not None:
            sink.close()
    order = {(o.name, t): i for i, (o, t) in enumerate(keys)}
    rows.sort(key=lambda r: order.get((r["object"], r["trial"]), 0))
    summary = summarize(rows, planner)
    summary["protocol"] = run["protocol"]
    summary["_object_groups"] = {o.name: o.group for o in objects}
    if summary_json:
        write_json_atomic(summary_json, {k: v for k, v in summary.items()
                                         if not k.startswith("_")})
    return summary


__all__ = ["evaluate", "check_evaluation_outputs", "Protocol", "run_one", "trial_seed",
           "trial_placement", "random_camera",
           "make_planner", "format_summary", "summarize", "wilson_interval"]
