"""Spot-check the teacher's grasps in simulation, one trial at a time.

    python examples/library/spot_check.py [--per-family 5] [--families can mug ...]
        [--json out.json]

Picks ``--per-family`` grasps of every family from ``demos_raw.yaml`` (spread over its
objects and rules: every k-th grasp of the family) and runs each with the package's
simulator, exactly what ``python -m partgrasp_drake.cli simulate --object URI
--grasp="x y z roll pitch yaw" --width W`` does (``run_trial`` with the default scene,
the object at the workspace centre, yaw 0), printing one line per trial.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import yaml

from partgrasp_drake.sim.trial import run_trial
from partgrasp_drake.systems.scene import SceneConfig
from partgrasp_drake.world.transforms import make_pose

HERE = Path(__file__).resolve().parent


def family_of(name: str) -> str:
    return "flat_tool" if name.startswith("tool_") else name.rsplit("_", 1)[0]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--demos", type=Path, default=HERE / "demos_raw.yaml")
    ap.add_argument("--per-family", type=int, default=5)
    ap.add_argument("--families", nargs="*")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    data = yaml.safe_load(args.demos.read_text())
    lines = args.demos.read_text().splitlines()
    names = [ln.split("# ")[-1] for ln in lines if ln.startswith("  - {object:")]
    by_fam = defaultdict(list)
    for g, n in zip(data["grasps"], names):
        by_fam[family_of(g["object"])].append((g, n))
    records, summary = [], {}
    for fam, items in by_fam.items():
        if args.families and fam not in args.families:
            continue
        step = max(1, len(items) // args.per_family)
        chosen = items[::step][:args.per_family]
        ok = 0
        for g, rule in chosen:
            cfg = SceneConfig()
            cfg.object.model = data["objects"][g["object"]]["model"]
            t, rpy = g["X_OG"]["translation"], g["X_OG"]["rpy_deg"]
            r = run_trial(cfg, X_OG=make_pose(t, rpy=np.radians(rpy)), grasp_width=g["width"])
            ok += r.success
            grasp = " ".join(f"{v:g}" for v in [*t, *rpy])
            print(f"{'ok  ' if r.success else 'FAIL'} {g['object']:10s} {rule:22s} "
                  f"{g['type']:11s} w {g['width']:.3f} {r.failure_reason or ''}  "
                  f"--grasp=\"{grasp}\"", flush=True)
            records.append({"object": g["object"], "rule": rule, "type": g["type"],
                            "grasp": grasp, "width": g["width"], "success": r.success,
                            "failure_reason": r.failure_reason})
        summary[fam] = (ok, len(chosen))
        print(f"== {fam}: {ok}/{len(chosen)}", flush=True)
    print(json.dumps({f: f"{a}/{b}" for f, (a, b) in summary.items()}))
    if args.json:
        args.json.write_text(json.dumps({"summary": {f: list(v) for f, v in summary.items()},
                                         "trials": records}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
