#!/usr/bin/env python3
"""Planning latency: from a camera cloud to filtered, ranked grasps.

Clouds are real snapshots of the default scene's camera (one depth camera at
(0.45, 0, 0.45) m looking at the workspace; the perception system removes
invalid pixels and crops to the workspace box) of a few objects, at several
resolutions. Dictionaries are the proof-of-concept dictionary learned with
several numbers of prototypes, plus the default dictionary (the training
library's) and the ``antipodal`` baseline in the same run (their ratio is
printed). Each plan is repeated and timed with ``PartGraspPlanner.plan`` (no
memo: plans live in a context): everything from the Drake PointCloud to the
filtered list, Drake collision queries included.

    python benchmarks/planning_latency.py [--json PATH] [--repeats N]

Prints a table; with --json writes {"rows": [...]} with median_ms, p95_ms,
n_prototypes and n_points per row (plus object, resolution, n_object_points).
Rows have ``dictionary`` (``poc-K``, ``default`` or ``-`` for antipodal) and ``planner``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from partgrasp_drake._io import write_json_atomic  # noqa: E402

OBJECTS = ["package://partgrasp_drake/objects/poc/cylinder_medium.sdf",
           "package://partgrasp_drake/objects/novel/wine_bottle.sdf",
           "package://partgrasp_drake/objects/novel/table_lamp.sdf"]
RESOLUTIONS = [(320, 240), (640, 480), (1280, 960)]
PROTOTYPES = [4, 8, 10, 16]


def snapshot(model, width, height):
    """The processed camera cloud (a Drake PointCloud in W) of ``model`` on the table."""
    from partgrasp_drake.systems.scene import SceneConfig, build_scene, camera_poses

    cfg = SceneConfig()
    cfg.object.model = model
    cfg.object.yaw_deg = 30.0
    for cam in cfg.cameras:
        cam.width, cam.height = width, height
    scene = build_scene(cfg, X_OG=np.eye(4), grasp_width=0.1)
    root = scene.diagram.CreateDefaultContext()
    return scene.point_cloud(root), [tuple(X.translation()) for X in camera_poses(cfg)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--json", metavar="PATH")
    args = ap.parse_args(argv)

    from partgrasp_drake import PartDictionaryLearner, PartGraspPlanner
    from partgrasp_drake.sim.demo import poc_demos_path
    from partgrasp_drake.systems.planner import PlannerConfig

    from partgrasp_drake.dictionary import PartDictionary

    dictionaries = {f"poc-{k}": PartDictionaryLearner(n_clusters=k).fit(poc_demos_path())
                    .dictionary_ for k in PROTOTYPES}
    dictionaries["default"] = PartDictionary.default()
    clouds = [(m, r, *snapshot(m, *r)) for m in OBJECTS for r in RESOLUTIONS]
    rows = []
    header = (f"{'object':<16} {'camera':>9} {'points':>7} {'object pts':>10} {'planner':>9} "
              f"{'dictionary':>10} {'protos':>6} {'median ms':>9} {'p95 ms':>7}  status")
    print(header)
    print("-" * len(header))

    def measure(model, res, cloud, views, method, name, d):
        planner = PartGraspPlanner(d, PlannerConfig(method=method, view_points=tuple(views)))
        planner.plan(cloud)  # warm-up (first KD-trees, Drake query)
        times = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            _, status = planner.plan(cloud)
            times.append((time.perf_counter() - t0) * 1e3)
        row = {"object": Path(model).stem, "resolution": f"{res[0]}x{res[1]}",
               "planner": method, "dictionary": name,
               "n_prototypes": len(d) if d is not None else 0,
               "n_points": int(cloud.size()), "n_object_points": status.n_points,
               "median_ms": round(float(np.median(times)), 2),
               "p95_ms": round(float(np.percentile(times, 95)), 2), "status": status.code}
        rows.append(row)
        print(f"{row['object']:<16} {row['resolution']:>9} {row['n_points']:>7} "
              f"{row['n_object_points']:>10} {method:>9} {name:>10} {row['n_prototypes']:>6} "
              f"{row['median_ms']:>9.1f} {row['p95_ms']:>7.1f}  {row['status']}", flush=True)
        return row

    for model, res, cloud, views in clouds:
        for name, d in dictionaries.items():
            if res != (640, 480) and name != "poc-10":
                continue  # resolution sweep at 10 prototypes only
            measure(model, res, cloud, views, "part", name, d)
        if res == (640, 480):
            a = measure(model, res, cloud, views, "antipodal", "-", None)
            part = next(r for r in rows if r["object"] == a["object"]
                        and r["resolution"] == a["resolution"] and r["dictionary"] == "default")
            a["part_over_antipodal"] = round(part["median_ms"] / a["median_ms"], 2)
            print(f"  part (default dictionary) / antipodal: {a['part_over_antipodal']:.1f}x")
    if args.json:
        write_json_atomic(args.json, {"benchmark": "planning_latency", "rows": rows})
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
