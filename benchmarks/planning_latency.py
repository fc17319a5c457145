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

The dictionary and resolution sweep plans with the hand-set rules (``preset`` ``rules``:
``PlannerConfig.rules``), as before the default became the grasp-success model's. The
``ranked`` rows compare the two presets at 640x480 with the default dictionary: the
default (``PlannerConfig.default``: every generator proposes, the ranker orders them;
issue 25's budget, 50 ms) and the rules, their plans alternating so that both see the same
machine (``--ranked-only``: these rows alone).

One more row plans on a 2-million-point cloud: the table lamp's 640x480 snapshot
upsampled (``upsampled``: each point repeated to 2,000,000, plus 0.5 mm Gaussian
noise, seed 0), also as a Drake PointCloud; with the rules (poc-10) and with the
ranked default (budget 1 s).

    python benchmarks/planning_latency.py [--json PATH] [--repeats N] [--objects NAME ...]
                                          [--ranked-only]

Prints a table; with --json writes {"rows": [...]} with median_ms, p95_ms,
n_prototypes and n_points per row (plus object, resolution, n_object_points, and
median_cpu_ms: the process's CPU time per plan, less swayed by other jobs on the machine).
Rows have ``dictionary`` (``poc-K``, ``default`` or ``-`` for antipodal), ``planner`` and
``preset`` (``rules`` or ``default (ranked)``);
``peak_traced_mb`` (tracemalloc's peak during one more plan: Python and numpy
allocations) and ``peak_rss_mb`` (the process's resident-memory high-water mark during
that plan over its size before, Linux; null elsewhere), and on the 1280x960 rows
``over_640x480`` (their median over the 640x480 one's) and ``over_640x480_interleaved``
(the same ratio with the two clouds' plans alternating: the rows themselves are minutes
apart, and the load of a shared machine moves between them).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from partgrasp_drake._io import write_json_atomic  # noqa: E402

OBJECTS = ["package://partgrasp_drake/objects/poc/cylinder_medium.sdf",
           "package://partgrasp_drake/objects/novel/wine_bottle.sdf",
           "package://partgrasp_drake/objects/novel/table_lamp.sdf"]
RESOLUTIONS = [(320, 240), (640, 480), (1280, 960)]
PROTOTYPES = [4, 8, 10, 16]
UPSAMPLED_POINTS = 2_000_000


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


def upsampled(cloud, n=UPSAMPLED_POINTS, noise=5e-4, seed=0):
    """``cloud`` (a Drake PointCloud) with each point repeated up to n points, plus noise."""
    from pydrake.perception import PointCloud

    p = np.asarray(cloud.xyzs()).T
    p = np.repeat(p, n // len(p) + 1, axis=0)[:n] + np.random.default_rng(seed).normal(
        0, noise, (n, 3))
    out = PointCloud(n)
    out.mutable_xyzs()[:] = p.T.astype(np.float32)
    return out


def _rss_mb(field):
    try:
        with open("/proc/self/status") as f:
            return next(int(line.split()[1]) / 1024 for line in f if line.startswith(field))
    except (OSError, StopIteration):
        return None


def peak_memory(plan):
    """(tracemalloc's peak, the resident-memory high-water mark over the start) of a call, MB.

    Freed heap is first given back to the system (glibc's malloc_trim), so that what the
    call allocates shows in the resident size even if Python and numba reuse it."""
    import ctypes
    import gc

    gc.collect()
    try:
        ctypes.CDLL("libc.so.6").malloc_trim(0)
    except (OSError, AttributeError):
        pass
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")  # resets VmHWM (the high-water mark) to the current RSS
        rss0 = _rss_mb("VmRSS")
    except OSError:
        rss0 = None
    tracemalloc.start()
    plan()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    hwm = _rss_mb("VmHWM") if rss0 is not None else None
    return round(peak / 1e6, 1), (round(hwm - rss0, 1) if hwm is not None else None)


def interleaved_ratio(a, b, dictionary, repeats: int) -> float:
    """Median plan time on cloud ``a`` over that on ``b`` (each a (cloud, view points)),
    their plans alternating so that both see the same machine."""
    from partgrasp_drake import PartGraspPlanner
    from partgrasp_drake.systems.planner import PlannerConfig

    planners = [(c, PartGraspPlanner(dictionary, PlannerConfig(method="part",
                                                               view_points=tuple(v))))
                for c, v in (a, b)]
    times = [[], []]
    for c, p in planners:
        p.plan(c)
    for _ in range(repeats):
        for k, (c, p) in enumerate(planners):
            t0 = time.perf_counter()
            p.plan(c)
            times[k].append(time.perf_counter() - t0)
    return round(float(np.median(times[0]) / np.median(times[1])), 2)


def ranked_rows(model, res, cloud, views, repeats: int) -> list[dict]:
    """The ranked default and the rules on one cloud (default dictionary), their plans
    alternating: median and p95 wall ms and median CPU ms of each."""
    from partgrasp_drake import PartGraspPlanner
    from partgrasp_drake.systems.planner import PlannerConfig

    presets = {"default (ranked)": PlannerConfig.default(view_points=tuple(views)),
               "rules": PlannerConfig.rules(view_points=tuple(views))}
    planners = {k: PartGraspPlanner(None, c) for k, c in presets.items()}
    times = {k: ([], []) for k in planners}
    status = {}
    for p in planners.values():
        p.plan(cloud)  # warm-up
    for _ in range(repeats):
        for k, p in planners.items():
            t0, c0 = time.perf_counter(), time.process_time()
            _, status[k] = p.plan(cloud)
            times[k][0].append((time.perf_counter() - t0) * 1e3)
            times[k][1].append((time.process_time() - c0) * 1e3)
    return [{"object": Path(model).stem,
             "resolution": res if isinstance(res, str) else f"{res[0]}x{res[1]}",
             "planner": "part", "preset": k, "dictionary": "default",
             "n_points": int(cloud.size()), "n_object_points": status[k].n_points,
             "median_ms": round(float(np.median(wall)), 2),
             "p95_ms": round(float(np.percentile(wall, 95)), 2),
             "median_cpu_ms": round(float(np.median(cpu)), 2), "status": status[k].code}
            for k, (wall, cpu) in times.items()]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--json", metavar="PATH")
    ap.add_argument("--objects", nargs="+", metavar="NAME",
                    help="only these objects (file stems, e.g. table_lamp; the 2-million-point "
                         "row needs table_lamp)")
    ap.add_argument("--ranked-only", action="store_true",
                    help="only the ranked default against the rules (640x480, 2 M points)")
    args = ap.parse_args(argv)
    objects = [m for m in OBJECTS if not args.objects or Path(m).stem in args.objects]

    from partgrasp_drake import PartDictionaryLearner, PartGraspPlanner
    from partgrasp_drake.sim.demo import poc_demos_path
    from partgrasp_drake.systems.planner import PlannerConfig

    from partgrasp_drake.learn.dictionary import PartDictionary

    dictionaries = {} if args.ranked_only else {
        f"poc-{k}": PartDictionaryLearner(n_clusters=k).fit(poc_demos_path()).dictionary_
        for k in PROTOTYPES}
    dictionaries["default"] = PartDictionary.default()
    resolutions = [(640, 480)] if args.ranked_only else RESOLUTIONS
    clouds = [(m, r, *snapshot(m, *r)) for m in objects for r in resolutions]
    rows = []
    header = (f"{'object':<16} {'camera':>9} {'points':>7} {'object pts':>10} {'planner':>9} "
              f"{'dictionary':>10} {'protos':>6} {'median ms':>9} {'p95 ms':>7} {'cpu ms':>7}  "
              f"status")
    print(header)
    print("-" * len(header))

    def measure(model, res, cloud, views, method, name, d, repeats=None, preset="rules"):
        make = PlannerConfig.default if preset == "default (ranked)" else PlannerConfig.rules
        planner = PartGraspPlanner(d, make(method=method, view_points=tuple(views)))
        planner.plan(cloud)  # warm-up (first KD-trees, Drake query)
        times, cpu = [], []
        for _ in range(repeats or args.repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            _, status = planner.plan(cloud)
            times.append((time.perf_counter() - t0) * 1e3)
            cpu.append((time.process_time() - c0) * 1e3)
        traced, rss = peak_memory(lambda: planner.plan(cloud))
        row = {"object": Path(model).stem,
               "resolution": res if isinstance(res, str) else f"{res[0]}x{res[1]}",
               "planner": method, "preset": preset, "dictionary": name,
               "n_prototypes": len(d) if d is not None else 0,
               "n_points": int(cloud.size()), "n_object_points": status.n_points,
               "median_ms": round(float(np.median(times)), 2),
               "p95_ms": round(float(np.percentile(times, 95)), 2),
               "median_cpu_ms": round(float(np.median(cpu)), 2), "status": status.code,
               "peak_traced_mb": traced, "peak_rss_mb": rss}
        rows.append(row)
        print(f"{row['object']:<16} {row['resolution']:>9} {row['n_points']:>7} "
              f"{row['n_object_points']:>10} {method + ' ' + preset:>16} {name:>10} "
              f"{row['n_prototypes']:>6} "
              f"{row['median_ms']:>9.1f} {row['p95_ms']:>7.1f} {row['median_cpu_ms']:>7.1f}  "
              f"{row['status']}", flush=True)
        return row

    def show(row):
        print(f"{row['object']:<16} {row['resolution']:>9} {row['n_points']:>7} "
              f"{row['n_object_points']:>10} {row['preset']:>16} {row['dictionary']:>10} "
              f"{row['median_ms']:>9.1f} {row['p95_ms']:>7.1f} {row['median_cpu_ms']:>7.1f}  "
              f"{row['status']}", flush=True)

    # The ranked default against the rules, 640x480, their plans alternating.
    for model, res, cloud, views in clouds:
        if res == (640, 480):
            for row in ranked_rows(model, res, cloud, views, args.repeats):
                rows.append(row)
                show(row)
    for model, res, cloud, views in ([] if args.ranked_only else clouds):
        for name, d in dictionaries.items():
            if res != (640, 480) and name != "poc-10":
                continue  # resolution sweep at 10 prototypes only
            row = measure(model, res, cloud, views, "part", name, d)
            if res == (1280, 960):
                base = next(r for r in rows if r["object"] == row["object"]
                            and r["resolution"] == "640x480" and r["dictionary"] == name)
                row["over_640x480"] = round(row["median_ms"] / base["median_ms"], 2)
                # The two rows are minutes apart, and the machine's load moves between them
                # more than the plans differ: the ratio again with the plans alternating.
                c640, v640 = next((c, v) for m, r, c, v in clouds
                                  if m == model and r == (640, 480))
                row["over_640x480_interleaved"] = interleaved_ratio(
                    (cloud, views), (c640, v640), d, args.repeats)
                print(f"  1280x960 / 640x480: {row['over_640x480']:.2f}x (interleaved: "
                      f"{row['over_640x480_interleaved']:.2f}x)")
        if res == (640, 480):
            a = measure(model, res, cloud, views, "antipodal", "-", None)
            part = next(r for r in rows if r["object"] == a["object"]
                        and r["resolution"] == a["resolution"] and r["dictionary"] == "default")
            a["part_over_antipodal"] = round(part["median_ms"] / a["median_ms"], 2)
            print(f"  part (default dictionary) / antipodal: {a['part_over_antipodal']:.1f}x")
    # Two million points: the lamp's 640x480 snapshot, upsampled.
    if OBJECTS[-1] in objects:
        model, res, cloud, views = next(c for c in clouds if c[0] == OBJECTS[-1]
                                        and c[1] == (640, 480))
        big = upsampled(cloud)
        for name, preset in ((("poc-10", "rules"),) if not args.ranked_only else ()) + \
                (("default", "default (ranked)"),):
            row = measure(model, "upsampled", big, views, "part", name, dictionaries[name],
                          repeats=min(args.repeats, 7), preset=preset)
            print(f"  peak memory of that plan ({preset}): traced {row['peak_traced_mb']} MB, "
                  f"resident {row['peak_rss_mb']} MB")
    load = [round(x, 2) for x in os.getloadavg()]  # noisy when other jobs share the cores
    print(f"load average (1, 5, 15 min): {load}")
    if args.json:
        write_json_atomic(args.json, {"benchmark": "planning_latency", "rows": rows,
                                      "load_average_at_end": load})
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
