#!/usr/bin/env python3
"""cProfile of planning: 10 plans of one object's 640x480 snapshot (the table lamp by default)
with the proof-of-concept dictionary of 10 prototypes, after a warm-up plan.

    python benchmarks/profile_planning.py [MODEL_URL] [SORT] [N] [WIDTHxHEIGHT]

Prints the median time of 5 plans, then the top N (default 45) entries sorted by SORT
(default cumtime; tottime shows where the time itself goes); WIDTHxHEIGHT: the camera's
resolution (default 640x480).
"""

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


def main():
    model = sys.argv[1] if len(sys.argv) > 1 else \
        "package://partgrasp_drake/objects/novel/table_lamp.sdf"
    sort = sys.argv[2] if len(sys.argv) > 2 else "cumtime"
    top = int(sys.argv[3]) if len(sys.argv) > 3 else 45
    width, height = map(int, (sys.argv[4] if len(sys.argv) > 4 else "640x480").split("x"))
    d = PartDictionaryLearner(n_clusters=10).fit(poc_demos_path()).dictionary_
    cloud, views = snapshot(model, width, height)
    planner = PartGraspPlanner(d, PlannerConfig(method="part", view_points=tuple(views)))
    planner.plan(cloud)
    ts = []
    for _ in range(5):
        t = time.perf_counter()
        planner.plan(cloud)
        ts.append(time.perf_counter() - t)
    print("median ms", 1000 * np.median(ts))
    pr = cProfile.Profile()
    pr.enable()
    for _ in range(10):
        planner.plan(cloud)
    pr.disable()
    pstats.Stats(pr).sort_stats(sort).print_stats(top)


if __name__ == "__main__":
    main()
