#!/usr/bin/env python3
"""docs/ranker.md and its figures: how the grasp-success model was chosen and how well it
predicts (``make ranker-report``).

Reads the experience (``out/experience/*``: train; ``out/experience-validation/*``:
validation, never fitted to) and writes:

- the model choice: each candidate model fitted to the train rows and scored on the
  validation rows (log loss, Brier score, ROC AUC, and the *pick rate*: per validation
  snapshot, whether the grasp the model ranks first among those executed held);
- a calibration plot (predicted against observed success on validation, in bins);
- a learning curve (validation pick rate and AUC against the number of train rows, train
  objects subsampled whole);
- success by generator and by prototype in the train experience (does each prototype's
  grasp hold?).

    python docs/make_ranker_report.py [--train DIR ...] [--validation DIR ...]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

PAGE = ROOT / "docs" / "ranker.md"
FIGURES = ROOT / "docs" / "figures"
#: label -> GraspRanker parameters; the first is the shipped one's.
MODELS = {
    "boosting (200 trees, 15 leaves, lr 0.05)": dict(kind="boosting"),
    "boosting (100 trees, 8 leaves, lr 0.05)": dict(kind="boosting", max_iter=100,
                                                    max_leaf_nodes=8),
    "boosting (100 trees, 8 leaves, 50 per leaf)": dict(kind="boosting", max_iter=100,
                                                        max_leaf_nodes=8, min_samples_leaf=50),
    "logistic (C = 1)": dict(kind="logistic", C=1.0),
    "logistic (C = 0.1)": dict(kind="logistic", C=0.1),
}
FRACTIONS = (0.1, 0.25, 0.5, 1.0)


def _folders(pattern: str) -> list[str]:
    return sorted(str(p.parent) for p in ROOT.glob(f"{pattern}/_manifest.json"))


def _load(folders):
    """(X, y, table) of experience folders."""
    from partgrasp_drake.sim.experience import experience_xy, read_experience

    X, y = experience_xy(folders)
    return X, y, read_experience(*folders)


def _col(table, name):
    return np.asarray(table[name].to_numpy(zero_copy_only=False))


def pick_rate(p, y, table) -> float:
    """Per snapshot, whether the executed grasp with the highest ``p`` held (mean)."""
    keys = np.char.add(_col(table, "object").astype(str),
                       np.char.add("#", _col(table, "seed").astype(str)))
    held = []
    for k in np.unique(keys):
        i = np.flatnonzero(keys == k)
        held.append(y[i[np.argmax(p[i])]])
    return float(np.mean(held))


def _scores(model, X, y, table) -> dict:
    from sklearn.metrics import brier_score_loss, log_loss, roc_auc_score

    p = model.predict_proba(X)[:, 1]
    return {"log_loss": log_loss(y, p, labels=[False, True]), "brier": brier_score_loss(y, p),
            "auc": roc_auc_score(y, p), "pick": pick_rate(p, y, table)}


def _subsample(table, fraction, seed=0) -> np.ndarray:
    """Row mask keeping ``fraction`` of the objects, whole."""
    names = _col(table, "object").astype(str)
    objects = np.unique(names)
    rng = np.random.default_rng(seed)
    keep = rng.permutation(objects)[:max(2, int(round(fraction * len(objects))))]
    return np.isin(names, keep)


def _calibration_figure(p, y, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from partgrasp_drake.sim.stats import wilson_interval

    edges = np.linspace(0, 1, 11)
    idx = np.clip(np.digitize(p, edges) - 1, 0, 9)
    fig, ax = plt.subplots(figsize=(4.6, 4.2))
    ax.plot([0, 1], [0, 1], color="0.7", lw=1, label="perfect calibration")
    xs, obs, lo, hi, ns = [], [], [], [], []
    for b in range(10):
        m = idx == b
        if m.sum() < 5:
            continue
        k, n = int(y[m].sum()), int(m.sum())
        a, c = wilson_interval(k, n)
        xs.append(p[m].mean()), obs.append(k / n), lo.append(k / n - a), hi.append(c - k / n)
        ns.append(n)
    ax.errorbar(xs, obs, yerr=[lo, hi], fmt="o-", capsize=3, label="observed (95 % Wilson)")
    for x, o, n in zip(xs, obs, ns):
        ax.annotate(str(n), (x, o), textcoords="offset points", xytext=(4, -12), fontsize=7)
    ax.set(xlabel="predicted success", ylabel="observed success", xlim=(0, 1), ylim=(0, 1.02),
           title=title)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _curve_figure(curve, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.2, 3.8))
    for label, pts in curve.items():
        rows = [r for r, _, _ in pts]
        ax.plot(rows, [pk for _, pk, _ in pts], "o-", label=f"{label}: pick rate")
        ax.plot(rows, [a for _, _, a in pts], "s--", alpha=0.6, label=f"{label}: ROC AUC")
    ax.set(xscale="log", xlabel="train rows (executed grasps)", ylabel="on validation",
           title="Learning curve (validation experience)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _by(table, y, key) -> list[tuple]:
    vals = _col(table, key)
    out = []
    for v in np.unique(vals):
        m = vals == v
        out.append((v, int(y[m].sum()), int(m.sum())))
    return sorted(out, key=lambda t: -t[2])


def main(argv=None) -> int:
    from partgrasp_drake._io import write_text_atomic
    from partgrasp_drake.plan.ranker import GraspRanker
    from partgrasp_drake.sim.stats import wilson_interval

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--train", nargs="*", default=None, metavar="DIR")
    ap.add_argument("--validation", nargs="*", default=None, metavar="DIR")
    args = ap.parse_args(argv)
    train = args.train or _folders("out/experience/*")
    val = args.validation or _folders("out/experience-validation/*")
    if not train or not val:
        print("make_ranker_report: needs out/experience/* and out/experience-validation/* "
              "(make experience, make experience-validation)", file=sys.stderr)
        return 2
    Xt, yt, tt = _load(train)
    Xv, yv, tv = _load(val)
    FIGURES.mkdir(parents=True, exist_ok=True)
    rel = lambda p: Path(p).resolve().relative_to(ROOT).as_posix()  # noqa: E731
    lines = ["# The grasp-success model", "",
             "Generated by `docs/make_ranker_report.py` from the experience "
             f"(train: {', '.join(f'`{rel(f)}`' for f in train)}, {len(yt)} executed grasps, "
             f"{100 * yt.mean():.0f} % held; validation: "
             f"{', '.join(f'`{rel(f)}`' for f in val)}, {len(yv)} grasps, "
             f"{100 * yv.mean():.0f} % held; never fitted to).", "",
             "*Pick rate*: per validation snapshot, whether the grasp the model ranks first "
             "among the executed ones held (the oracle picks one that held whenever one "
             f"did: {100 * pick_rate(yv.astype(float), yv, tv):.0f} %; the first "
             "generator's best, as the experience executed them in turn: "
             f"{100 * pick_rate(-_col(tv, 'candidate').astype(float), yv, tv):.0f} %).", "",
             "## Model choice (fitted to train, scored on validation)", "",
             "| model | log loss | Brier | ROC AUC | pick rate |", "|---|---|---|---|---|"]
    fitted, scores = {}, {}
    for label, params in MODELS.items():
        m = GraspRanker(random_state=0, **params).fit(Xt, yt)
        fitted[label] = m
        s = scores[label] = _scores(m, Xv, yv, tv)
        lines.append(f"| {label} | {s['log_loss']:.3f} | {s['brier']:.3f} | {s['auc']:.3f} | "
                     f"{100 * s['pick']:.1f} % |")
    best = next(iter(MODELS))
    p = fitted[best].predict_proba(Xv)[:, 1]
    _calibration_figure(p, yv, FIGURES / "ranker_calibration.png",
                        f"Calibration on validation ({len(yv)} grasps)")
    curve = {}
    for label in (best, "logistic (C = 1)"):
        pts = []
        for f in FRACTIONS:
            keep = _subsample(tt, f)
            m = GraspRanker(random_state=0, **MODELS[label]).fit(Xt[keep], yt[keep])
            s = _scores(m, Xv, yv, tv)
            pts.append((int(keep.sum()), s["pick"], s["auc"]))
        curve[label.split(" (")[0]] = pts
    _curve_figure(curve, FIGURES / "ranker_learning_curve.png")
    by_loss = min(scores, key=lambda k: scores[k]["log_loss"])
    by_auc = max(scores, key=lambda k: scores[k]["auc"])
    lines += ["", "The shipped model is the first row's (`make ranker`), chosen on validation. "
              f"Here the lowest log loss is {by_loss}'s and the highest ROC AUC "
              f"{by_auc}'s; the pick rates hardly separate the models "
              f"({len(set(zip(_col(tv, 'object'), _col(tv, 'snapshot'))))} snapshots).", "",
              "## Calibration", "",
              "![calibration](figures/ranker_calibration.png)", "",
              "## Learning curve", "",
              "Train objects subsampled whole (seed 0); the model refitted each time.", "",
              "| model | " + " | ".join(f"{n} rows" for n, _, _ in curve[best.split(' (')[0]])
              + " |", "|---|" + "---|" * len(FRACTIONS)]
    for label, pts in curve.items():
        lines.append(f"| {label}: pick rate / AUC | "
                     + " | ".join(f"{100 * pk:.1f} % / {a:.3f}" for _, pk, a in pts) + " |")
    lines += ["", "![learning curve](figures/ranker_learning_curve.png)", "",
              "## Success by generator (train experience)", "",
              "| generator | held / executed | rate [95 % Wilson] |", "|---|---|---|"]
    for v, k, n in _by(tt, yt, "method"):
        lo, hi = wilson_interval(k, n)
        lines.append(f"| {v} | {k}/{n} | {100 * k / n:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}] |")
    part = _col(tt, "method").astype(str) == "part"
    lines += ["", "## Success by prototype (the dictionary's parts, train experience)", "",
              "| prototype | held / executed | rate [95 % Wilson] |", "|---|---|---|"]
    rest = [0, 0, 0]
    for v, k, n in _by(tt.filter(part), yt[part], "prototype"):
        if n < 5:
            rest = [rest[0] + 1, rest[1] + k, rest[2] + n]
            continue
        lo, hi = wilson_interval(k, n)
        lines.append(f"| {v} | {k}/{n} | {100 * k / n:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}] |")
    if rest[0]:
        lines.append(f"| {rest[0]} others (under 5 grasps each) | {rest[1]}/{rest[2]} | "
                     f"{100 * rest[1] / rest[2]:.0f} % |")
    write_text_atomic(PAGE, "\n".join(lines).rstrip() + "\n")
    print(f"wrote {PAGE}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
