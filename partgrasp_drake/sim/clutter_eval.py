"""``partgrasp evaluate-clutter``: many seeded cluttered scenes, one JSON line per attempt.

A scene is the unit of work: it is drawn (``clutter_scenes.draw_scene``),
cleared (``clutter.clear_table``) and its attempts written together, the last
one carrying the scene's totals (``scene_end``: why it ended, objects placed
and removed, redraws). Records name the run's parameters (``results.ResultsFile``):
``resume`` skips the scenes already complete (a scene cut short by a kill is run
again; its stale lines are ignored) and refuses a file of another run. The
number of scenes is not a parameter of the run: resuming with a larger
``--scenes`` extends it.

The summary: ``grasp_success_rate`` (successful attempts / attempts: grasps executed; a
snapshot on which the planner found none ends its scene and is counted as ``no_grasp``) and
``declutter_rate`` (objects removed / objects placed), each with a 95 %
Wilson interval (``..._wilson_95``), ``attempts``, ``scenes``, ``objects``,
``planning_ms_median``, failure counts and redraws.
"""

from __future__ import annotations

import logging
from dataclasses import asdict

import numpy as np

from .._io import write_json_atomic
from .._progress import progress
from ..errors import ConfigError
from ..world.object_sets import load_objects_file
from .evaluate import config_digests
from .results import ResultsFile, file_sha256, models_sha256
from .runner import process_cache, run_tasks
from .stats import wilson_interval

log = logging.getLogger(__name__)

#: The planner preset of the clutter protocol (``PlannerConfig.clutter``).
PRESET = "clutter"


def run_scene(objects, layout: str, k: int, seed: int, scene: int, planner, protocol,
              meshcat=None, before_attempt=None) -> tuple[list[dict], object]:
    """Draws and clears scene ``scene``; returns its attempt records and the world
    (``before_attempt(world)`` is called before each attempt)."""
    from .clutter import ClutterWorld, clear_table
    from .clutter_scenes import draw_scene

    drawn, settler = draw_scene(objects, layout, k, seed, scene)
    world = ClutterWorld(drawn, planner, protocol, meshcat=meshcat)
    rows = clear_table(drawn, settler, world, seed, scene, before_attempt=before_attempt)
    last = rows[-1]
    removed = sum(1 for r in rows if r["success"])
    if last["failure_reason"] == "no_grasp":
        end = "no_grasp"
    elif removed + len(last["fell_off"]) == k:
        end = "clear"
    elif len(rows) >= 2 and not rows[-1]["success"] and not rows[-2]["success"]:
        end = "two_failures"
    else:
        end = "attempt_limit"
    last.update(scene_end=end, objects_placed=k, objects_removed=removed,
                scene_objects=[o.name for o in drawn.objects], redraws=drawn.redraws,
                redraw_reasons=drawn.notes, scene_seed=drawn.seed)
    for r in rows:
        r["layout"] = layout
    return rows, world


def _run_task(task) -> list[dict]:
    objects, layout, k, seed, scene, method, dictionary_path, protocol = task

    def make():
        from .evaluate import make_planner
        return make_planner(dictionary_path, method, protocol.blind, preset=PRESET)

    planner = process_cache(("clutter", dictionary_path, method, protocol.blind), make)
    return run_scene(objects, layout, k, seed, scene, planner, protocol)[0]


def complete_scenes(records) -> dict[int, list[dict]]:
    """The complete scenes of a results file's records: scene -> its attempts. A scene's
    block starts at attempt 0 and ends at the record with ``scene_end``; a block cut
    short (a killed run) is ignored, and a re-run replaces it."""
    open_blocks, done = {}, {}
    for r in records:
        s = r.get("scene")
        if r.get("attempt") == 0:
            open_blocks[s] = []
        if s in open_blocks:
            open_blocks[s].append(r)
            if r.get("scene_end"):
                done[s] = open_blocks.pop(s)
    return done


def summarize_clutter(scenes: dict[int, list[dict]], planner: str, layout: str) -> dict:
    every = [r for s in sorted(scenes) for r in scenes[s]]
    # A snapshot on which the planner found no grasp ends the scene but executes nothing:
    # it is not a grasp attempt (VGN's count); its line is kept, and counted apart.
    rows = [r for r in every if r["failure_reason"] != "no_grasp"]
    ends = [scenes[s][-1] for s in sorted(scenes)]
    n, k = len(rows), sum(1 for r in rows if r["success"])
    placed = sum(e["objects_placed"] for e in ends)
    removed = sum(e["objects_removed"] for e in ends)
    ms = [r["planning_ms"] for r in every if r.get("planning_ms") is not None]
    failures = {}
    for r in rows:  # executed grasps only
        if not r["success"]:
            failures[r["failure_reason"]] = failures.get(r["failure_reason"], 0) + 1
    scene_ends = {}
    for e in ends:
        scene_ends[e["scene_end"]] = scene_ends.get(e["scene_end"], 0) + 1
    return {
        "planner": planner, "layout": layout,
        "grasp_success_rate": k / n if n else 0.0,
        "grasp_success_rate_wilson_95": list(wilson_interval(k, n)),
        "declutter_rate": removed / placed if placed else 0.0,
        "declutter_rate_wilson_95": list(wilson_interval(removed, placed)),
        "attempts": n, "successes": k, "scenes": len(ends), "objects": placed,
        "no_grasp": len(every) - n,
        "objects_removed": removed,
        "fell_off": sum(len(e.get("fell_off", [])) for e in ends),
        "planning_ms_median": float(np.median(ms)) if ms else None,
        "failures": failures, "scene_ends": scene_ends,
        "redraws": sum(e.get("redraws", 0) for e in ends),
        "redraws_unsettled": sum(1 for e in ends for why in e.get("redraw_reasons", [])
                                 if "settle" in why or "table" in why),
    }


def format_clutter_summary(s: dict) -> str:
    lo, hi = s["grasp_success_rate_wilson_95"]
    dlo, dhi = s["declutter_rate_wilson_95"]
    ms = "-" if s["planning_ms_median"] is None else f"{s['planning_ms_median']:.0f}"
    return "\n".join([
        f"planner: {s['planner']}  layout: {s['layout']}  scenes: {s['scenes']}",
        f"grasp success  {s['successes']}/{s['attempts']} = {100 * s['grasp_success_rate']:.1f} %"
        f"  [{100 * lo:.1f}, {100 * hi:.1f}]",
        f"declutter      {s['objects_removed']}/{s['objects']} = "
        f"{100 * s['declutter_rate']:.1f} %  [{100 * dlo:.1f}, {100 * dhi:.1f}]",
        f"planning ms (median) {ms}; no grasp found {s['no_grasp']} times; redraws "
        f"{s['redraws']}; failures {s['failures']}"])


def evaluate_clutter(objects_path, layout: str, scenes: int, objects_per_scene: int,
                     seed: int = 0, planner: str = "part", dictionary_path=None, output=None,
                     summary_json=None, resume: bool = False, workers: int = 1, protocol=None,
                     show_progress: bool = True) -> dict:
    """Runs the clutter evaluation; returns the summary (see the module doc)."""
    from ..learn.dictionary import DEFAULT_DICTIONARY, PartDictionary
    from ..plan.generators import LEARNED, METHODS
    from .clutter_scenes import LAYOUTS, check_objects
    from .evaluate import Protocol

    protocol = protocol or Protocol(camera="random", pad_friction=0.5)
    if layout not in LAYOUTS:
        raise ConfigError(f"--layout: expected one of {list(LAYOUTS)}, got {layout!r}")
    if planner not in METHODS:
        raise ConfigError(f"--method: expected one of {list(METHODS)}, got {planner!r}")
    for flag, v in (("--scenes", scenes), ("--objects-per-scene", objects_per_scene),
                    ("--workers", workers)):
        if v < 1:
            raise ConfigError(f"{flag}: expected >= 1, got {v}")
    protocol.validate()
    objects = load_objects_file(objects_path)
    if objects_per_scene > len(objects):
        raise ConfigError(f"--objects-per-scene: {objects_path} has only {len(objects)} "
                          f"objects, asked for {objects_per_scene} per scene")
    run = {"command": "evaluate-clutter", "seed": seed, "layout": layout, "planner": planner,
           "objects_per_scene": objects_per_scene, "objects_sha256": file_sha256(objects_path),
           # Any object of the file may be drawn into a scene: all their models count.
           "models_sha256": models_sha256(objects),
           "protocol": asdict(protocol), "preset": PRESET,
           **config_digests(planner, preset=PRESET)}
    if planner in LEARNED:
        dictionary_path = dictionary_path or DEFAULT_DICTIONARY
        PartDictionary.load(dictionary_path)  # fail now, with a clear message
        run["dictionary_sha256"] = file_sha256(dictionary_path)
    dictionary_path = str(dictionary_path) if dictionary_path else None
    # Before any scene: an object no draw can place, or one Drake cannot simulate.
    check_objects(objects, layout, str(objects_path))
    sink = ResultsFile(output, run, resume) if output else None
    done = complete_scenes(sink.records) if sink else {}
    done = {s: r for s, r in done.items() if s < scenes}
    todo = [(objects, layout, objects_per_scene, seed, s, planner, dictionary_path, protocol)
            for s in range(scenes) if s not in done]
    if done:
        log.info("resuming: %d scenes already done, %d to run", len(done), len(todo))
    try:
        with progress(scenes, f"clutter {layout} {planner}", initial=len(done),
                      enabled=show_progress) as bar:
            for _, rows in run_tasks(_run_task, todo, workers):
                if sink is not None:
                    for r in rows:
                        sink.append(r)
                done[rows[0]["scene"]] = rows
                bar.update(note=f"scene {rows[0]['scene']}: "
                                f"{rows[-1]['objects_removed']}/{rows[-1]['objects_placed']}")
    finally:
        if sink is not None:
            sink.close()
    summary = summarize_clutter(done, planner, layout)
    summary["protocol"] = run["protocol"]
    if summary_json:
        write_json_atomic(summary_json, summary)
    return summary
