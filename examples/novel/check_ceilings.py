"""The hand-designed ceiling of the novel objects: each object's scripted grasp, simulated
over the placements the evaluation uses.

Run from the repository root (one simulation at a time; ~2 s per trial)::

    PYTHONPATH=. .venv/bin/python examples/novel/check_ceilings.py [--objects NAME ...]
        [--objects-file examples/novel/objects.yaml] [--trials 10] [--seed 0]
        [--pad-friction 0.5] [--json examples/novel/ceilings.json]

For every object of the objects file that has a ``ceiling`` (the pose X_OG of the gripper
frame G in the object frame O and the pre-grasp opening, see
``partgrasp_drake.world.object_sets``), trial t = 0 .. trials-1 places the object exactly as
``partgrasp evaluate --seed SEED --pad-friction F`` does (``trial_scene(obj,
trial_seed(SEED, name, t), Protocol(pad_friction=F))``: x, y within +-4 cm, random yaw)
and executes the scripted grasp with ``run_trial(config, X_OG=..., grasp_width=...)``.
The scene has no camera: a scripted grasp needs no snapshot, and rendering only costs
time (it changes nothing in the physics).

The JSON file maps each object to its successes, failures by reason and one record per
trial. With ``--objects`` only those are re-run; the other entries already in the file
are kept when they were run with the same seed, trials and pad friction and their
ceiling and model file are unchanged (dropped otherwise, with a note). The exit status
is 1 when an object in the file is below trials/trials.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))

from partgrasp_drake.world.object_sets import load_objects_file  # noqa: E402
from partgrasp_drake.sim.evaluate import (  # noqa: E402
    Protocol, trial_placement, trial_scene, trial_seed)
from partgrasp_drake.sim.results import file_sha256  # noqa: E402

DEFAULT_OBJECTS = HERE / "objects.yaml"
DEFAULT_JSON = HERE / "ceilings.json"


def ceiling_dict(obj) -> dict:
    c = obj.ceiling
    return {"xyz": list(c.xyz), "rpy_deg": list(c.rpy_deg), "width": c.width}


def run_object(obj, trials: int, seed: int, pad_friction: float) -> dict:
    """The ceiling trials of one object: its JSON entry."""
    from partgrasp_drake.sim.trial import run_trial

    records = []
    for t in range(trials):
        s = trial_seed(seed, obj.name, t)
        config = trial_scene(obj, s, Protocol(pad_friction=pad_friction))
        config.cameras = []
        r = run_trial(config, X_OG=obj.ceiling.X_OG(), grasp_width=obj.ceiling.width)
        x, y, yaw = trial_placement(s)
        rec = {"trial": t, "seed": s, "placement": [round(x, 4), round(y, 4), round(yaw, 1)],
               "success": bool(r.success), "failure_reason": r.failure_reason,
               "lift_cm": round(r.lift_height * 100, 1),
               "slip_cm": round(r.slip_distance * 100, 2),
               "slip_deg": round(r.slip_angle_deg, 1)}
        if not r.success:
            rec["message"] = r.message
        records.append(rec)
        print(f"   #{t} {'ok' if r.success else r.failure_reason} (lift {rec['lift_cm']} cm, "
              f"slip {rec['slip_cm']} cm / {rec['slip_deg']} deg)", flush=True)
    failures = {}
    for rec in records:
        if not rec["success"]:
            failures[rec["failure_reason"]] = failures.get(rec["failure_reason"], 0) + 1
    return {"group": obj.group, "ceiling": ceiling_dict(obj),
            "model_sha256": file_sha256(obj.model),
            "successes": sum(r["success"] for r in records), "trials": trials,
            "failures": dict(sorted(failures.items())),
            "max_slip_cm": max(r["slip_cm"] for r in records),
            "max_slip_deg": max(r["slip_deg"] for r in records),
            "min_lift_cm": min(r["lift_cm"] for r in records),
            "records": records}


def dump(out: dict) -> str:
    """Indented, with one trial record per line."""
    def fmt(v, depth):
        pad = " " * (depth + 1)
        if isinstance(v, dict) and not ("trial" in v and "success" in v):
            if not v:
                return "{}"
            items = [f"{pad}{json.dumps(k)}: {fmt(x, depth + 1)}" for k, x in v.items()]
            return "{\n" + ",\n".join(items) + "\n" + " " * depth + "}"
        if isinstance(v, list) and v and isinstance(v[0], dict):
            return "[\n" + ",\n".join(pad + fmt(x, depth + 1) for x in v) + "\n" \
                + " " * depth + "]"
        return json.dumps(v)
    return fmt(out, 0) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--objects", nargs="+", metavar="NAME", help="only these (default: all)")
    ap.add_argument("--objects-file", type=Path, default=DEFAULT_OBJECTS)
    ap.add_argument("--trials", type=int, default=10, help="trials per object (default 10)")
    ap.add_argument("--seed", type=int, default=0, help="evaluation seed (default 0)")
    ap.add_argument("--pad-friction", type=float, default=0.5,
                    help="friction of the gripper's pads (default 0.5, as evaluated)")
    ap.add_argument("--json", type=Path, default=DEFAULT_JSON,
                    help=f"results file (default {DEFAULT_JSON.relative_to(HERE.parents[1])})")
    args = ap.parse_args(argv)
    if args.trials < 1:
        ap.error("--trials: expected >= 1")
    if not (math.isfinite(args.pad_friction) and args.pad_friction > 0):
        ap.error("--pad-friction: expected a positive number")
    objects = load_objects_file(args.objects_file)
    by_name = {o.name: o for o in objects}
    for n in args.objects or []:
        if n not in by_name:
            ap.error(f"unknown object {n!r}; known: {sorted(by_name)}")
        if by_name[n].ceiling is None:
            ap.error(f"{n}: no ceiling in {args.objects_file}")
    chosen = [o for o in objects if o.ceiling is not None
              and (not args.objects or o.name in args.objects)]
    run = {"seed": args.seed, "trials": args.trials, "pad_friction": args.pad_friction}

    previous = {}
    if args.objects and args.json.is_file():
        old = json.loads(args.json.read_text())
        if old.get("_run") == run:
            previous = old.get("objects", {})
    kept = {}
    for name, entry in previous.items():
        obj = by_name.get(name)
        if name in (args.objects or []):
            continue
        if (obj is not None and obj.ceiling is not None
                and entry.get("ceiling") == ceiling_dict(obj)
                and entry.get("model_sha256") == file_sha256(obj.model)):
            kept[name] = entry
        else:
            print(f"note: dropped the stale entry of {name} (re-run it)")

    results, t0 = {}, time.perf_counter()
    for obj in chosen:
        print(f"== {obj.name} ({obj.group}) ceiling {ceiling_dict(obj)}", flush=True)
        results[obj.name] = run_object(obj, args.trials, args.seed, args.pad_friction)
    entries = {**kept, **results}
    order = [o.name for o in objects if o.name in entries]
    out = {"_run": run,
           "_summary": {name: f"{entries[name]['successes']}/{entries[name]['trials']}"
                        for name in order},
           "objects": {name: entries[name] for name in order}}
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(dump(out))

    bad = 0
    for name in order:
        e = entries[name]
        reasons = ", ".join(f"{k} {v}" for k, v in e["failures"].items())
        bad += e["successes"] < e["trials"]
        print(f"  {name:16s} {e['group']:9s} {e['successes']:2d}/{e['trials']}"
              + (f"  ({reasons})" if reasons else "")
              + ("" if name in results else "  (kept from the file)"))
    missing = [o.name for o in objects if o.ceiling is None]
    if missing:
        print(f"no ceiling: {', '.join(missing)}")
    print(f"{len(order) - bad}/{len(order)} objects at {args.trials}/{args.trials}; "
          f"{time.perf_counter() - t0:.0f} s; wrote {args.json}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
