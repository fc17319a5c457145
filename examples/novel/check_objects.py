"""Evidence for the novel-object set: rests stably, the intended part is graspable, the naive
centroid grasp fails on the hard objects, and the default camera sees the intended part.

(The ceiling grasps, at pad friction 0.5 over the evaluation's own placements, are
``check_ceilings.py``'s: this script uses the gripper model's pad friction and ``POSES``.)

Run from the repository root (one simulation at a time; ~1.5-2 s per trial)::

    .venv/bin/python examples/novel/check_objects.py [--objects saucepan jerrycan ...]
        [--poses 5] [--skip stability,hand,centroid_model,centroid_cloud,visibility,match]
        [--json out/novel/evidence.json]

What is measured, per object:

``stability``       the object alone on the table (gripper home, no grasp) for 4 s: how far
                    it drifted sideways and sank (cm), and the largest turn seen (deg);
                    stable = drift < 3 mm and turn < 2 deg.
``hand``            every hand-designed grasp of ``make_objects.build_set()`` (X_OG in O and a
                    pre-grasp opening) with ``run_trial`` at the object poses ``POSES``.
``centroid_model``  the naive grasp from the object's own bounding box: top-down at its
                    centre, 2 cm below the top, 110 mm open, closing across the narrower
                    horizontal side (``ObjectSpec.centroid_grasp_X_OG``).
``centroid_cloud``  the same rule on what the default camera sees: the axis-aligned
                    (world) bounding box of the snapshot cloud, as a "centroid" planner
                    would compute it.
``visibility``      snapshot points of the default camera inside each hand grasp's closing
                    box (|x_G| <= w/2, |y_G| <= 2 cm, |z_G| <= 4 cm), object at the centre
                    at 8 yaws.
``match``           no simulation: the object's surface (4 mm samples, as in training) cut
                    by each PoC prototype's ROI at the hand grasp (or its half-turn twin)
                    and compared with the prototype, ``dissimilarity / (n_part + n_proto)``
                    (mean truncated cost, 0 = identical, 1 = nothing in common); for scale,
                    the same number for the training candidates of that prototype's cluster.

``examples/novel/evidence.json`` is the output of the default run (``--poses 5``); its
``match`` numbers depend on the PoC dictionary the learner produces at the time.

Trials run without cameras (scripted grasps do not need them; rendering costs time);
the snapshot for ``centroid_cloud`` and ``visibility`` comes from a separately built scene
with the default camera (0.45, 0, 0.45) looking at (0, 0, 0.05).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from make_objects import URI_PREFIX, build_set  # noqa: E402

from partgrasp_drake.sim.trial import run_trial  # noqa: E402
from partgrasp_drake.systems.scene import SceneConfig, build_scene  # noqa: E402
from partgrasp_drake.world.transforms import invert, make_pose, rotation_angle  # noqa: E402

#: Object poses on the table (x, y in m, yaw in degrees): within the evaluation's
#: +-4 cm of the workspace centre, yaws spread over the circle.
POSES = [(0.0, 0.0, 0.0), (0.03, -0.02, 60.0), (-0.03, 0.03, 135.0),
         (0.02, 0.035, -100.0), (-0.035, -0.03, 220.0), (0.0, 0.04, 300.0)]
VIS_YAWS = [0, 45, 90, 135, 180, 225, 270, 315]
STABILITY_TIME = 4.0


def X_from(g: dict) -> np.ndarray:
    return make_pose(g["translation"], rpy=np.radians(g["rpy_deg"]))


def config_for(name: str, x=0.0, y=0.0, yaw=0.0, cameras=False) -> SceneConfig:
    cfg = SceneConfig()
    cfg.object.model = URI_PREFIX + f"{name}.sdf"
    cfg.object.x, cfg.object.y, cfg.object.yaw_deg = x, y, yaw
    if not cameras:
        cfg.cameras = []
    return cfg


def stability(name: str) -> dict:
    """The object alone for 4 s: horizontal drift, sinking into the table (point contact
    settles by ~1-3 mm) and the largest tilt seen, sampled every 0.05 s."""
    from pydrake.systems.analysis import Simulator

    scene = build_scene(config_for(name))
    sim = Simulator(scene.diagram)
    ctx = sim.get_mutable_context()
    sim.Initialize()
    X0, tilt = scene.X_WO, 0.0
    for t in np.arange(0.05, STABILITY_TIME + 1e-9, 0.05):
        sim.AdvanceTo(float(t))
        X = scene.object_pose(ctx)
        tilt = max(tilt, math.degrees(rotation_angle(X[:3, :3], X0[:3, :3])))
    drift = float(np.linalg.norm(X[:2, 3] - X0[:2, 3]))
    sink = float(X0[2, 3] - X[2, 3])
    return {"drift_xy_cm": round(drift * 100, 3), "sink_cm": round(sink * 100, 3),
            "max_turn_deg": round(tilt, 3), "stable": bool(drift < 0.003 and tilt < 2.0)}


def trial(name: str, pose, X_OG: np.ndarray, width: float) -> dict:
    r = run_trial(config_for(name, *pose), X_OG=X_OG, grasp_width=width)
    return {"pose": list(pose), "success": r.success, "failure_reason": r.failure_reason,
            "lift_cm": round(r.lift_height * 100, 1), "slip_cm": round(r.slip_distance * 100, 2),
            "slip_deg": round(r.slip_angle_deg, 1)}


def snapshot(name: str, pose) -> tuple[np.ndarray, np.ndarray]:
    """(points (N, 3) in W seen by the default camera, X_WO) with the object at ``pose``."""
    scene = build_scene(config_for(name, *pose, cameras=True))
    ctx = scene.diagram.CreateDefaultContext()
    cloud = scene.point_cloud(ctx)
    return np.asarray(cloud.xyzs()).T.copy(), scene.X_WO


def centroid_from_cloud(p_W: np.ndarray) -> tuple[np.ndarray, float]:
    """The naive grasp on a cloud: top-down at the centre of its world-axis bounding box,
    2 cm below its top, closing across the narrower horizontal side, 110 mm open."""
    lo, hi = p_W.min(axis=0), p_W.max(axis=0)
    yaw = 0.0 if (hi[0] - lo[0]) <= (hi[1] - lo[1]) else 90.0
    c = (lo + hi) / 2
    return make_pose((c[0], c[1], hi[2] - 0.02), rpy=np.radians([180.0, 0.0, yaw])), 0.110


def learn_poc_dictionary():
    from partgrasp_drake import PartDictionaryLearner

    return PartDictionaryLearner(random_state=0).fit(
        Path(__file__).resolve().parents[1] / "poc" / "demos.yaml").dictionary_


def _mean_cost(P, Q) -> float:
    from partgrasp_drake.learn.dissimilarity import dissimilarity

    return float(dissimilarity(P, Q) / (len(P) + len(Q)))


def cluster_scale(dictionary) -> dict[int, float]:
    """Per prototype: the largest mean cost of a member candidate of its cluster to it."""
    out = {}
    for proto in dictionary.prototypes:
        members = [c for c, lab in zip(dictionary.candidates, dictionary.labels)
                   if lab == proto.index]
        out[proto.index] = round(max(_mean_cost(c.points, proto.points) for c in members), 3)
    return out


def match_parts(name: str, spec, dictionary) -> dict:
    """Best-matching prototype for every hand grasp (see the module doc)."""
    from partgrasp_drake.world.objects import load_object
    from partgrasp_drake.world.transforms import transform_points

    surface, _ = load_object(URI_PREFIX + f"{name}.sdf").sample_surface(0.004, seed=0)
    flip = np.diag([-1.0, -1.0, 1.0, 1.0])  # the gripper's half-turn symmetry about z
    res = {}
    for g in spec.grasps:
        gX = spec.grasp_X_OG(g)
        best = None
        for X_OG in (X_from(gX), X_from(gX) @ flip):
            p_G = transform_points(invert(X_OG), surface)
            for proto in dictionary.prototypes:
                part = p_G[proto.roi.bounded(proto.width).contains(p_G)]
                if len(part) < 20:
                    continue
                c = _mean_cost(part, proto.points)
                if best is None or c < best[0]:
                    best = (c, proto.index, proto.grasp_type, proto.roi.name)
        res[g.name] = None if best is None else {
            "prototype": best[1], "type": best[2], "roi": best[3], "mean_cost": round(best[0], 3)}
    return res


def points_in_closing_box(p_W, X_WG, width) -> int:
    p_G = (p_W - X_WG[:3, 3]) @ X_WG[:3, :3]
    m = (np.abs(p_G[:, 0]) <= width / 2) & (np.abs(p_G[:, 1]) <= 0.02) & (np.abs(p_G[:, 2]) <= 0.04)
    return int(m.sum())


def summarize(trials) -> str:
    ok = sum(t["success"] for t in trials)
    reasons = {}
    for t in trials:
        if not t["success"]:
            reasons[t["failure_reason"]] = reasons.get(t["failure_reason"], 0) + 1
    extra = ", ".join(f"{k} {v}" for k, v in sorted(reasons.items()))
    return f"{ok}/{len(trials)}" + (f" ({extra})" if extra else "")


def dump_json(out: dict) -> str:
    """Indented down to the records of single trials, which stay on one line each."""
    def compact(v, depth):
        if isinstance(v, dict) and depth < 4 and not ("success" in v and "pose" in v):
            pad = " " * (depth + 1)
            items = [f"{pad}{json.dumps(str(k))}: {compact(x, depth + 1)}" for k, x in v.items()]
            return "{\n" + ",\n".join(items) + "\n" + " " * depth + "}"
        if isinstance(v, list) and v and isinstance(v[0], dict):
            pad = " " * (depth + 1)
            return "[\n" + ",\n".join(pad + compact(x, depth + 1) for x in v) + "\n" \
                + " " * depth + "]"
        return json.dumps(v)
    return compact(out, 0) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--objects", nargs="*", help="names (default: all)")
    ap.add_argument("--poses", type=int, default=5, help=f"object poses per grasp (<= {len(POSES)})")
    ap.add_argument("--skip", default="", help="comma-separated checks to skip")
    ap.add_argument("--json", type=Path, help="write all records to this JSON file")
    args = ap.parse_args(argv)
    if not 1 <= args.poses <= len(POSES):
        ap.error(f"--poses: expected 1..{len(POSES)}")
    skip = {s for s in args.skip.split(",") if s}
    specs = build_set()
    names = {s.name for s in specs}
    for n in args.objects or []:
        if n not in names:
            ap.error(f"unknown object {n!r}; known: {sorted(names)}")
    if args.objects:
        specs = [s for s in specs if s.name in args.objects]
    poses = POSES[:args.poses]

    out, t0, dictionary = {}, time.perf_counter(), None
    for spec in specs:
        rec = {"group": spec.group, "size_cm": [round(float(v) * 100, 1) for v in spec.size()],
               "mass_kg": round(spec.mass(), 3)}
        print(f"== {spec.name} ({spec.group}) {rec['size_cm']} cm, {rec['mass_kg']} kg", flush=True)
        if "stability" not in skip:
            rec["stability"] = stability(spec.name)
            print(f"   stability: {rec['stability']}", flush=True)
        if "hand" not in skip:
            rec["hand"] = {}
            for g in spec.grasps:
                gX = spec.grasp_X_OG(g)
                ts = [trial(spec.name, p, X_from(gX), gX["width"]) for p in poses]
                rec["hand"][g.name] = {"X_OG": gX, "trials": ts}
                print(f"   hand {g.name} {gX}: {summarize(ts)}", flush=True)
        if "centroid_model" not in skip:
            cX = spec.centroid_grasp_X_OG()
            ts = [trial(spec.name, p, X_from(cX), cX["width"]) for p in poses]
            rec["centroid_model"] = {"X_OG": cX, "trials": ts}
            print(f"   centroid (model bbox) {cX}: {summarize(ts)}", flush=True)
        need_cloud = not {"centroid_cloud", "visibility"} <= skip
        if need_cloud:
            if "centroid_cloud" not in skip:
                ts = []
                for p in poses:
                    p_W, X_WO = snapshot(spec.name, p)
                    X_WG, w = centroid_from_cloud(p_W)
                    t = trial(spec.name, p, invert(X_WO) @ X_WG, w)
                    t["n_points"] = int(len(p_W))
                    ts.append(t)
                rec["centroid_cloud"] = {"trials": ts}
                print(f"   centroid (cloud bbox): {summarize(ts)}", flush=True)
            if "visibility" not in skip and spec.grasps:
                counts = {g.name: [] for g in spec.grasps}
                for yaw in VIS_YAWS:
                    p_W, X_WO = snapshot(spec.name, (0.0, 0.0, float(yaw)))
                    for g in spec.grasps:
                        gX = spec.grasp_X_OG(g)
                        counts[g.name].append(
                            points_in_closing_box(p_W, X_WO @ X_from(gX), gX["width"]))
                rec["visibility"] = {"yaws_deg": VIS_YAWS, "points_in_closing_box": counts}
                for gname, c in counts.items():
                    print(f"   visibility {gname} at yaws {VIS_YAWS}: {c}", flush=True)
        if "match" not in skip:
            if dictionary is None:
                dictionary = learn_poc_dictionary()
                scale = cluster_scale(dictionary)
                out["_poc_cluster_scale"] = scale
                print(f"   (PoC clusters: largest member mean cost per prototype {scale})")
            rec["match"] = match_parts(spec.name, spec, dictionary)
            print(f"   match: {rec['match']}", flush=True)
        out[spec.name] = rec
    print(f"total {time.perf_counter() - t0:.0f} s")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(dump_json(out))
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
