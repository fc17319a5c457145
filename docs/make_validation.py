#!/usr/bin/env python3
"""docs/validation.md: the planner's rows on the validation objects (``make validation``).

Validation is where settings, models and features are chosen: the 52 objects of
``../shared/validation/irregular/`` (made by others; never reported as a test result), under
the hard protocol (random camera, pads at friction 0.5), seed 0. The novel set is the test
set and is not run here. Records in ``out/validation/`` are resumed.

    python docs/make_validation.py [--trials 2] [--workers 2] [--ranker out/ranker.npz]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "validation"
OBJECTS = ROOT.parent / "shared" / "validation" / "irregular" / "objects.yaml"
PAGE = ROOT / "docs" / "validation.md"
#: The generated validation split (``make-objects --split validation``), made on demand.
GENERATED = OUT / "objects" / "objects.yaml"
GENERATED_COUNT = 60
HARD = dict(camera="random", pad_friction=0.5)
#: label -> (planner, preset); the naive top-down bounding-box grasp is ``centroid``.
ROWS = {"part (default)": ("part", "default"), "part, paper": ("part", "paper"),
        "centroid (naive top-down, bounding box, opened fully)": ("centroid", "default"),
        "top-down": ("top-down", "default")}


def _records(path):
    from partgrasp_drake.sim.results import read_records

    return {(r["object"], r["trial"]): r for r in read_records(path)}


def _paired(a, b) -> str:
    from scipy.stats import binomtest

    keys = sorted(set(a) & set(b))
    gain = sum(a[k]["success"] and not b[k]["success"] for k in keys)
    loss = sum(b[k]["success"] and not a[k]["success"] for k in keys)
    p = binomtest(gain, gain + loss).pvalue if gain + loss else 1.0
    return f"{gain} vs {loss} (sign test p = {p:.3g}, {len(keys)} paired trials)"


def _section(title, objects, tag, rows, trials, workers, ranker) -> list[str]:
    """The table and the paired comparisons of ``rows`` on ``objects``."""
    from partgrasp_drake.sim.evaluate import Protocol, evaluate
    from partgrasp_drake.sim.stats import wilson_interval

    paths, summaries = {}, {}
    for label, (planner, preset) in rows.items():
        name = "ranker" if label == "part + ranker" else f"{planner}_{preset}"
        paths[label] = OUT / f"{tag}{name}.jsonl"
        summaries[label] = evaluate(None, objects, trials, 0, planner, paths[label],
                                    resume=True, workers=workers, protocol=Protocol(**HARD),
                                    preset=preset,
                                    ranker_path=ranker if name == "ranker" else None)
    lines = [f"## {title}", "",
             "| row | success | rate [95 % Wilson] | pushed | failures | plan ms |",
             "|---|---|---|---|---|---|"]
    for label, s in summaries.items():
        lo, hi = wilson_interval(s["successes"], s["trials"])
        fails = ", ".join(f"{k} {v}" for k, v in sorted(s["failures"].items()))
        ms = s["planning_ms_median"]
        lines.append(f"| {label} | {s['successes']}/{s['trials']} | "
                     f"{100 * s['success_rate']:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}] | "
                     f"{s.get('pushed', 0)} | {fails} | "
                     f"{'-' if ms is None else f'{ms:.0f}'} |")
    recs = {label: _records(p) for label, p in paths.items()}
    lines += ["", "Paired on the same trials (lifts only the first row gets vs only the "
              "second):", ""]
    base = "part (default)"
    for other in recs:
        if other != base:
            lines.append(f"- `{base}` vs `{other}`: {_paired(recs[base], recs[other])}")
    chosen = {}
    for r in recs[base].values():
        m = r.get("chosen_method") or "-"
        n, k = chosen.get(m, (0, 0))
        chosen[m] = (n + 1, k + bool(r["success"]))
    lines += ["", f"`{base}`: grasps chosen by generator (held / chosen): "
              + ", ".join(f"{m} {k}/{n}" for m, (n, k) in sorted(chosen.items())) + ".", ""]
    print(title, json.dumps({k: f"{s['successes']}/{s['trials']}"
                             for k, s in summaries.items()}))
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=2, help="trials per object (default 2)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--ranker", metavar="RANKER.npz", help="also the row 'part + ranker'")
    args = ap.parse_args(argv)
    from partgrasp_drake._io import write_text_atomic
    from partgrasp_drake.world.make_objects import make_objects

    if not OBJECTS.is_file():
        print(f"make_validation: {OBJECTS} not found (the shared validation objects)",
              file=sys.stderr)
        return 2
    OUT.mkdir(parents=True, exist_ok=True)
    rows = dict(ROWS)
    if args.ranker:
        rows["part + ranker"] = ("part", "default")
    generated = make_objects(GENERATED.parent, GENERATED_COUNT, 0, "validation",
                             show_progress=False)
    lines = ["# Validation", "",
             "Generated by `make validation` (`docs/make_validation.py`): where settings and "
             "models are chosen. The novel set (`examples/novel/`) is the test set and is not "
             "run here.", "",
             f"Every row: `partgrasp evaluate --camera random --pad-friction 0.5 "
             f"--trials-per-object {args.trials} --seed 0` with its `--planner`, `--preset` "
             "(and `--ranker`). A trial succeeds when the object is lifted 10 cm and held "
             "through the hold; a push before closing is counted apart (`pushed`), not "
             "failed.", ""]
    lines += _section("Shared validation objects (`../shared/validation/irregular/`: 52 "
                      "objects made by others, convex hulls of random unions of boxes and "
                      "cylinders, 3-15 cm, 0.1 kg)", OBJECTS, "", rows, args.trials,
                      args.workers, args.ranker)
    lines += _section(f"Generated validation split (`make-objects --count {GENERATED_COUNT} "
                      "--seed 0 --split validation`: hulls, slabs, bars, handled and lidded "
                      "bodies, 0.05-1.5 kg)", generated, "gen_", rows, args.trials,
                      args.workers, args.ranker)
    write_text_atomic(PAGE, "\n".join(lines).rstrip() + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
