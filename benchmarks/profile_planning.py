#!/usr/bin/env python3
"""cProfile of planning: plans of one object's snapshot (the table lamp at 640x480 by
default) after a warm-up plan.

    python benchmarks/profile_planning.py [--model URL] [--preset default|rules|poc]
                                          [--sort cumtime|tottime] [--top N]
                                          [--resolution WIDTHxHEIGHT] [--plans N]

``--preset``: ``default`` (``PlannerConfig.default()``, the shipped dictionary and ranker:
what ``PartGraspPlanner()`` plans with), ``rules`` (``PlannerConfig.rules()``), ``poc``
(the part method alone with the proof-of-concept dictionary of 10 prototypes). Prints the
median wall time of 5 plans, the median time of each stage (``PlannerStatus.stages``), then
the top ``--top`` entries of ``--plans`` profiled plans sorted by ``--sort`` (tottime shows
where the time itself goes).
"""

import argparse
import cProfile
import pstats
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from planning_latency import snapshot  # noqa: E402

from partgrasp_drake import PartDictionaryLearner, PartGraspPlanner  # noqa: E402
from partgrasp_drake.sim.demo import poc_demos_path  # noqa: E402
from partgrasp_drake.systems.planner import PlannerConfig  # noqa: E402


def planner_for(preset: str, views) -> PartGraspPlanner:
    if preset == "poc":
        d = PartDictionaryLearner(n_clusters=10).fit(poc_demos_path()).dictionary_
        return PartGraspPlanner(d, PlannerConfig(method="part", ranker=None,
                                                 view_points=tuple(views)))
    make = PlannerConfig.default if preset == "default" else PlannerConfig.rules
    return PartGraspPlanner(None, make(view_points=tuple(views)))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--model", default="package://partgrasp_drake/objects/novel/table_lamp.sdf")
    ap.add_argument("--preset", choices=["default", "rules", "poc"], default="default")
    ap.add_argument("--sort", default="cumtime", help="a pstats sort key (default cumtime)")
    ap.add_argument("--top", type=int, default=45)
    ap.add_argument("--resolution", default="640x480", metavar="WIDTHxHEIGHT")
    ap.add_argument("--plans", type=int, default=10, help="profiled plans (default 10)")
    args = ap.parse_args(argv)
    try:
        width, height = map(int, args.resolution.split("x"))
    except ValueError:
        ap.error(f"--resolution: expected WIDTHxHEIGHT, e.g. 640x480, got {args.resolution!r}")
    cloud, views = snapshot(args.model, width, height)
    planner = planner_for(args.preset, views)
    planner.plan(cloud)
    ts, stages = [], {}
    for _ in range(5):
        t = time.perf_counter()
        _, status = planner.plan(cloud)
        ts.append(time.perf_counter() - t)
        per_plan = {}
        for s in status.stages:  # a stage run on several targets counts once, summed
            per_plan[s.name] = per_plan.get(s.name, 0.0) + s.ms
        for name, ms in per_plan.items():
            stages.setdefault(name, []).append(ms)
    print(f"median ms {1000 * np.median(ts):.1f} ({args.preset}, {Path(args.model).stem}, "
          f"{args.resolution})")
    for name, ms in stages.items():
        print(f"  {name:18s} {np.median(ms):6.2f} ms")
    pr = cProfile.Profile()
    pr.enable()
    for _ in range(args.plans):
        planner.plan(cloud)
    pr.disable()
    pstats.Stats(pr).sort_stats(args.sort).print_stats(args.top)


if __name__ == "__main__":
    main()
