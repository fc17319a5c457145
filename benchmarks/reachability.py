#!/usr/bin/env python3
"""Reachability: what the arm's collision-free IK stage adds to a plan.

The planner plans with the default dictionary on single-view clouds (surface samples
that face the default camera at (0.45, 0, 0.45) m, 1 mm noise, seed 0) of a few novel
objects at the table's centre and at the reach set's places (``examples/reach``), asked
for ``--candidates`` filtered grasps (``max_candidates``, default 20), with the
reachability stage of our arm (``systems.arm.reachability_for`` of ``SceneConfig(robot=
"arm")``). Rows:

- ``keep = 1`` (the default): the stage stops at the first reachable grasp;
- ``keep = N``: it checks every one of the N filtered grasps (N = 1, 5, 10, 20): how it
  grows with the candidate count.

Each plan is repeated ``--repeats`` times (after one warm-up plan that builds the arm's
plant) and the stage's own time is read from ``status.stages`` (its ``StageRecord``).
``per_candidate`` rows time ``ArmKinematics.reach`` (grasp, pre-grasp, lift) on each
filtered grasp alone, reachable or not.

    python benchmarks/reachability.py [--json PATH] [--repeats N] [--candidates N]

Prints a table; with --json writes {"benchmark": "reachability", "rows": [...]}: per row
``object``, ``place``, ``keep``, ``n_candidates`` (filtered grasps the stage got),
``n_kept``, ``median_ms``, ``p95_ms`` (the stage's time per plan) and ``median_plan_ms``
(the whole plan's); the ``per_candidate`` row has ``median_ms`` per reachable and per
unreachable grasp and their counts.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from partgrasp_drake._io import write_json_atomic  # noqa: E402

CAMERA = np.array([0.45, 0.0, 0.45])
#: (object, x, y, yaw_deg): at the centre, and where the reach set puts them.
CASES = [("wine_bottle", 0.0, 0.0, 0.0), ("table_lamp", 0.0, 0.0, 0.0),
         ("saucepan", 0.0, 0.0, 90.0), ("thermos", 0.0, 0.16, 0.0),
         ("pepper_grinder", 0.0, -0.20, 0.0)]


def cloud_of(name: str, x: float, y: float, yaw_deg: float, seed: int = 0) -> np.ndarray:
    """Surface samples of a novel object that face the camera, resting at (x, y, yaw)."""
    from partgrasp_drake.systems.scene import object_rest_pose
    from partgrasp_drake.world.objects import load_object
    from partgrasp_drake.world.transforms import rotate_vectors, transform_points

    m = load_object(f"package://partgrasp_drake/objects/novel/{name}.sdf")
    X_WO = object_rest_pose(m, x, y, yaw_deg)
    p, n = m.sample_surface(0.003, seed=seed)
    p_W, n_W = transform_points(X_WO, p), rotate_vectors(X_WO, n)
    seen = np.einsum("ij,ij->i", n_W, CAMERA - p_W) > 0
    rng = np.random.default_rng(seed)
    return p_W[seen] + rng.normal(scale=0.001, size=(int(seen.sum()), 3))


def stage_ms(status) -> float:
    return next(r.ms for r in status.stages if r.name == "reachability")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--candidates", type=int, default=20)
    ap.add_argument("--json", metavar="PATH")
    args = ap.parse_args()

    from partgrasp_drake.learn.dictionary import PartDictionary
    from partgrasp_drake.plan.pipeline import GraspPlanner
    from partgrasp_drake.reach.stage import Reachability
    from partgrasp_drake.systems.arm import arm_kinematics_for, reachability_for
    from partgrasp_drake.systems.planner import planner_config_for
    from partgrasp_drake.systems.scene_config import SceneConfig

    scene = SceneConfig(robot="arm")
    dictionary = PartDictionary.default()
    kin = arm_kinematics_for(scene)
    base = planner_config_for(scene, "part", max_candidates=args.candidates)
    # The plans without the stage: the filtered grasps it is given.
    free = replace(base, reachability=None)
    rows, reach_ms, miss_ms = [], [], []
    clouds = {case: cloud_of(*case) for case in CASES}
    plain = GraspPlanner(dictionary, free)
    for case, cloud in clouds.items():
        cands, _ = plain.plan(cloud, None)
        for k in cands:
            t = time.perf_counter()
            r = kin.reach(k.X_WG, base.motion.pregrasp_distance, base.motion.lift_height)
            (reach_ms if r is not None else miss_ms).append((time.perf_counter() - t) * 1e3)
    rows.append({"object": "all", "place": "-", "keep": None, "per_candidate": True,
                 "n_reachable": len(reach_ms), "n_unreachable": len(miss_ms),
                 "median_ms_reachable": float(np.median(reach_ms)) if reach_ms else None,
                 "median_ms_unreachable": float(np.median(miss_ms)) if miss_ms else None})
    keeps = sorted({1, 5, 10, args.candidates})
    for keep in keeps:
        rc0 = reachability_for(scene)
        rc = replace(rc0, keep=keep, max_checks=max(keep, rc0.max_checks))
        config = replace(base, reachability=rc)
        # The stage shares one prepared arm across the rows (as a planner would).
        planner = GraspPlanner(dictionary, config,
                               stages=_with_stage(config, Reachability(rc, kinematics=kin)))
        for (name, x, y, yaw), cloud in clouds.items():
            planner.plan(cloud, None)  # warm-up
            times, totals, n_in, n_out = [], [], 0, 0
            for _ in range(args.repeats):
                _, status = planner.plan(cloud, None)
                times.append(stage_ms(status))
                totals.append(status.planning_ms)
                rec = next(r for r in status.stages if r.name == "reachability")
                n_in, n_out = rec.n_in, rec.n_out
            rows.append({"object": name, "place": [x, y, yaw], "keep": keep,
                         "n_candidates": n_in, "n_kept": n_out,
                         "median_ms": float(np.median(times)),
                         "p95_ms": float(np.percentile(times, 95)),
                         "median_plan_ms": float(np.median(totals))})
    print(f"{'object':16s} {'place':>18s} {'keep':>4s} {'n_in':>4s} {'kept':>4s} "
          f"{'median ms':>9s} {'p95 ms':>7s} {'plan ms':>7s}")
    for r in rows[1:]:
        print(f"{r['object']:16s} {str(r['place']):>18s} {r['keep']:4d} {r['n_candidates']:4d} "
              f"{r['n_kept']:4d} {r['median_ms']:9.1f} {r['p95_ms']:7.1f} "
              f"{r['median_plan_ms']:7.0f}")
    pc = rows[0]
    print(f"per candidate: reachable {pc['n_reachable']} at {pc['median_ms_reachable']} ms "
          f"median, unreachable {pc['n_unreachable']} at {pc['median_ms_unreachable']} ms")
    default = [r["median_ms"] for r in rows[1:] if r["keep"] == 1]
    print(f"keep 1 (the default), {args.candidates} candidates: median over objects "
          f"{np.median(default):.1f} ms per plan")
    if args.json:
        write_json_atomic(args.json, {"benchmark": "reachability", "rows": rows,
                                      "candidates": args.candidates,
                                      "repeats": args.repeats,
                                      "median_ms_default": float(np.median(default))})
        print(f"wrote {args.json}")
    return 0


def _with_stage(config, stage) -> list:
    """``stages_for(config)`` with ``stage`` in place of its reachability stage."""
    from partgrasp_drake.plan.pipeline import stages_for

    return [stage if s.name == "reachability" else s for s in stages_for(config)]


if __name__ == "__main__":
    sys.exit(main())
