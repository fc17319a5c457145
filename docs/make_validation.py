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

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from partgrasp_drake.plan.config import RANKED_GEOMETRIC  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "out" / "validation"
OBJECTS = ROOT.parent / "shared" / "validation" / "irregular" / "objects.yaml"
PAGE = ROOT / "docs" / "validation.md"
#: The generated validation split (``make-objects --split validation``), made on demand.
GENERATED = OUT / "objects" / "objects.yaml"
GENERATED_COUNT = 60
#: Its families: the five the set was first drawn from (`chunk` came later; the shared
#: irregular objects are the validation of that kind).
GENERATED_FAMILIES = ["hull", "slab", "bar", "handled", "lidded"]
HARD = dict(camera="random", pad_friction=0.5)
#: label -> (planner, preset, planner options); the naive top-down bounding-box grasp,
#: opened fully, is ``centroid``.
ROWS = {
    "ranker (default)": ("part", "default", None),
    "rules": ("part", "rules", None),
    "paper": ("part", "paper", None),
    "ranker without parts": ("part", "default", {"proposers": list(RANKED_GEOMETRIC)}),
    "ranker without geometric": ("part", "default", {"proposers": ["part"]}),
    "naive top-down (bounding box, opened fully)": ("centroid", "default", None),
}
BASE, PAIRED = "ranker (default)", ("rules", "paper", "ranker without parts",
                                    "ranker without geometric",
                                    "naive top-down (bounding box, opened fully)")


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


def _slug(label: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in label.split(" (")[0]).strip("_")


def _section(title, objects, tag, trials, workers, ranker, out=OUT) -> list[str]:
    """The table and the paired comparisons of ``ROWS`` on ``objects``."""
    from partgrasp_drake.sim.evaluate import Protocol, evaluate
    from partgrasp_drake.sim.stats import wilson_interval

    paths, summaries = {}, {}
    for label, (planner, preset, options) in ROWS.items():
        paths[label] = out / f"{tag}{_slug(label)}.jsonl"
        summaries[label] = evaluate(None, objects, trials, 0, planner, paths[label],
                                    resume=True, workers=workers, protocol=Protocol(**HARD),
                                    preset=preset, planner_options=options,
                                    ranker_path=ranker if preset == "default" else None)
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
    groups = summaries[BASE].get("per_group", {})
    if len(groups) > 1:
        lines += ["", "Per group (" + ", ".join(
            f"{label}" for label in ROWS) + "):", "",
            "| group | " + " | ".join(ROWS) + " |", "|---|" + "---|" * len(ROWS)]
        for g in groups:
            cells = [f"{s['per_group'][g]['successes']}/{s['per_group'][g]['trials']}"
                     if g in s.get("per_group", {}) else "-" for s in summaries.values()]
            lines.append(f"| {g} | " + " | ".join(cells) + " |")
    recs = {label: _records(p) for label, p in paths.items()}
    lines += ["", "Paired on the same trials (lifts only the first row gets vs only the "
              "second):", ""]
    for other in PAIRED:
        lines.append(f"- `{BASE}` vs `{other}`: {_paired(recs[BASE], recs[other])}")
    chosen = {}
    for r in recs[BASE].values():
        m = r.get("chosen_method") or "-"
        n, k = chosen.get(m, (0, 0))
        chosen[m] = (n + 1, k + bool(r["success"]))
    lines += ["", f"`{BASE}`: grasps chosen by generator (held / chosen): "
              + ", ".join(f"{m} {k}/{n}" for m, (n, k) in sorted(chosen.items())) + ".", ""]
    print(title.split(" (")[0], json.dumps({k: f"{s['successes']}/{s['trials']}"
                                            for k, s in summaries.items()}))
    return lines, summaries, recs


def _cell(s) -> str:
    from partgrasp_drake.sim.stats import wilson_interval

    lo, hi = wilson_interval(s["successes"], s["trials"])
    return f"{s['successes']}/{s['trials']} ({100 * s['success_rate']:.0f} % [{100 * lo:.0f}, " \
           f"{100 * hi:.0f}])"


def _overview(sets: dict) -> list[str]:
    """One table: a row per planner, a column per set (and per test group)."""
    cols = []
    for name, (summaries, _) in sets.items():
        cols.append((name, None))
        groups = summaries[BASE].get("per_group", {})
        if name.startswith("test") and len(groups) > 1:
            cols += [(name, g) for g in groups]
    head = [n if g is None else f"{n}: {g}" for n, g in cols]
    lines = ["| row | " + " | ".join(head) + " |", "|---|" + "---|" * len(cols)]
    for label in ROWS:
        cells = []
        for name, g in cols:
            s = sets[name][0][label]
            s = s if g is None else s.get("per_group", {}).get(g)
            cells.append(_cell(s) if s else "-")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    lines += ["", "Paired sign tests, default against rules (lifts only the default gets vs "
              "only the rules get):", ""]
    for name, (_, recs) in sets.items():
        lines.append(f"- {name}: {_paired(recs[BASE], recs['rules'])}")
    return lines


def _replace_block(page: Path, lines: list[str]) -> None:
    """``lines`` between the learned-results markers of ``page`` (appended if absent)."""
    from partgrasp_drake._io import write_text_atomic

    begin, end = "<!-- learned-results:begin -->", "<!-- learned-results:end -->"
    text = page.read_text() if page.is_file() else ""
    block = "\n".join([begin, *lines, end])
    if begin in text and end in text:
        text = text[:text.index(begin)] + block + text[text.index(end) + len(end):]
    else:
        text = text.rstrip() + "\n\n" + block + "\n"
    write_text_atomic(page, text)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=2, help="trials per object (default 2)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--ranker", metavar="RANKER.npz",
                    help="the ranker rows' model (default: the one shipped)")
    ap.add_argument("--test", action="store_true",
                    help="also the test set (examples/novel/, 3 trials per object), reported "
                         "in docs/results.md: run once the choices are made, never to make them")
    args = ap.parse_args(argv)
    from partgrasp_drake._io import write_text_atomic
    from partgrasp_drake.world.make_objects import make_objects

    if not OBJECTS.is_file():
        print(f"make_validation: {OBJECTS} not found (the shared validation objects)",
              file=sys.stderr)
        return 2
    OUT.mkdir(parents=True, exist_ok=True)
    generated = make_objects(GENERATED.parent, GENERATED_COUNT, 0, "validation",
                             GENERATED_FAMILIES, show_progress=False)
    how = ["Every row: `partgrasp evaluate --camera random --pad-friction 0.5 "
           "--trials-per-object {n} --seed 0` with its `--planner` and `--preset`; the "
           "rows without parts or without geometric generators set the ranked planner's "
           "`proposers`. A trial succeeds when the object is lifted 10 cm and held through "
           "the hold; a push before closing is counted apart (`pushed`), not failed. The "
           "objects rest on the compliant hydroelastic table (`systems/table_contact.py`: "
           "under point contact the shared irregular objects crept untouched).", ""]
    lines = ["# Validation", "",
             "Generated by `make validation` (`docs/make_validation.py`): where settings and "
             "models are chosen. The novel set (`examples/novel/`) is the test set and is not "
             "run here.", "", how[0].format(n=args.trials), ""]
    sets = {}
    part, *sets["validation: shared irregular (52 objects)"] = _section(
        "Shared validation objects (`../shared/validation/irregular/`: 52 objects made by "
        "others, convex hulls of random unions of boxes and cylinders, 3-15 cm, 0.1 kg)",
        OBJECTS, "v_", args.trials, args.workers, args.ranker)
    lines += part
    part, *sets[f"validation: generated ({GENERATED_COUNT} objects)"] = _section(
        f"Generated validation split (`make-objects --count {GENERATED_COUNT} --seed 0 "
        "--split validation --families " + " ".join(GENERATED_FAMILIES)
        + "`: hulls, slabs, bars, handled and lidded bodies, 0.05-1.5 kg)",
        generated, "vgen_", args.trials, args.workers, args.ranker)
    lines += part
    write_text_atomic(PAGE, "\n".join(lines).rstrip() + "\n")
    if args.test:
        test, *sets["test: novel set (33 objects)"] = _section(
            "Novel set (test)", ROOT / "examples" / "novel" / "objects.yaml", "test_", 3,
            args.workers, args.ranker, out=ROOT / "out" / "test")
        block = ["## The learned ranking (validation, and the test set reported once)", "",
                 "Made by `make validation-test` (`docs/make_validation.py --test`). The "
                 "model, its settings and the generators were chosen on validation "
                 "([validation.md](validation.md), [ranker.md](ranker.md)); the novel set "
                 "(`examples/novel/`) is the test set, run once here and used for nothing "
                 "else. " + how[0].format(n="2 (validation), 3 (test)"), ""]
        block += _overview(sets)
        block += ["", "Calibration of the shipped model on the validation experience, and "
                  "its learning curve ([ranker.md](ranker.md)):", "",
                  "![calibration](figures/ranker_calibration.png) "
                  "![learning curve](figures/ranker_learning_curve.png)", ""]
        block += ["### " + test[0][3:]] + test[1:]
        _replace_block(ROOT / "docs" / "results.md", block)
    return 0


if __name__ == "__main__":
    sys.exit(main())
