#!/usr/bin/env python3
"""Distance-matrix benchmark: exact KD-tree reference against the voxel-grid fast path.

Synthetic gripper-frame parts of ~300 points (see partgrasp_drake.synthetic).
For each size N it times the exact reference (up to --exact-max parts) and the
fast path, and measures the fast path's relative error against the exact
values: on all pairs where the exact matrix was computed, otherwise on a
random sample of pairs computed exactly one by one.

    python benchmarks/distance_matrix.py --sizes 100,500,1000,5000 --json out/dm.json

Prints a table; with --json writes {"rows": [...]}, one row per size with the
keys n_parts, exact_s (null where skipped), fast_s, speedup, mean_rel_error,
max_rel_error (plus n_points, voxel_size, n_jobs, error_pairs, error_basis).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from partgrasp_drake import dissimilarity as dm  # noqa: E402
from partgrasp_drake._io import write_json_atomic  # noqa: E402
from partgrasp_drake.synthetic import synthetic_parts  # noqa: E402


def _rel_errors(D_fast, D_exact):
    pos = D_exact > 0
    return np.abs(D_fast - D_exact)[pos] / D_exact[pos]


def bench_size(n, n_points, exact_max, voxel_size, n_jobs, sample_pairs, seed):
    parts = synthetic_parts(n, n_points, seed=seed)
    t = time.perf_counter()
    D_fast = dm.distance_matrix_fast(parts, voxel_size=voxel_size, n_jobs=n_jobs)
    fast_s = time.perf_counter() - t
    exact_s = None
    if n <= exact_max:
        t = time.perf_counter()
        D_exact = dm.distance_matrix_exact(parts)
        exact_s = time.perf_counter() - t
        off = ~np.eye(n, dtype=bool)
        rel = _rel_errors(D_fast[off], D_exact[off])
        basis = "all"
    else:
        rng = np.random.default_rng(seed + 1)
        i, j = rng.integers(0, n, size=(2, sample_pairs))
        keep = i != j
        i, j = i[keep], j[keep]
        exact = np.array([dm.dissimilarity(parts[a], parts[b]) for a, b in zip(i, j)])
        rel = _rel_errors(D_fast[i, j], exact)
        basis = "sampled"
    return {
        "n_parts": n, "n_points": n_points,
        "voxel_size": voxel_size if voxel_size is not None else dm.T_DEFAULT / 5,
        "n_jobs": n_jobs,
        "exact_s": None if exact_s is None else round(exact_s, 3),
        "fast_s": round(fast_s, 3),
        "speedup": None if exact_s is None else round(exact_s / fast_s, 1),
        "mean_rel_error": round(float(rel.mean()), 5),
        "max_rel_error": round(float(rel.max()), 5),
        "error_pairs": int(rel.size), "error_basis": basis,
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="100,500,1000,5000",
                    help="comma-separated numbers of parts (default 100,500,1000,5000)")
    ap.add_argument("--points", type=int, default=300, help="points per part (default 300)")
    ap.add_argument("--exact-max", type=int, default=1000,
                    help="largest N for which the exact matrix is timed (default 1000)")
    ap.add_argument("--voxel-size", type=float, default=None,
                    help="fast-path voxel size in metres (default T/5 = 0.004)")
    ap.add_argument("--jobs", type=int, default=1, help="fast-path joblib workers (default 1)")
    ap.add_argument("--sample-pairs", type=int, default=2000,
                    help="pairs checked exactly where the exact matrix is skipped")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", metavar="PATH", help="also write the rows as JSON")
    args = ap.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",") if s.strip()]
    rows = []
    header = f"{'N':>6} {'exact s':>9} {'fast s':>8} {'speedup':>8} {'mean err':>9} {'max err':>8}  basis"
    print(header)
    print("-" * len(header))
    for n in sizes:
        r = bench_size(n, args.points, args.exact_max, args.voxel_size, args.jobs,
                       args.sample_pairs, args.seed)
        rows.append(r)
        ex = "-" if r["exact_s"] is None else f"{r['exact_s']:.2f}"
        sp = "-" if r["speedup"] is None else f"{r['speedup']:.1f}x"
        print(f"{n:>6} {ex:>9} {r['fast_s']:>8.2f} {sp:>8} {100 * r['mean_rel_error']:>8.2f}% "
              f"{100 * r['max_rel_error']:>7.2f}%  {r['error_basis']} ({r['error_pairs']} pairs)",
              flush=True)
    if args.json:
        write_json_atomic(args.json, {"benchmark": "distance_matrix", "rows": rows})
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
