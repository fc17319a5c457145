#!/usr/bin/env python3
"""Plots of ``planning_latency.py``'s JSON: planning time against the cloud's size and
against the dictionary's size.

    python benchmarks/plot_planning.py RESULTS.json [MORE.json ...] [--before BEFORE.json ...]
                                       [--out DIR]

Writes ``planning_vs_cloud_size.png`` (median time per plan against the raw cloud's
points, at 10 prototypes: the 320x240, 640x480 and 1280x960 snapshots, and the
2-million-point upsampled cloud) and ``planning_vs_dictionary_size.png`` (against the
number of prototypes at 640x480: poc-4 ... poc-16 and the default dictionary) into
``--out`` (default docs/figures). With ``--before``, the same rows of an earlier run are
drawn dashed. Several files (runs of the benchmark at different times: the machine is
shared) are merged row by row, each number the median over the runs; the merged table is
printed as Markdown.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


_KEY = ("object", "resolution", "planner", "dictionary")
_NUMBERS = ("median_ms", "p95_ms", "median_cpu_ms", "peak_traced_mb", "peak_rss_mb")


def merged_rows(paths):
    """The rows of several runs, each number the median over the runs that have it."""
    runs = [json.loads(Path(p).read_text())["rows"] for p in paths]
    out = []
    for row in runs[0]:
        key = tuple(row[k] for k in _KEY)
        same = [r for rows in runs for r in rows if tuple(r[k] for k in _KEY) == key]
        m = dict(row)
        for k in _NUMBERS:
            vals = [r[k] for r in same if r.get(k) is not None]
            m[k] = round(float(np.median(vals)), 2) if vals else row.get(k)
        m["runs"] = len(same)
        out.append(m)
    for m in out:  # the ratios again, of the medians
        if m["resolution"] == "1280x960":
            base = next(r for r in out if r["object"] == m["object"] and r["planner"] == "part"
                        and r["resolution"] == "640x480" and r["dictionary"] == m["dictionary"])
            m["over_640x480"] = round(m["median_ms"] / base["median_ms"], 2)
        if m["planner"] == "antipodal":
            part = next(r for r in out if r["object"] == m["object"]
                        and r["resolution"] == m["resolution"] and r["dictionary"] == "default")
            m["part_over_antipodal"] = round(part["median_ms"] / m["median_ms"], 2)
    return out


def markdown(rows) -> str:
    lines = ["| object | camera | raw points | object points | planner | dictionary | "
             "median ms | p95 ms | CPU ms | ratio |", "|" + "---|" * 10]
    for r in rows:
        ratio = (f"{r['over_640x480']:.2f}x of 640x480" if "over_640x480" in r else
                 f"part/antipodal {r['part_over_antipodal']:.2f}" if "part_over_antipodal" in r
                 else "")
        lines.append(f"| {r['object']} | {r['resolution']} | {r['n_points']} | "
                     f"{r['n_object_points']} | {r['planner']} | {r['dictionary']} | "
                     f"{r['median_ms']:.1f} | {r['p95_ms']:.1f} | "
                     f"{r.get('median_cpu_ms') or float('nan'):.1f} | {ratio} |")
    return "\n".join(lines)


def _rows(paths):
    return [r for r in merged_rows(paths) if r["planner"] == "part"]


def _series(rows, x_key, keep):
    out = {}
    for r in rows:
        if keep(r):
            out.setdefault(r["object"], []).append((r[x_key], r["median_ms"]))
    return {k: sorted(v) for k, v in out.items()}


def _plot(ax, runs, x_key, keep):
    for (label, rows), style in zip(runs, ("-o", "--s")):
        for i, (obj, pts) in enumerate(sorted(_series(rows, x_key, keep).items())):
            xs, ys = zip(*pts)
            ax.plot(xs, ys, style, color=f"C{i}", label=f"{obj} ({label})", markersize=4,
                    alpha=1.0 if style == "-o" else 0.6)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", nargs="+")
    ap.add_argument("--before", nargs="+")
    ap.add_argument("--out", default=str(ROOT / "docs" / "figures"))
    args = ap.parse_args(argv)
    print(markdown(merged_rows(args.results)))
    runs = [("after" if args.before else "median", _rows(args.results))]
    if args.before:
        runs.append(("before", _rows(args.before)))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    _plot(ax, runs, "n_points", lambda r: r["dictionary"] == "poc-10")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("points in the raw cloud")
    ax.set_ylabel("median time per plan (ms)")
    ax.set_title("Planning time against cloud size (10 prototypes)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "planning_vs_cloud_size.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    _plot(ax, runs, "n_prototypes", lambda r: r["resolution"] == "640x480")
    ax.set_xscale("log")
    ax.set_xlabel("prototypes in the dictionary")
    ax.set_ylabel("median time per plan (ms)")
    ax.set_title("Planning time against dictionary size (640x480)")
    ax.set_ylim(bottom=0)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "planning_vs_dictionary_size.png", dpi=120)
    plt.close(fig)
    print(f"wrote {out / 'planning_vs_cloud_size.png'} and {out / 'planning_vs_dictionary_size.png'}")


if __name__ == "__main__":
    main()
