"""What one simulated grasp trial costs: wall and CPU seconds, real-time factor, render + cloud
time, and trials per minute on 1 and 2 processes.

    python benchmarks/trial_cost.py [--json PATH] [--trials N]

Prints a table and, with ``--json``, writes ``{"rows": [...]}`` (atomically). Each trial is a
scripted proof-of-concept grasp in the default scene (2 ms SAP steps, point contact, one
640x480 depth camera), four per object with varied placements; "build" is parsing the
models and building the diagram, "sim" is ``Simulator.AdvanceTo`` over the whole trial.
"fresh diagram" builds a diagram per trial (``run_trial``); "one world/object" builds it
once per object and resets the context per trial (``sim.trial.TrialWorld``, as
``evaluate`` and ``validate-demos`` run). The last row says whether both ways gave the
same successes. Takes about two minutes.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import sys
import time

import numpy as np

# (object, X_OG as x y z roll pitch yaw in m/deg, width)
GRASPS = [
    ("cylinder_medium", (0, 0, 0, 90, 0, 90), 0.09),
    ("box", (0, 0, 0.04, 180, 0, 0), 0.075),
    ("cylinder_small", (0, 0, 0, 90, 0, 0), 0.08),
    ("cylinder_large", (0, 0, 0.05, 90, 0, 45), 0.105),
]


def _grasp_config(k: int, trials: int):
    """Trial ``k`` of ``trials``: object by object (as evaluations run), placements varied."""
    from partgrasp_drake.systems.scene import SceneConfig
    from partgrasp_drake.world.transforms import make_pose

    per = max(1, trials // len(GRASPS))
    obj, (x, y, z, r, p, yw), width = GRASPS[(k // per) % len(GRASPS)]
    cfg = SceneConfig()
    cfg.object.model = f"package://partgrasp_drake/objects/poc/{obj}.sdf"
    j = k % per
    cfg.object.x, cfg.object.y, cfg.object.yaw_deg = 0.01 * (j % 3 - 1), 0.01 * (j % 2), 30.0 * j
    return cfg, make_pose((x, y, z), rpy=np.radians([r, p, yw])), width


def one_trial(k: int, trials: int = 8, reuse: bool = False) -> dict:
    """Runs scripted trial ``k`` of ``trials`` and returns its costs; ``reuse``: in this
    process's shared ``TrialWorld`` (built once per object) rather than a fresh diagram."""
    from partgrasp_drake.sim.trial import run_trial, shared_world

    cfg, X_OG, width = _grasp_config(k, trials)
    cpu0, wall0 = time.process_time(), time.perf_counter()
    if reuse:
        result = shared_world(cfg).run(cfg, X_OG=X_OG, grasp_width=width)
    else:
        result = run_trial(cfg, X_OG=X_OG, grasp_width=width)
    return {"wall_s": time.perf_counter() - wall0, "cpu_s": time.process_time() - cpu0,
            "build_s": result.build_time, "sim_wall_s": result.wall_time,
            "sim_time_s": result.sim_time, "success": result.success, "k": k}


def _reused(args):
    k, trials = args
    return one_trial(k, trials, reuse=True)


def render_cost(repeats: int) -> dict:
    """Milliseconds for one depth render + cloud (conversion, cleaning, crop), and colour too."""
    from partgrasp_drake.systems.scene import SceneConfig, build_scene

    scene = build_scene(SceneConfig())
    root = scene.diagram.CreateDefaultContext()
    plant_context = scene.plant.GetMyMutableContextFromRoot(root)
    sensor = scene.cameras.sensors[0]
    sensor_context = sensor.GetMyContextFromRoot(root)
    scene.point_cloud(root)  # the first render sets VTK up

    def nudge(i):  # a new object pose invalidates the cached images
        q = scene.plant.GetPositions(plant_context, scene.object)
        q[4] += 1e-4 * (1 if i % 2 else -1)
        scene.plant.SetPositions(plant_context, scene.object, q)

    def timed(fn):
        out = []
        for i in range(repeats):
            nudge(i)
            t0 = time.perf_counter()
            fn()
            out.append(time.perf_counter() - t0)
        return 1000 * float(np.median(out))

    depth = timed(lambda: sensor.depth_image_32F_output_port().Eval(sensor_context))
    cloud = timed(lambda: scene.point_cloud(root))
    color = timed(lambda: sensor.color_image_output_port().Eval(sensor_context))
    n = scene.point_cloud(root).size()
    return {"depth_render_ms": depth, "render_cloud_ms": cloud, "color_render_ms": color,
            "cloud_points": n}


def _row(name, processes, trials, elapsed, runs, render=None):
    wall = [r["wall_s"] for r in runs]
    sim_wall = [r["sim_wall_s"] for r in runs]
    row = {
        "name": name, "processes": processes, "trials": trials,
        "successes": int(sum(r["success"] for r in runs)),
        "wall_s_per_trial": float(np.mean(wall)),
        "cpu_s_per_trial": float(np.mean([r["cpu_s"] for r in runs])),
        "build_s_per_trial": float(np.mean([r["build_s"] for r in runs])),
        "sim_wall_s_per_trial": float(np.mean(sim_wall)),
        "sim_time_s_per_trial": float(np.mean([r["sim_time_s"] for r in runs])),
        "real_time_factor": float(np.sum([r["sim_time_s"] for r in runs]) / np.sum(sim_wall)),
        "trials_per_minute": 60.0 * trials / elapsed,
    }
    if render:
        row.update(render)
    return row


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", metavar="PATH", help="also write the rows as JSON here")
    parser.add_argument("--trials", type=int, default=16,
                        help="trials per measurement (default 16: 4 per object)")
    args = parser.parse_args(argv)
    if args.trials < 1:
        parser.error("--trials must be >= 1")

    rows = []
    render = render_cost(repeats=15)
    rows.append({"name": "render + cloud (640x480, depth only)", "processes": 1, **render})

    n = args.trials
    one_trial(0, n)  # warm up imports and VTK
    t0 = time.perf_counter()
    fresh = [one_trial(k, n) for k in range(n)]
    rows.append(_row("trial, 1 process, fresh diagram", 1, n, time.perf_counter() - t0, fresh))

    t0 = time.perf_counter()
    reused = [one_trial(k, n, reuse=True) for k in range(n)]
    rows.append(_row("trials, 1 process, one world/object", 1, n, time.perf_counter() - t0,
                     reused))

    ctx = mp.get_context("spawn")  # no forked Drake/VTK state
    with ctx.Pool(2) as pool:
        pool.map(one_trial, range(2))  # warm up both workers
        t0 = time.perf_counter()
        # Contiguous halves: each process runs its objects' trials in a row, as evaluate does.
        runs = pool.map(_reused, [(k, n) for k in range(n)], chunksize=max(1, n // 2))
        elapsed = time.perf_counter() - t0
    rows.append(_row("trials, 2 processes, one world/object", 2, n, elapsed, runs))
    # The same successes whichever way a trial is run (a fresh diagram or a reused one).
    same = [a["success"] for a in fresh] == [b["success"] for b in reused] == \
        [b["success"] for b in sorted(runs, key=lambda r: r["k"])]
    rows.append({"name": "same successes fresh / reused", "processes": 1, "value": bool(same)})

    print(f"{'measurement':38s} {'proc':>4s} {'ok':>5s} {'wall s':>7s} {'cpu s':>6s} "
          f"{'build s':>7s} {'RTF':>5s} {'trials/min':>10s} {'render+cloud ms':>15s}")
    for r in rows:
        if "value" in r:
            print(f"{r['name']:38s} {r['processes']:4d} {str(r['value']):>5s}")
            continue
        ok = f"{r['successes']}/{r['trials']}" if "trials" in r else ""
        fmt = lambda k, f: (f % r[k]) if k in r else ""  # noqa: E731
        print(f"{r['name']:38s} {r['processes']:4d} {ok:>5s} {fmt('wall_s_per_trial', '%.2f'):>7s} "
              f"{fmt('cpu_s_per_trial', '%.2f'):>6s} {fmt('build_s_per_trial', '%.2f'):>7s} "
              f"{fmt('real_time_factor', '%.1f'):>5s} {fmt('trials_per_minute', '%.0f'):>10s} "
              f"{fmt('render_cloud_ms', '%.1f'):>15s}")
    print(f"(depth render alone {render['depth_render_ms']:.1f} ms, colour render "
          f"{render['color_render_ms']:.1f} ms, {render['cloud_points']} cloud points; "
          f"{os.cpu_count()} CPUs)")
    if args.json:
        from partgrasp_drake._io import write_json_atomic

        write_json_atomic(args.json, {"rows": rows})
    return 0


if __name__ == "__main__":
    sys.exit(main())
