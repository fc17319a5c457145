#!/usr/bin/env python3
"""Regenerates docs/results.md and its figures: ``make results`` (or run this file).

1. The training library: families, objects, grasps before and after validation
   (rejections by reason), from ``examples/library/``.
2. Learning at that size: the default dictionary is learned again here (timed per
   stage) and must equal the shipped one; candidates, prototypes, compression.
3. Figures: the prototypes (paged, like the paper's Fig. 9) and the kernel-PCA
   embedding coloured by family.
4. Success of the default dictionary against the proof-of-concept one on
   ``examples/novel/objects.yaml`` (10 trials per object, 95 % Wilson intervals).

Trial records go to ``out/results/`` and are resumed when present (same parameters
only), so a re-run after an interruption costs only what is missing.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
FIGS = DOCS / "figures"
OUT = ROOT / "out" / "results"
LIB = ROOT / "examples" / "library"
NOVEL = ROOT / "examples" / "novel" / "objects.yaml"


def family(name: str) -> str:
    return name.rsplit("_", 1)[0]


def pct(k, n, lo, hi) -> str:
    return f"{k}/{n} ({100 * k / n:.0f} %, [{100 * lo:.0f}, {100 * hi:.0f}])"


def library_section(lines):
    from partgrasp_drake.demos import load_demos
    from partgrasp_drake.sim.results import read_records

    raw, kept = load_demos(LIB / "demos_raw.yaml"), load_demos(LIB / "demos.yaml")
    records = read_records(LIB / "demos.yaml.trials.jsonl")
    failed = {}
    for r in sorted(records, key=lambda r: (r["grasp"], r["trial"])):
        if not r["success"]:
            failed.setdefault(r["grasp"], r["failure_reason"])
    fam_objects = Counter(family(n) for n in raw.objects)
    fam_raw = Counter(family(g.object) for g in raw.grasps)
    fam_kept = Counter(family(g.object) for g in kept.grasps)
    fam_why = {}
    for gi, reason in failed.items():
        fam_why.setdefault(family(raw.grasps[gi].object), Counter())[reason] += 1
    lines += ["## The training library", "",
              f"{len(fam_objects)} families, {len(raw.objects)} objects "
              "(`examples/library/make_library.py`, parameter ranges in "
              "`examples/library/README.md`), {0} grasps demonstrated by the scripted teacher "
              "(`teach.py`), {1} kept after executing each once in simulation "
              "(`partgrasp validate-demos`, `make library-demos`).".format(
                  len(raw.grasps), len(kept.grasps)), "",
              "| family | objects | grasps | kept | rejected (reason) |",
              "|---|---|---|---|---|"]
    for f in sorted(fam_objects):
        why = ", ".join(f"{k} {v}" for k, v in sorted(fam_why.get(f, {}).items())) or "–"
        lines.append(f"| {f} | {fam_objects[f]} | {fam_raw[f]} | {fam_kept[f]} | {why} |")
    total_why = Counter(failed.values())
    lines += [f"| **all** | **{len(raw.objects)}** | **{len(raw.grasps)}** | "
              f"**{len(kept.grasps)}** | "
              + ", ".join(f"{k} {v}" for k, v in sorted(total_why.items())) + " |", ""]
    return kept


def learning_section(lines, check_shipped: bool):
    from partgrasp_drake.dictionary import DEFAULT_DICTIONARY
    from partgrasp_drake.figures import plot_embedding_by_group, plot_prototypes
    from partgrasp_drake.learning import PartDictionaryLearner

    t0 = time.perf_counter()
    learner = PartDictionaryLearner(random_state=0, progress=True).fit(LIB / "demos.yaml")
    total = time.perf_counter() - t0
    d = learner.dictionary_
    OUT.mkdir(parents=True, exist_ok=True)
    fresh = d.save(OUT / "default_dictionary.npz", compact=True)
    same = fresh.read_bytes() == DEFAULT_DICTIONARY.read_bytes()
    if check_shipped and not same:
        sys.exit("the shipped default dictionary differs from the one learned now: "
                 "run `make dictionary`")
    t = learner.timings_
    n, k = len(learner.candidates_), len(d)
    types = Counter(p.grasp_type for p in d.prototypes)
    lines += ["## Learning at that size", "",
              f"`partgrasp learn examples/library/demos.yaml` (seed 0, defaults): **{n} part "
              f"candidates → {k} prototypes**, a compression of **{n / k:.1f}** candidates per "
              f"prototype ({', '.join(f'{v} {t_}' for t_, v in sorted(types.items()))}); "
              f"kernel PCA d = {learner.n_components_}, √σ = {learner.sigma_ ** 0.5:.0f}. "
              f"Time on this 2-core machine, one process: candidates "
              f"{t['candidates']:.1f} s, distance matrix {t['distance_matrix']:.1f} s, "
              f"clustering {t['clustering']:.1f} s (total {total:.0f} s). The shipped "
              f"`partgrasp_drake/data/default_dictionary.npz` "
              f"({DEFAULT_DICTIONARY.stat().st_size / 1e6:.1f} MB) is "
              f"{'byte-identical to' if same else 'NOT the same as'} this run's.", ""]
    FIGS.mkdir(parents=True, exist_ok=True)
    pages = -(-k // 24)
    names = []
    for p in range(pages):
        names.append(plot_prototypes(d, FIGS / f"library_prototypes_{p + 1}.png", page=p).name)
    emb = plot_embedding_by_group(d, FIGS / "library_embedding.png", family)
    lines += [f"![Kernel-PCA embedding by family](figures/{emb.name})", "",
              "The library's prototypes, each in the gripper frame G with the gripper at its "
              f"grasp width ({pages} pages):", ""]
    lines += [f"![prototypes page {i + 1}](figures/{nm})" for i, nm in enumerate(names)]
    lines.append("")
    return d


def success_section(lines, trials: int, workers: int):
    from partgrasp_drake.learning import PartDictionaryLearner
    from partgrasp_drake.sim.evaluate import evaluate

    poc = PartDictionaryLearner(random_state=0).fit(ROOT / "examples/poc/demos.yaml")
    poc_path = poc.dictionary_.save(OUT / "poc.npz")
    from partgrasp_drake.dictionary import DEFAULT_DICTIONARY
    rows = {}
    for name, path in (("default", DEFAULT_DICTIONARY), ("poc", poc_path)):
        rows[name] = evaluate(path, NOVEL, trials, 0, "part", OUT / f"novel_{name}.jsonl",
                              resume=True, workers=workers)
    lines += ["## Default dictionary against the proof of concept", "",
              f"`partgrasp evaluate --objects examples/novel/objects.yaml "
              f"--trials-per-object {trials}` (fixed camera, pads at the model's friction 1.0, "
              "seed 0: the same placements for both); successes, rate, 95 % Wilson interval.",
              "", "| object | group | default dictionary | proof of concept |", "|---|---|---|---|"]
    d, p = rows["default"], rows["poc"]
    for obj, s in d["per_object"].items():
        q = p["per_object"][obj]
        lines.append(f"| {obj} | {d['_object_groups'][obj]} | "
                     f"{pct(s['successes'], s['trials'], *s['wilson_95'])} | "
                     f"{pct(q['successes'], q['trials'], *q['wilson_95'])} |")
    for g, s in d["per_group"].items():
        q = p["per_group"][g]
        lines.append(f"| **{g}** | | {pct(s['successes'], s['trials'], *s['wilson_95'])} | "
                     f"{pct(q['successes'], q['trials'], *q['wilson_95'])} |")
    lines.append(f"| all | | {pct(d['successes'], d['trials'], *d['wilson_95'])} | "
                 f"{pct(p['successes'], p['trials'], *p['wilson_95'])} |")
    lines.append(f"| planning ms (median) | | {d['planning_ms_median']:.0f} | "
                 f"{p['planning_ms_median']:.0f} |")
    for g in d["per_group"]:
        a, b = d["per_group"][g], p["per_group"][g]
        diff = 100 * (a["success_rate"] - b["success_rate"])
        overlap = a["wilson_95"][0] <= b["wilson_95"][1] and b["wilson_95"][0] <= a["wilson_95"][1]
        lines.append("")
        lines.append(f"On `{g}` the default dictionary is {abs(diff):.0f} points "
                     f"{'above' if diff >= 0 else 'below'} the proof of concept"
                     + (" (the intervals overlap: no difference shown)." if overlap
                        else " (the intervals do not overlap)."))
    fails = {k: v["failures"] for k, v in rows.items()}
    lines += ["", "Failures by reason: " + "; ".join(
        f"{k}: " + (", ".join(f"{r} {n}" for r, n in sorted(v.items())) or "none")
        for k, v in fails.items()), ""]
    (OUT / "novel_summary.json").write_text(json.dumps(
        {k: {kk: vv for kk, vv in v.items() if not kk.startswith("_")}
         for k, v in rows.items()}, indent=1))


NOISE = [(0.0, 0.0), (0.001, 0.05), (0.002, 0.05), (0.004, 0.05), (0.002, 0.20)]


def noise_section(lines, trials: int, workers: int):
    """Success against depth noise and dropout, with the hard protocol (random camera,
    pads at friction 0.5), the default dictionary."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from partgrasp_drake.dictionary import DEFAULT_DICTIONARY
    from partgrasp_drake.sim.evaluate import Protocol, evaluate

    lines += ["## Sensor noise", "",
              f"`partgrasp evaluate --objects examples/novel/objects.yaml --camera random "
              f"--pad-friction 0.5 --depth-noise S --dropout F --trials-per-object {trials}` "
              "(default dictionary, seed 0: the same placements and cameras for every noise "
              "level).", "", "| depth noise σ | dropout | easy | hard | irregular | all |",
              "|---|---|---|---|---|---|"]
    res = []
    for sigma, drop in NOISE:
        tag = f"noise_{sigma * 1000:g}mm_{drop * 100:g}pct"
        sm = evaluate(DEFAULT_DICTIONARY, NOVEL, trials, 0, "part", OUT / f"{tag}.jsonl",
                      resume=True, workers=workers,
                      protocol=Protocol(camera="random", pad_friction=0.5, depth_noise=sigma,
                                        dropout=drop))
        res.append((sigma, drop, sm))
        g = sm["per_group"]
        cells = [g.get(k) for k in ("easy", "hard", "irregular")] + [sm]
        lines.append(f"| {sigma * 1000:g} mm | {drop * 100:g} % | "
                     + " | ".join("–" if x is None else
                                  pct(x["successes"], x["trials"], *x["wilson_95"])
                                  for x in cells) + " |")
    base = res[0][2]["success_rate"]
    target = next(sm for sg, dr, sm in res if (sg, dr) == (0.002, 0.05))["success_rate"]
    ratio = target / base if base else float("nan")
    lines += ["", f"At σ = 2 mm with 5 % dropout the planner keeps {100 * ratio:.0f} % of its "
              f"noise-free success (target ≥ 85 %: {'met' if ratio >= 0.85 else 'NOT met'}).",
              ""]
    fig, ax = plt.subplots(figsize=(6, 3.6))
    series = {"dropout 5 % (σ = 0: none)": [res[0]] + [r for r in res if r[1] == 0.05],
              "dropout 20 %": [r for r in res if r[1] == 0.20]}
    for (label, pts), marker in zip(series.items(), ("o", "s")):
        xs = [1000 * sg for sg, _, _ in pts]
        ys = [100 * sm["success_rate"] for _, _, sm in pts]
        err = [[100 * (sm["success_rate"] - sm["wilson_95"][0]) for _, _, sm in pts],
               [100 * (sm["wilson_95"][1] - sm["success_rate"]) for _, _, sm in pts]]
        ax.errorbar(xs, ys, yerr=err, marker=marker, capsize=3, label=label)
    ax.set_xlabel("depth noise σ (mm)")
    ax.set_ylabel("success (%), 95 % interval")
    ax.set_ylim(0, 105)
    ax.legend(fontsize=8)
    ax.set_title("Default dictionary, random camera, pads at μ = 0.5", fontsize=9)
    fig.savefig(FIGS / "noise.png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    lines += ["![Success against sensor noise](figures/noise.png)", ""]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=10, help="trials per novel object")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--noise-trials", type=int, default=5,
                    help="trials per novel object and noise level")
    ap.add_argument("--no-check", action="store_true",
                    help="do not require the shipped dictionary to equal the one learned now")
    args = ap.parse_args(argv)
    lines = ["# Results", "",
             "Regenerated by `make results` (`docs/make_results.py`) on this project's "
             "2-core machine. Every rate has its 95 % Wilson interval.", ""]
    library_section(lines)
    learning_section(lines, not args.no_check)
    success_section(lines, args.trials, args.workers)
    noise_section(lines, args.noise_trials, args.workers)
    from partgrasp_drake._io import write_text_atomic
    write_text_atomic(DOCS / "results.md", "\n".join(lines) + "\n")
    print(f"wrote {DOCS / 'results.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
