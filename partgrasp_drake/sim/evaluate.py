"""Evaluation on novel objects: many seeded trials, one JSON line each, and a summary.

Each trial places the object at its rest orientation on the table (lowest
collision point on the table top), x and y uniform within ±4 cm of the
workspace centre and yaw uniform, all drawn from a seed that depends only on
the evaluation seed, the object's name and the trial number. One depth
snapshot from the scene's default camera (``SceneConfig().cameras``: 640x480,
45° field of view, at (0.45, 0, 0.45) m looking at (0, 0, 0.05) m) is planned
on, and the best grasp executed.

Results go to a JSON-lines file as trials finish (one complete line per
trial, flushed), so an interrupted evaluation loses nothing and ``resume``
skips the trials already there.
"""

from __future__ import annotations

import json
import logging
import math
import os
import time
import zlib
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path

import numpy as np

from .._io import load_yaml, write_json_atomic
from ..errors import ConfigError
from ..models import resolve_uri

log = logging.getLogger(__name__)

PLACEMENT_RANGE = 0.04  # metres either side of the workspace centre


from ..object_sets import EvalObject, load_objects_file  # noqa: E402 (moved there)


def trial_seed(seed: int, object_name: str, trial: int) -> int:
    """The seed of one trial: a function of the evaluation seed, the object and the trial."""
    return zlib.crc32(f"{int(seed)}/{object_name}/{int(trial)}".encode())


def trial_placement(seed: int) -> tuple[float, float, float]:
    """x, y (metres, within ±4 cm) and yaw (degrees, in [0, 360)) of a trial."""
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(-PLACEMENT_RANGE, PLACEMENT_RANGE, size=2)
    return float(x), float(y), float(rng.uniform(0.0, 360.0))


# --- one trial, in a worker ------------------------------------------------------------------------

_WORKER = {}


def _init_worker(dictionary_path, method, log_level):
    logging.basicConfig(level=log_level)
    _WORKER.clear()
    _WORKER["planner"] = make_planner(dictionary_path, method)


def make_planner(dictionary_path, method: str):
    """The planner system for evaluation trials, configured for the evaluation's scene."""
    from ..generators import LEARNED
    from ..systems.planner import PartGraspPlanner, planner_config_for
    from ..systems.scene_config import SceneConfig

    config = planner_config_for(SceneConfig(), method)
    return PartGraspPlanner(dictionary_path if method in LEARNED else None, config)


def run_one(obj: EvalObject, trial: int, seed: int, method: str, planner=None,
            record: str | None = None) -> dict:
    """Runs one trial and returns its JSON record."""
    from ..systems.scene import SceneConfig
    from .trial import run_trial

    planner = planner or _WORKER["planner"]
    s = trial_seed(seed, obj.name, trial)
    x, y, yaw = trial_placement(s)
    config = SceneConfig()
    config.object.model = obj.model
    config.object.x, config.object.y, config.object.yaw_deg = x, y, yaw
    config.object.rest_rpy_deg = obj.rest_rpy_deg
    result = run_trial(config, grasp_source=planner.clone(), record=record)
    # What the planner decided, as its status and grasp_candidates ports said.
    plan = result.plan or {}
    status, best = plan, plan.get("best")
    return {
        "object": obj.name, "group": obj.group, "trial": trial, "seed": s, "planner": method,
        "X_WO": result.X_WO,
        "X_WG": best["X_WG"] if best else None,
        "grasp_width": best["width"] if best else None,
        "prototype": best["prototype"] if best else None,
        "score": best["score"] if best else None,
        "planning_ms": status.get("planning_ms"),
        "plan_status": status.get("code"),
        "plan_message": status.get("message"),
        "rejections": status.get("rejections", {}),
        "success": bool(result.success), "failure_reason": result.failure_reason,
        "lift_height": result.lift_height, "slip_distance": result.slip_distance,
        "sim_wall_s": result.wall_time,
    }


def _run_task(args):
    obj, trial, seed, method = args
    return run_one(obj, trial, seed, method)


# --- results file and summary ---------------------------------------------------------------------

def read_results(path) -> list[dict]:
    """The complete JSON lines of a results file (a torn last line is dropped)."""
    path = Path(path)
    if not path.exists():
        return []
    out = []
    with open(path, "rb") as f:
        data = f.read()
    lines = data.split(b"\n")
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        try:
            out.append(json.loads(line))
        except json.JSONDecodeError:
            if i == len(lines) - 1:  # an interrupted write: the trial is simply re-run
                log.warning("%s: dropping an incomplete last line", path)
                continue
            raise ConfigError(f"{path}:{i + 1}: not a JSON line; is this a results file?")
    return out


def _repair_tail(path: Path) -> None:
    """Truncates a torn last line so that appended lines start on a fresh line."""
    if not path.exists() or path.stat().st_size == 0:
        return
    with open(path, "rb+") as f:
        data = f.read()
        if data.endswith(b"\n"):
            return
        f.truncate(data.rfind(b"\n") + 1)


def wilson_interval(successes: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """95 % Wilson score interval of a success rate."""
    if n == 0:
        return (0.0, 1.0)
    p = successes / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (max(0.0, centre - half), min(1.0, centre + half))


def _stats(rows) -> dict:
    n = len(rows)
    k = sum(1 for r in rows if r["success"])
    ms = [r["planning_ms"] for r in rows if r.get("planning_ms") is not None]
    lo, hi = wilson_interval(k, n)
    reasons = {}
    for r in rows:
        if not r["success"]:
            reasons[r["failure_reason"]] = reasons.get(r["failure_reason"], 0) + 1
    return {"trials": n, "successes": k, "success_rate": k / n if n else 0.0,
            "wilson_95": [lo, hi],
            "planning_ms_median": float(np.median(ms)) if ms else None,
            "planning_ms_mean": float(np.mean(ms)) if ms else None,
            "failures": reasons}


def summarize(rows, planner: str | None = None) -> dict:
    """Overall, per-object and per-group statistics of result rows."""
    summary = {"planner": planner, **_stats(rows)}
    summary["per_object"] = {name: _stats([r for r in rows if r["object"] == name])
                             for name in dict.fromkeys(r["object"] for r in rows)}
    groups = [g for g in dict.fromkeys(r.get("group", "") for r in rows) if g]
    summary["per_group"] = {g: _stats([r for r in rows if r.get("group") == g]) for g in groups}
    return summary


def format_summary(summary) -> str:
    rows = [("object", "group", "success", "rate", "95% interval", "plan ms (median)")]

    def line(name, group, s):
        lo, hi = s["wilson_95"]
        ms = "-" if s["planning_ms_median"] is None else f"{s['planning_ms_median']:.0f}"
        rows.append((name, group, f"{s['successes']}/{s['trials']}",
                     f"{100 * s['success_rate']:.0f}%", f"[{100 * lo:.0f}, {100 * hi:.0f}]", ms))

    obj_group = summary.get("_object_groups", {})
    for name, s in summary["per_object"].items():
        line(name, obj_group.get(name, ""), s)
    for g, s in summary.get("per_group", {}).items():
        line(f"[{g}]", g, s)
    line("ALL", "", summary)
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    out = ["  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
    out.insert(1, "  ".join("-" * w for w in widths))
    if summary.get("planner"):
        out.insert(0, f"planner: {summary['planner']}")
    return "\n".join(out)


def evaluate(dictionary_path, objects_path, trials_per_object: int = 10, seed: int = 0,
             planner: str = "part", output=None, summary_json=None, resume: bool = False,
             workers: int = 1, progress=None) -> dict:
    """Runs the evaluation; returns the summary (see ``summarize``)."""
    from ..generators import LEARNED, METHODS

    if planner not in METHODS:
        raise ConfigError(f"--planner: expected one of {list(METHODS)}, got {planner!r}")
    if trials_per_object < 1:
        raise ConfigError(f"--trials-per-object: expected >= 1, got {trials_per_object}")
    if workers < 1:
        raise ConfigError(f"--workers: expected >= 1, got {workers}")
    objects = load_objects_file(objects_path)
    if planner in LEARNED:
        from ..dictionary import PartDictionary
        PartDictionary.load(dictionary_path)  # fail now, with a clear message, if unreadable
    output = Path(output) if output else None
    done = {}
    if output is not None:
        if output.exists() and not resume:
            raise ConfigError(f"{output}: results file exists; pass --resume to continue it "
                              "or choose another --output")
        for r in read_results(output):
            if r.get("planner") == planner:
                done[(r["object"], r["trial"])] = r
        _repair_tail(output)
    tasks = [(o, t, seed, planner) for o in objects for t in range(trials_per_object)
             if (o.name, t) not in done]
    rows = [done[(o.name, t)] for o in objects for t in range(trials_per_object)
            if (o.name, t) in done]
    if done:
        log.info("resuming: %d trials already done, %d to run", len(rows), len(tasks))
    t0 = time.perf_counter()
    total = len(rows) + len(tasks)
    sink = open(output, "a", encoding="utf-8") if output is not None else None
    try:
        def record(row):
            rows.append(row)
            if sink is not None:  # one complete line per trial, on disk before the next
                sink.write(json.dumps(row) + "\n")
                sink.flush()
                os.fsync(sink.fileno())
            if progress is not None:
                progress(len(rows), total, row, time.perf_counter() - t0)

        if workers == 1 or len(tasks) <= 1:
            _init_worker(dictionary_path, planner, logging.getLogger().level)
            for task in tasks:
                record(_run_task(task))
        else:
            with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn"),
                                     initializer=_init_worker,
                                     initargs=(str(dictionary_path), planner,
                                               logging.getLogger().level)) as pool:
                for row in pool.map(_run_task, tasks, chunksize=1):
                    record(row)
    finally:
        if sink is not None:
            sink.close()
    order = {(o.name, t): i for i, (o, t) in enumerate(
        (o, t) for o in objects for t in range(trials_per_object))}
    rows.sort(key=lambda r: order.get((r["object"], r["trial"]), 0))
    summary = summarize(rows, planner)
    summary["_object_groups"] = {o.name: o.group for o in objects}
    if summary_json:
        write_json_atomic(summary_json, {k: v for k, v in summary.items()
                                         if not k.startswith("_")})
    return summary
