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
5. Transfer under the hard protocol (random camera, pads at friction 0.5), with and
   without the camera pose: the part planner against every baseline, per group, with
   the hand-designed ceilings (``examples/novel/ceilings.json``).
6. Robustness: the rows that carry the targets on held-out placements and cameras
   (seed 1), and ``part`` at other pad frictions.
7. The paper's Fig. 1 measured (success against ROI scale, on the novel set and on
   training objects), and success against dictionary size and number of demonstrations.
8. Clutter: clearing packed and piled tables of 5 objects, part against antipodal
   (``examples/clutter/objects.yaml``; ``--splice --only clutter`` rewrites just that
   section of the page).

Trial records go to ``out/results/`` and are resumed when present (same parameters
only), so a re-run after an interruption costs only what is missing. What the numbers
mean, written by hand after reading the records, is ``docs/results_notes/<section>.md``,
included after its section's tables (a section run with other numbers should have its
note read again).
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
    from partgrasp_drake.learn.demos import load_demos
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
    from partgrasp_drake.learn.dictionary import DEFAULT_DICTIONARY
    from partgrasp_drake.learn.figures import plot_embedding_by_group, plot_prototypes
    from partgrasp_drake.learn.learning import PartDictionaryLearner

    t0 = time.perf_counter()
    learner = PartDictionaryLearner(random_state=0, progress=True).fit(LIB / "demos.yaml")
    total = time.perf_counter() - t0
    d = learner.dictionary_
    OUT.mkdir(parents=True, exist_ok=True)
    fresh = d.save(OUT / "default_dictionary.npz", compact=True)
    same = fresh.read_bytes() == DEFAULT_DICTIONARY.read_bytes()
    # On another CPU (other OpenBLAS kernels) the rebuild agrees closely, not bit for bit
    # (tests/test_default_dictionary.py); the figures then show the shipped dictionary.
    from sklearn.metrics import adjusted_rand_score

    from partgrasp_drake.learn.dictionary import PartDictionary
    shipped = PartDictionary.load(DEFAULT_DICTIONARY)
    ari = 1.0 if same else adjusted_rand_score(d.labels, shipped.labels)
    if check_shipped and not same and (len(shipped) != len(d) or ari < 0.9):
        sys.exit(f"the shipped default dictionary differs from the one learned now "
                 f"({len(shipped)} against {len(d)} prototypes, adjusted Rand index "
                 f"{ari:.2f}): run `make dictionary`")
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
              + ("byte-identical to this run's." if same else
                 f"not byte-identical to this run's: {len(shipped)} prototypes against "
                 f"{k}, the clusters agreeing to an adjusted Rand index of {ari:.2f} "
                 "(OpenBLAS picks its kernels per processor, and the k-means of the "
                 "normalized cut settles slightly differently from an embedding 1e-12 "
                 "away). The figures below show the shipped dictionary, the one the "
                 "planners use."), ""]
    if not same:
        d = shipped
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
    from partgrasp_drake.learn.learning import PartDictionaryLearner
    from partgrasp_drake.sim.evaluate import evaluate

    poc = PartDictionaryLearner(random_state=0).fit(ROOT / "examples/poc/demos.yaml")
    poc_path = poc.dictionary_.save(OUT / "poc.npz")
    from partgrasp_drake.learn.dictionary import DEFAULT_DICTIONARY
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


def _errbar(ax, xs, sms, label, marker="o"):
    """Success rates (summaries with ``success_rate`` and ``wilson_95``) against ``xs``,
    in per cent, with their 95 % intervals as error bars."""
    ys = [100 * s["success_rate"] for s in sms]
    err = [[100 * (s["success_rate"] - s["wilson_95"][0]) for s in sms],
           [100 * (s["wilson_95"][1] - s["success_rate"]) for s in sms]]
    ax.errorbar(xs, ys, yerr=err, marker=marker, capsize=3, label=label)


def _rate_plot(series, xlabel: str, title: str, name: str, alt: str) -> list[str]:
    """One plot of success rates, a line per ``(label, xs, summaries, marker)`` of
    ``series``, saved as ``docs/figures/<name>``; the page's lines that show it."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.6))
    for label, xs, sms, marker in series:
        _errbar(ax, xs, sms, label, marker)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("success (%), 95 % interval")
    ax.set_ylim(0, 105)
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=9)
    fig.savefig(FIGS / name, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return [f"![{alt}](figures/{name})", ""]


def noise_section(lines, trials: int, workers: int):
    """Success against depth noise and dropout, with the hard protocol (random camera,
    pads at friction 0.5), the default dictionary."""
    from partgrasp_drake.learn.dictionary import DEFAULT_DICTIONARY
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
    series = {"dropout 5 % (σ = 0: none)": [res[0]] + [r for r in res if r[1] == 0.05],
              "dropout 20 %": [r for r in res if r[1] == 0.20]}
    lines += _rate_plot([(label, [1000 * sg for sg, _, _ in pts], [sm for _, _, sm in pts],
                          marker) for (label, pts), marker in zip(series.items(), "os")],
                        "depth noise σ (mm)",
                        "Default dictionary, random camera, pads at μ = 0.5", "noise.png",
                        "Success against sensor noise")


HARD = dict(camera="random", pad_friction=0.5)
#: The baselines of the transfer table (per-example: every training candidate a template).
BASELINES = ("whole-object", "antipodal", "centroid", "per-example")
TARGETS = {"easy": 0.97, "hard": 0.90, "irregular": 0.90}
LEARNED_ONLY = "learned only"   # row label suffix: the geometric fallback off
#: The fit threshold before the eleventh session's calibration (docs/calibration.md): a row
#: with it beside the default, so that the change is measured in the same tables.
EARLIER = "part, max_score 0.3"
EARLIER_OPTIONS = {"fallback": {"max_score": 0.3}}
#: The paper's method alone (``PlannerConfig.paper()``, ``evaluate --preset paper``).
PAPER = "part, paper"
ABLATIONS = (LEARNED_ONLY, EARLIER, PAPER)


def _rate(s) -> str:
    return pct(s["successes"], s["trials"], *s["wilson_95"])


def _fpfh_available() -> bool:
    from partgrasp_drake.learn.learning import PartDictionaryLearner
    return "dissimilarity" in PartDictionaryLearner().get_params()


def _records(path) -> list[dict]:
    """The trial records of a results file (``sim.results.read_records``: a torn last line
    dropped), any header line left out."""
    from partgrasp_drake.sim.results import read_records
    return [r for r in read_records(path) if "object" in r]


def _chosen_generators(paths, labels, groups) -> list[str]:
    """Lines of a table: for the planners ``labels``, which generator proposed the grasp
    that was executed (``chosen_method`` of the trial records), and how often it worked."""
    out = ["", "Which generator proposed the executed grasp (the template planners add "
           "the geometric ones when no template fits well or the best grasp levers > 5 cm), "
           "successes / trials:", "",
           "| planner | generator | " + " | ".join(groups) + " | all |",
           "|---|---|" + "---|" * (len(groups) + 1)]
    for label in labels:
        rows = _records(paths[label])
        for m in sorted({r.get("chosen_method") or "none" for r in rows}):
            sel = [r for r in rows if (r.get("chosen_method") or "none") == m]

            def cell(rs):
                return f"{sum(r['success'] for r in rs)}/{len(rs)}" if rs else "–"
            out.append(f"| {label} | {m} | " + " | ".join(
                cell([r for r in sel if r["group"] == g]) for g in groups)
                + f" | {cell(sel)} |")
    return out


def _paired(path_a, path_b, group: str = "hard") -> tuple[int, int, float]:
    """Trials of ``group`` only A holds, only B holds, and the two-sided sign test's p."""
    from scipy.stats import binomtest

    def load(p):
        return {(r["object"], r["trial"]): r["success"] for r in _records(p)
                if r["group"] == group}
    a, b = load(path_a), load(path_b)
    keys = a.keys() & b.keys()
    only_a = sum(a[k] and not b[k] for k in keys)
    only_b = sum(b[k] and not a[k] for k in keys)
    n = only_a + only_b
    return only_a, only_b, (binomtest(only_a, n).pvalue if n else 1.0)


def _gains(path_new, path_old, groups) -> str:
    """Per group, the trials only the new run held and only the old one held."""
    parts = []
    for g in groups:
        new, old, p = _paired(path_new, path_old, g)
        parts.append(f"{g} +{new} / −{old}")
    return "; ".join(parts)


def _paired_claim(paths, res) -> list[str]:
    """The part-only group, part against whole-object, paired trial by trial, with the
    geometric fallback and with the dictionaries alone."""
    out = []
    for suffix, what in (("", "as planned (geometric fallback on)"),
                         (f", {LEARNED_ONLY}", "with the dictionaries alone "
                                               "(`fallback.methods: []` for both)")):
        a, b = f"part{suffix}", f"whole-object{suffix}"
        if a in paths and b in paths and "hard" in res[a]["per_group"]:
            only_a, only_b, p = _paired(paths[a], paths[b])
            out.append(f"- {what}: `part` {_rate(res[a]['per_group']['hard'])}, "
                       f"`whole-object` {_rate(res[b]['per_group']['hard'])}; only `part` "
                       f"held {only_a} trials, only `whole-object` {only_b} (sign test "
                       f"p = {p:.2f}).")
    return ["", "Paired on the same part-only trials:", ""] + out if out else []


def transfer_section(lines, trials: int, workers: int, baselines=BASELINES,
                     baseline_trials: dict | None = None):
    """Every method under the hard protocol, pose given and blind, per group.

    ``baseline_trials``: trials per object of some rows (label -> N) when not ``trials``."""
    from partgrasp_drake.learn.dictionary import DEFAULT_DICTIONARY
    from partgrasp_drake.sim.evaluate import Protocol, evaluate

    runs = [("part", "part", False, DEFAULT_DICTIONARY), ("part, blind", "part", True,
                                                             DEFAULT_DICTIONARY)]
    runs = [(label, method, blind, path, None) for label, method, blind, path in runs]
    runs += [(m, m, False, DEFAULT_DICTIONARY, None) for m in baselines]
    # The paper's claim with the geometric fallback off for both: the dictionaries alone.
    runs += [(f"{m}, {LEARNED_ONLY}", m, False, DEFAULT_DICTIONARY,
              {"fallback": {"methods": []}}) for m in ("part", "whole-object")]
    runs.append((EARLIER, "part", False, DEFAULT_DICTIONARY, EARLIER_OPTIONS))
    runs.append((PAPER, "part", False, DEFAULT_DICTIONARY, None))
    if _fpfh_available():
        from partgrasp_drake.learn.dictionary import PartDictionary
        from partgrasp_drake.learn.learning import PartDictionaryLearner
        path = OUT / "library_fpfh.npz"
        if not path.exists():  # as many prototypes as the default: sizes compared alike
            PartDictionaryLearner(dissimilarity="fpfh", random_state=0,
                                  n_clusters=len(PartDictionary.load(DEFAULT_DICTIONARY))
                                  ).fit(LIB / "demos.yaml").dictionary_.save(path)
        runs.append(("part (FPFH)", "part", False, path,
                     {"matching": {"dissimilarity": "fpfh"}}))
    res, n_trials, paths = {}, {}, {}
    for label, method, blind, dpath, options in runs:
        tag = "transfer_" + label.replace(" ", "").replace(",", "_").replace("(", "_") \
            .replace(")", "")
        n_trials[label] = n = (baseline_trials or {}).get(label, trials)
        tag += "" if n == trials else f"_{n}"
        paths[label] = OUT / f"{tag}.jsonl"
        res[label] = evaluate(dpath, NOVEL, n, 0, method, paths[label],
                              resume=True, workers=workers,
                              protocol=Protocol(**HARD, blind=blind), planner_options=options,
                              preset="paper" if label == PAPER else "default")
    groups = list(res["part"]["per_group"])
    ceilings = {}
    cpath = NOVEL.parent / "ceilings.json"
    if cpath.exists():
        data = json.loads(cpath.read_text())
        ceilings = data.get("objects", data)
    lines += ["## Transfer under the hard protocol", "",
              f"`partgrasp evaluate --objects examples/novel/objects.yaml --camera random "
              f"--pad-friction 0.5 [--blind] --planner P --trials-per-object N` "
              "(default dictionary unless said, seed 0: the same placements and cameras for "
              "every planner, the first N of them; random camera: azimuth over 360°, "
              "elevation 30–55°, 0.5–0.8 m). Successes, rate, 95 % Wilson interval; N is "
              f"{trials} unless the row says.", "",
              "| planner | N | " + " | ".join(groups) + " | all | plan ms |",
              "|---|---|" + "---|" * (len(groups) + 2)]
    for label, sm in res.items():
        lines.append(f"| {label} | {n_trials[label]} | "
                     + " | ".join(_rate(sm["per_group"][g]) for g in groups)
                     + f" | {_rate(sm)} | {sm['planning_ms_median'] or 0:.0f} |")
    if ceilings:
        obj_group = res["part"]["_object_groups"]
        per_g = {}
        for name, g in obj_group.items():
            c = ceilings.get(name)
            if isinstance(c, dict) and "successes" in c:
                k, n = per_g.get(g, (0, 0))
                per_g[g] = (k + c["successes"], n + c.get("trials", 10))
        lines.append("| *hand-designed ceiling* | 10 | " + " | ".join(
            f"{per_g[g][0]}/{per_g[g][1]}" if g in per_g else "–" for g in groups) + " | | |")
    lines.append("")
    part = res["part"]
    checks = []
    for g, target in TARGETS.items():
        if g in part["per_group"]:
            r = part["per_group"][g]["success_rate"]
            checks.append(f"`{g}` {100 * r:.0f} % (target ≥ {100 * target:.0f} %: "
                          f"{'met' if r >= target else 'NOT met'})")
    if "hard" in res["part, blind"]["per_group"]:
        r = res["part, blind"]["per_group"]["hard"]["success_rate"]
        checks.append(f"blind `hard` {100 * r:.0f} % (target ≥ 80 %: "
                      f"{'met' if r >= 0.8 else 'NOT met'})")
    lines += ["Targets with the camera pose given: " + "; ".join(checks) + ".", ""]
    def held(label, g, n):  # successes of a row on the group's first n trials per object
        return sum(r["success"] for r in _records(paths[label])
                   if r["group"] == g and r["trial"] < n)

    # On the trials both rows ran: a baseline of 5 trials per object is compared with
    # `part`'s first 5 (the same placements and cameras), not with all 10.
    worse = [(label, g) for label in res if label not in ("part", "part, blind", "part (FPFH)")
             and not any(a in label for a in ABLATIONS)
             for g in groups
             if held(label, g, n_trials[label])
             > held("part", g, min(n_trials[label], n_trials["part"]))]
    lines.append("`part` is at least every baseline on every group, on the trials both ran."
                 if not worse else
                 "`part` is below a baseline on: " + ", ".join(f"{g} ({label})"
                                                                for label, g in worse) + ".")
    if "hard" in groups:
        d = 100 * (part["per_group"]["hard"]["success_rate"]
                   - res["whole-object"]["per_group"]["hard"]["success_rate"])
        pe = (f"; `per-example` {_rate(res['per-example']['per_group']['hard'])}"
              if "per-example" in res else "; `per-example` not run in this page's run")
        lines += ["", f"The paper's claim on the part-only group: `part` is {abs(d):.1f} points "
                  f"{'above' if d >= 0 else 'below'} `whole-object` (goal ≥ 10 above: "
                  f"{'met' if d >= 10 else 'NOT met'}){pe}."]
        lines += _paired_claim(paths, res)
    if EARLIER in paths:
        lines += ["", f"The fit threshold against the earlier one (`{EARLIER}`: "
                  "`fallback.max_score` 0.3, the default before the calibration of "
                  "[calibration.md](calibration.md)), paired: "
                  + _gains(paths["part"], paths[EARLIER], groups) + "."]
    lines += ["", "Failures by reason:", ""]
    for label, sm in res.items():
        lines.append(f"- {label}: " + (", ".join(f"{r} {n}" for r, n in
                                                 sorted(sm["failures"].items())) or "none"))
    lines += _chosen_generators(paths, [k for k in ("part", "part, blind", "whole-object",
                                                    "per-example") if k in paths], groups)
    cols = [c for c in ("part", "part, blind", "whole-object", "antipodal") if c in res]
    lines += ["", "Per object:", "",
              "| object | group | " + " | ".join(cols) + " | ceiling |",
              "|---|---|" + "---|" * (len(cols) + 1)]
    for name in part["per_object"]:
        c = ceilings.get(name)
        cs = f"{c['successes']}/{c.get('trials', 10)}" if isinstance(c, dict) and \
            "successes" in c else "–"
        lines.append(f"| {name} | {part['_object_groups'][name]} | "
                     + " | ".join(_rate(res[k]["per_object"][name]) for k in cols)
                     + f" | {cs} |")
    lines.append("")
    (OUT / "transfer_summary.json").write_text(json.dumps(
        {k: {kk: vv for kk, vv in v.items() if not kk.startswith("_")}
         for k, v in res.items()}, indent=1))
    return res


#: Held-out placements and cameras (seed 1): the rows that carry the targets, again.
REPLICATION = (("part", "part", False, None), ("part, blind", "part", True, None),
               ("whole-object", "whole-object", False, None),
               (EARLIER, "part", False, EARLIER_OPTIONS))
#: Pad friction of the simulated gripper for the sensitivity rows (0.5 is the protocol's).
FRICTIONS = (0.3, 0.5, 1.0)


def robustness_section(lines, trials: int, workers: int, transfer: dict | None = None):
    """The transfer rows that carry the targets on placements and cameras none of the
    page's other runs use (seed 1), and ``part`` at other pad frictions (seed 0)."""
    from partgrasp_drake.learn.dictionary import DEFAULT_DICTIONARY
    from partgrasp_drake.sim.evaluate import Protocol, evaluate

    def run(tag, method, seed, options=None, **protocol):
        path = OUT / f"robust_{tag}.jsonl"
        return path, evaluate(DEFAULT_DICTIONARY, NOVEL, trials, seed, method, path,
                              resume=True, workers=workers, protocol=Protocol(**protocol),
                              planner_options=options)

    seed1 = {label: run("seed1_" + label.replace(", ", "_").replace(" ", ""), method, 1,
                        options, **{**HARD, "blind": blind})
             for label, method, blind, options in REPLICATION}
    groups = list(seed1["part"][1]["per_group"])
    lines += ["## Robustness: other placements, other pad friction", "",
              "The rows that carry the targets, run again on placements and cameras that no "
              "other run of this page uses (`--seed 1`, the hard protocol, "
              f"{trials} trials per object), beside the seed-0 rows of the transfer table:",
              "", "| planner | seed | " + " | ".join(groups) + " | all |",
              "|---|---|" + "---|" * (len(groups) + 1)]
    for label, (_, sm) in seed1.items():
        if transfer and label in transfer:
            t = transfer[label]
            lines.append(f"| {label} | 0 | " + " | ".join(_rate(t["per_group"][g])
                                                          for g in groups)
                         + f" | {_rate(t)} |")
        lines.append(f"| {label} | 1 | " + " | ".join(_rate(sm["per_group"][g])
                                                      for g in groups) + f" | {_rate(sm)} |")
    part, whole = seed1["part"], seed1["whole-object"]
    lines.append("")
    if "hard" in groups:
        only_a, only_b, p = _paired(part[0], whole[0])
        d = 100 * (part[1]["per_group"]["hard"]["success_rate"]
                   - whole[1]["per_group"]["hard"]["success_rate"])
        lines += [f"Seed 1, part-only group: `part` {abs(d):.1f} points "
                  f"{'above' if d >= 0 else 'below'} `whole-object`; paired, only `part` "
                  f"held {only_a} trials, only `whole-object` {only_b} (sign test "
                  f"p = {p:.2f}).", ""]
    if EARLIER in seed1:
        lines += [f"Seed 1, the fit threshold against the earlier one (`{EARLIER}`), "
                  "paired: " + _gains(part[0], seed1[EARLIER][0], groups) + ".", ""]
    lines += ["`part` (camera pose given, seed 0) with the gripper's pads and fingers at "
              "other friction in the simulated world (`--pad-friction MU`; the planner is "
              "not told):", "", "| pad friction | " + " | ".join(groups) + " | all |",
              "|---|" + "---|" * (len(groups) + 1)]
    by_mu = {}
    for mu in FRICTIONS:
        if mu == HARD["pad_friction"] and transfer and "part" in transfer:
            by_mu[mu] = transfer["part"]
        else:
            by_mu[mu] = run(f"mu{mu:g}_part", "part", 0, camera="random",
                            pad_friction=mu)[1]
        sm = by_mu[mu]
        lines.append(f"| {mu:g} | " + " | ".join(_rate(sm["per_group"][g]) for g in groups)
                     + f" | {_rate(sm)} |")
    lines.append("")
    lines += _rate_plot([(g, FRICTIONS, [by_mu[mu]["per_group"][g] for mu in FRICTIONS], m)
                         for g, m in zip(groups, "osD^v")],
                        "pad friction μ (simulated world)",
                        "part, default dictionary, random camera, seed 0", "pad_friction.png",
                        "Success against pad friction")


ROI_SCALES = (0.5, 1.0, 2.5)
DICT_SIZES = (10,)
DEMO_FRACTIONS = (0.25,)


def _scaled_rois(scale: float):
    """The default ROIs with their y and z extents (and centres) scaled about G; x stays
    bounded by the opening."""
    from dataclasses import replace as dc_replace

    from partgrasp_drake.learn.parts import load_roi_config

    cfg = load_roi_config()
    types = {}
    for name, t in cfg.grasp_types.items():
        rois = tuple(dc_replace(r, center=(r.center[0], scale * r.center[1],
                                           scale * r.center[2]),
                                half_extents=(r.half_extents[0], scale * r.half_extents[1],
                                              scale * r.half_extents[2])) for r in t.rois)
        types[name] = dc_replace(t, rois=rois)
    return dc_replace(cfg, grasp_types=types)


def _training_objects() -> Path:
    """An objects file of one training object per library family (group ``training``)."""
    from partgrasp_drake.learn.demos import load_demos

    names = {}
    for obj in load_demos(LIB / "demos.yaml").objects:
        names.setdefault(family(obj), obj)
    path = OUT / "training_objects.yaml"
    rows = [f"  - {{name: {n}, model: package://partgrasp_drake/objects/library/{n}.sdf, "
            f"group: training}}" for n in names.values()]
    path.write_text("# one training object per family (make_results.py)\nobjects:\n"
                    + "\n".join(rows) + "\n")
    return path


def curves_section(lines, trials: int, workers: int):
    """Fig. 1 (ROI scale), dictionary size and demonstrations, under the hard protocol."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from partgrasp_drake.learn.demos import load_demos
    from partgrasp_drake.learn.dictionary import DEFAULT_DICTIONARY
    from partgrasp_drake.learn.learning import PartDictionaryLearner
    from partgrasp_drake.sim.evaluate import Protocol, evaluate

    protocol = Protocol(**HARD)
    train = _training_objects()

    def learned(tag, **kw):
        path = OUT / f"curve_{tag}.npz"
        if not path.exists():
            demos = kw.pop("demos", LIB / "demos.yaml")
            PartDictionaryLearner(random_state=0, **kw).fit(demos).dictionary_.save(path)
        return path

    def run(tag, path, objects, method="part", options=None):
        return evaluate(path, objects, trials, 0, method, OUT / f"curve_{tag}.jsonl",
                        resume=True, workers=workers, protocol=protocol,
                        planner_options=options)

    # The dictionaries alone too (no geometric fallback): what the paper's figure is about.
    alone = {"fallback": {"methods": []}}
    roi = []
    for sc in ROI_SCALES:
        path = DEFAULT_DICTIONARY if sc == 1.0 else learned(f"roi{sc:g}", rois=_scaled_rois(sc))
        roi.append((f"{sc:g}×", run(f"roi{sc:g}_novel", path, NOVEL),
                    run(f"roi{sc:g}_train", path, train),
                    run(f"roi{sc:g}_novel_learnedonly", path, NOVEL, options=alone)))
    roi.append(("whole object", run("whole_novel", DEFAULT_DICTIONARY, NOVEL, "whole-object"),
                run("whole_train", DEFAULT_DICTIONARY, train, "whole-object"),
                run("whole_novel_learnedonly", DEFAULT_DICTIONARY, NOVEL, "whole-object",
                    alone)))
    sizes = [(k, run(f"k{k}_novel", learned(f"k{k}", n_clusters=k), NOVEL)) for k in DICT_SIZES]
    from partgrasp_drake.learn.dictionary import PartDictionary
    default_run = roi[ROI_SCALES.index(1.0)][1]  # the default dictionary's point
    sizes.append((len(PartDictionary.load(DEFAULT_DICTIONARY)), default_run))
    demos = load_demos(LIB / "demos.yaml")
    fracs = []
    for f in DEMO_FRACTIONS:
        rng = np.random.default_rng(0)
        keep = sorted(rng.choice(len(demos.grasps), int(f * len(demos.grasps)), replace=False))
        dpath = OUT / f"demos_{f:g}.yaml"
        if not dpath.exists():
            from partgrasp_drake._io import write_text_atomic
            from partgrasp_drake.learn.demos import Demonstrations, dump_demos
            grasps = [demos.grasps[i] for i in keep]
            used = {g.object for g in grasps}
            sub = Demonstrations({k: v for k, v in demos.objects.items() if k in used}, grasps)
            write_text_atomic(dpath, dump_demos(sub, dpath.parent,
                                                f"{len(keep)} of examples/library/demos.yaml "
                                                "(make_results.py, seed 0)"))
        fracs.append((len(keep), run(f"demos{f:g}_novel", learned(f"demos{f:g}", demos=dpath),
                                     NOVEL)))
    fracs.append((len(demos.grasps), default_run))

    lines += ["## The paper's Fig. 1, dictionary size and demonstrations", "",
              f"Hard protocol (random camera, pads at μ = 0.5), {trials} trials per object, "
              "seed 0. ROI scale: the default ROIs (`partgrasp_drake/rois.yaml`) with their "
              "extents along y and z of G (and centres) scaled, x bounded by the opening as "
              "always; each scale learns its own dictionary from the library; the far end is "
              "the whole-object planner. Training objects: one per library family.", "",
              "| ROI scale | novel: easy | novel: hard | novel: irregular | novel: all "
              "| training objects | novel, learned only: hard | novel, learned only: all |",
              "|---|---|---|---|---|---|---|---|"]
    for label, nov, tr, lo in roi:
        g = nov["per_group"]
        lines.append(f"| {label} | " + " | ".join(_rate(g[x]) if x in g else "–"
                                                 for x in ("easy", "hard", "irregular"))
                     + f" | {_rate(nov)} | {_rate(tr)} | "
                     + (_rate(lo["per_group"]["hard"]) if "hard" in lo["per_group"] else "–")
                     + f" | {_rate(lo)} |")
    rates = [100 * n["success_rate"] for _, n, _, _ in roi]
    peak = int(np.argmax(rates))
    shape = ("an inverted U (best at an intermediate scale, as the paper predicts)"
             if 0 < peak < len(rates) - 1 and rates[peak] > max(rates[0], rates[-1])
             else "no inverted U (the paper predicts one: best at intermediate part sizes)")
    best = [roi[k][0] for k, r in enumerate(rates) if r == rates[peak]]
    alone_rates = [100 * lo["success_rate"] for _, _, _, lo in roi]
    alone_peak = int(np.argmax(alone_rates))
    alone_best = [roi[k][0] for k, r in enumerate(alone_rates) if r == alone_rates[alone_peak]]
    lines += ["", f"On the novel set the curve shows {shape}; best at "
              f"{' and '.join(best)}{' (a tie)' if len(best) > 1 else ''} "
              f"({rates[peak]:.0f} %). With the dictionaries alone (`fallback.methods: []`) "
              f"best at {' and '.join(alone_best)} ({alone_rates[alone_peak]:.0f} %). "
              f"Intervals at {trials} trials per object are wide: read differences inside "
              "them as none.", "",
              "| prototypes | novel: all | hard |", "|---|---|---|"]
    for k, sm in sizes:
        lines.append(f"| {k} | {_rate(sm)} | "
                     f"{_rate(sm['per_group']['hard']) if 'hard' in sm['per_group'] else '–'} |")
    lines += ["", "| demonstrations | novel: all | hard |", "|---|---|---|"]
    for n, sm in fracs:
        lines.append(f"| {n} | {_rate(sm)} | "
                     f"{_rate(sm['per_group']['hard']) if 'hard' in sm['per_group'] else '–'} |")
    lines.append("")
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.4))

    xs = list(range(len(roi)))
    _errbar(axes[0], xs, [n for _, n, _, _ in roi], "novel set")
    _errbar(axes[0], xs, [t for _, _, t, _ in roi], "training objects", "s")
    _errbar(axes[0], xs, [lo for _, _, _, lo in roi], "novel, learned only", "^")
    axes[0].set_xticks(xs, [lab for lab, _, _, _ in roi], fontsize=8)
    axes[0].set_xlabel("part size (ROI scale)")
    axes[0].legend(fontsize=8)
    _errbar(axes[1], [k for k, _ in sizes], [s for _, s in sizes], "novel set")
    axes[1].set_xscale("log")
    axes[1].set_xlabel("prototypes in the dictionary")
    _errbar(axes[2], [n for n, _ in fracs], [s for _, s in fracs], "novel set")
    axes[2].set_xlabel("demonstrations used")
    for ax in axes:
        ax.set_ylim(0, 105)
        ax.set_ylabel("success (%), 95 % interval")
    fig.suptitle("Hard protocol: random camera, pads at μ = 0.5", fontsize=9)
    fig.savefig(FIGS / "fig1_curves.png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    lines += ["![Success against part size, dictionary size and demonstrations]"
              "(figures/fig1_curves.png)", ""]


CLUTTER = ROOT / "examples" / "clutter" / "objects.yaml"
CLUTTER_BEGIN, CLUTTER_END = "<!-- clutter:begin -->", "<!-- clutter:end -->"


def clutter_section(lines, scenes, workers: int, screenshot: str | None = None):
    """Clearing cluttered tables (issue 12): packed and pile, part against antipodal.
    ``scenes``: per layout (a mapping), or one count for both."""
    from partgrasp_drake.plan.config import PlannerConfig
    from partgrasp_drake.sim.clutter_eval import evaluate_clutter
    clutter = PlannerConfig.clutter().filtering

    if not isinstance(scenes, dict):
        scenes = {"packed": scenes, "pile": scenes}
    rows = []
    for layout in ("packed", "pile"):
        for method in ("part", "antipodal"):
            out = OUT / f"clutter_{layout}_{method}.jsonl"
            s = evaluate_clutter(CLUTTER, layout, scenes[layout], 5, seed=0, planner=method,
                                 output=out, resume=True, workers=workers)
            rows.append((layout, method, s))
    lines += [CLUTTER_BEGIN, "## Clutter", "",
              f"`partgrasp evaluate-clutter --objects examples/clutter/objects.yaml --layout "
              "packed|pile --scenes N --objects-per-scene 5 --method part|antipodal "
              f"--resume` (seed 0; N = {scenes['packed']} packed, {scenes['pile']} pile scenes): "
              "scenes of 5 objects drawn from the novel set's 20 easy and "
              "irregular objects, in a 30 x 30 cm area; `packed`: upright, side by side, "
              "5-30 mm apart; `pile`: dropped one by one from 20-30 cm in random orientations "
              "into a box around the area, which is then taken away. Per attempt one depth "
              "snapshot from a random camera (azimuth 0-360°, elevation 30-55°, 0.5-0.8 m, "
              "aimed at the area's centre), pads at friction 0.5, the default dictionary; a "
              "scene ends when clear, after 2 failures in a row or when the planner returns "
              "no grasp (such a snapshot executes nothing: it is not an attempt, and is "
              "counted apart, after the failures). Both planners segment the cloud themselves (no labels), plan on the "
              "object with most clearance first (all other points and their unseen space are "
              "obstacles), try last an object where a grasp already failed, and put last the "
              "grasps whose contacts tilt more than "
              f"{clutter.max_contact_angle_deg:.0f}° from the closing "
              "direction or whose pads would be on the object over less than "
              f"{100 * clutter.min_pad_coverage:.0f} % of their "
              "length (`PlannerConfig.clutter()`). Redraws: "
              "draws thrown away, in brackets those that did not come to rest within 2 s or "
              "lost an object off the table (the others did not fit the area).", "",
              "| layout | planner | scenes | attempts | grasp success | declutter | failures "
              "| redraws (unsettled) | plan ms (median) |", "|---|---|---|---|---|---|---|---|---|"]
    for layout, method, s in rows:
        lo, hi = s["grasp_success_rate_wilson_95"]
        dlo, dhi = s["declutter_rate_wilson_95"]
        fails = ", ".join(f"{k} {v}" for k, v in sorted(s["failures"].items(),
                                                        key=lambda kv: -kv[1]))
        if s["no_grasp"]:
            fails = "; ".join(x for x in (fails, f"no grasp found {s['no_grasp']}") if x)
        ms = "-" if s["planning_ms_median"] is None else f"{s['planning_ms_median']:.0f}"
        lines.append(
            f"| {layout} | {method} | {s['scenes']} | {s['attempts']} | "
            f"{s['successes']}/{s['attempts']} ({100 * s['grasp_success_rate']:.0f} %, "
            f"[{100 * lo:.0f}, {100 * hi:.0f}]) | {s['objects_removed']}/{s['objects']} "
            f"({100 * s['declutter_rate']:.0f} %, [{100 * dlo:.0f}, {100 * dhi:.0f}]) | "
            f"{fails or '-'} | {s['redraws']} ({s['redraws_unsettled']}) | {ms} |")
    targets = {"packed": (0.90, 0.90), "pile": (0.75, 0.65)}
    verdicts = []
    for layout, method, s in rows:
        if method != "part":
            continue
        ts, td = targets[layout]
        met = {True: "met", False: "NOT met"}
        verdicts.append(f"`{layout}` success {100 * s['grasp_success_rate']:.0f} % (target "
                        f"≥ {100 * ts:.0f} %: {met[s['grasp_success_rate'] >= ts]}), declutter "
                        f"{100 * s['declutter_rate']:.0f} % (target ≥ {100 * td:.0f} %: "
                        f"{met[s['declutter_rate'] >= td]})")
    lines += ["", "Targets (part): " + "; ".join(verdicts) + ". For reference, single-view "
              "figures in simulation from the literature (other objects, grippers and "
              "simulators): VGN 74.5 / 79.2 % (packed), 60.7 / 44.0 % (pile); GIGA-HR "
              "87.9 / 86.0 % and 69.8 / 51.1 %.", ""]
    if screenshot:
        lines += [f"![A packed scene being cleared (partgrasp demo --clutter)]({screenshot})",
                  "", "*`partgrasp demo --clutter` writes the Meshcat replay of one scene "
                  "being cleared (`clutter.html`, every attempt one after the other); its first "
                  "frame, rendered by headless Chromium: the packed scene before the first "
                  "attempt.*", ""]
    lines += [CLUTTER_END, ""]


def splice(text: str, section: list[str], begin: str, end: str) -> str:
    """``text`` with the block between ``begin`` and ``end`` replaced by ``section`` (or
    ``section`` appended when there is no such block)."""
    block = "\n".join(section).strip("\n")
    if begin in text and end in text:
        head, rest = text.split(begin, 1)
        return head + block + rest.split(end, 1)[1]
    return text.rstrip("\n") + "\n\n" + block + "\n"


def _add_note(lines: list[str], section: str) -> None:
    """Appends the hand-written reading of a section (``docs/results_notes/<section>.md``),
    if any; inside the clutter block (before its end marker) so that ``--splice`` keeps it."""
    path = DOCS / "results_notes" / f"{section}.md"
    if not path.exists():
        return
    note = [path.read_text().rstrip(), ""]
    if section == "clutter" and CLUTTER_END in lines:
        k = len(lines) - 1 - lines[::-1].index(CLUTTER_END)
        lines[k:k] = note
    else:
        lines += note


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=10, help="trials per novel object")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--noise-trials", type=int, default=5,
                    help="trials per novel object and noise level")
    ap.add_argument("--transfer-trials", type=int, default=10,
                    help="trials per novel object and planner under the hard protocol")
    ap.add_argument("--curve-trials", type=int, default=3,
                    help="trials per object and point of the Fig. 1 / size curves")
    ap.add_argument("--baselines", nargs="*", default=list(BASELINES),
                    help=f"baselines of the transfer table (default: {' '.join(BASELINES)})")
    ap.add_argument("--fewer-trials", nargs="*", default=[], metavar="ROW=N",
                    help="trials per object of some transfer rows, e.g. centroid=5 "
                         "'part (FPFH)'=5 (default: --transfer-trials for all)")
    ap.add_argument("--only", nargs="*", default=None,
                    help="only these sections (library learning success noise transfer "
                         "robustness curves clutter); the others are left out of the "
                         "page")
    ap.add_argument("--clutter-scenes", type=int, default=100,
                    help="scenes per layout and planner of the clutter section")
    ap.add_argument("--clutter-scenes-pile", type=int, default=None,
                    help="pile scenes, when not --clutter-scenes")
    ap.add_argument("--clutter-screenshot", default=None,
                    help="a picture of the clutter replay to show (path relative to docs/)")
    ap.add_argument("--splice", action="store_true",
                    help="with --only clutter: replace only that section of the existing "
                         "docs/results.md")
    ap.add_argument("--no-check", action="store_true",
                    help="do not require the shipped dictionary to equal the one learned now")
    args = ap.parse_args(argv)
    lines = ["# Results", "",
             "Regenerated by `make results` (`docs/make_results.py`) on this project's "
             "2-core machine. Every rate has its 95 % Wilson interval. The current "
             "default planner (the learned ranking) and the arm are measured at the end of "
             "the page ([the learned ranking](#the-learned-ranking-validation-and-the-test-"
             "set-reported-once), [the arm](#the-arm---robot-arm)), with the objects resting "
             "on the hydroelastic table (`systems/table_contact.py`); the sections before it "
             "measure the rules that were the default then, with point contact between the "
             "objects and the table (the trials' records say which: their run parameters "
             "hash the scene).", ""]
    OUT.mkdir(parents=True, exist_ok=True)
    want = (lambda name: args.only is None or name in args.only)
    fewer = {}
    for item in args.fewer_trials:
        label, _, n = item.rpartition("=")
        if not label or not n.isdigit() or int(n) < 1:
            ap.error(f"--fewer-trials: expected ROW=N with N >= 1, got {item!r}")
        fewer[label] = int(n)
    from partgrasp_drake._io import write_text_atomic
    clutter_counts = {"packed": args.clutter_scenes,
                      "pile": args.clutter_scenes_pile or args.clutter_scenes}
    if want("clutter") and args.splice and args.only == ["clutter"]:
        section = []
        clutter_section(section, clutter_counts, args.workers, args.clutter_screenshot)
        _add_note(section, "clutter")
        old = (DOCS / "results.md").read_text()
        write_text_atomic(DOCS / "results.md", splice(old, section, CLUTTER_BEGIN, CLUTTER_END))
        print(f"wrote the clutter section of {DOCS / 'results.md'}")
        return 0
    done = {}  # results a later section reads
    sections = {
        "library": lambda: library_section(lines),
        "learning": lambda: learning_section(lines, not args.no_check),
        "transfer": lambda: done.update(transfer=transfer_section(
            lines, args.transfer_trials, args.workers, tuple(args.baselines), fewer)),
        "robustness": lambda: robustness_section(lines, args.transfer_trials, args.workers,
                                                 done.get("transfer")),
        "curves": lambda: curves_section(lines, args.curve_trials, args.workers),
        "clutter": lambda: clutter_section(lines, clutter_counts, args.workers,
                                           args.clutter_screenshot),
        "success": lambda: success_section(lines, args.trials, args.workers),
        "noise": lambda: noise_section(lines, args.noise_trials, args.workers)}
    for name, run in sections.items():
        if want(name):
            run()
            _add_note(lines, name)
    if (DOCS / "results_earlier.md").exists() and not (want("success") and want("noise")):
        lines += ["Measurements of earlier sessions, on the first novel set: "
                  "[results_earlier.md](results_earlier.md).", ""]
    # The learned ranking's and the arm's sections (docs/make_validation.py --test, from
    # the learned-results marker on) are not this script's: carried over as they are.
    page, kept = DOCS / "results.md", ""
    if page.exists() and "<!-- learned-results:begin -->" in page.read_text():
        old = page.read_text()
        kept = "\n" + old[old.index("<!-- learned-results:begin -->"):]
    write_text_atomic(page, "\n".join(lines) + "\n" + kept)
    print(f"wrote {DOCS / 'results.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
