#!/usr/bin/env python3
"""Distance-matrix benchmark: exact KD-tree reference against the voxel-grid fast path.

Synthetic gripper-frame parts of ~300 points (see partgrasp_drake.learn.synthetic),
then (unless --no-library) the real part candidates of the training library
(examples/library/demos.yaml, as `partgrasp learn` cuts them).

For each size N it times the fast path and the exact reference (up to
--exact-max parts), and measures the fast path's relative error against the
exact values. Above --exact-columns parts the exact matrix is timed on that
many random columns (one KD-tree each, queried with every point) and scaled by
N / columns, its cost being linear in the columns; the errors are then those
of all pairs among the parts of these columns. Where no exact matrix is timed,
the errors are measured on a random sample of pairs computed exactly one by
one. On the library, the exact time is such a column estimate
(--library-exact-columns), and the row also gives the time of each stage of
the whole `learn` (what `make dictionary` runs: seed 0, --compact), and
whether its dictionary is byte-identical to the shipped one.

    python benchmarks/distance_matrix.py --sizes 100,500,1000,5000 --json out/dm.json
    python benchmarks/distance_matrix.py --exact-columns 0   # whole exact matrices (slow)

Prints a table; with --json writes {"rows": [...], "learn": {...}}, one row
per size with the keys n_parts, exact_s (null where not timed), fast_s,
speedup, mean_rel_error, max_rel_error (plus n_points, voxel_size, n_jobs,
error_pairs, error_basis, and source "synthetic" or "library", exact_basis,
and the CPU seconds exact_cpu_s and fast_cpu_s: on a shared machine the wall
times also hold the other jobs' share of the cores). "warmup_s" is the first
fast-path call of the process (numba import and compiled-kernel cache load, or
compilation on a fresh checkout), not included in any fast_s.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from partgrasp_drake.learn import dissimilarity as dm  # noqa: E402
from partgrasp_drake._io import write_json_atomic  # noqa: E402
from partgrasp_drake.learn.synthetic import synthetic_parts  # noqa: E402

LIBRARY_DEMOS = ROOT / "examples" / "library" / "demos.yaml"


def _rel_errors(D_fast, D_exact):
    pos = D_exact > 0
    return np.abs(D_fast - D_exact)[pos] / D_exact[pos]


def _timed(fn, *a, **kw):
    t, c = time.perf_counter(), time.process_time()
    out = fn(*a, **kw)
    return out, time.perf_counter() - t, time.process_time() - c


def _sampled_errors(parts, D_fast, sample_pairs, rng):
    n = len(parts)
    i, j = rng.integers(0, n, size=(2, sample_pairs))
    keep = i != j
    i, j = i[keep], j[keep]
    exact = np.array([dm.dissimilarity(parts[a], parts[b]) for a, b in zip(i, j)])
    return _rel_errors(D_fast[i, j], exact)


def bench_parts(parts, exact_max, exact_columns, voxel_size, n_jobs, sample_pairs, seed,
                source="synthetic", sampled_errors=False):
    """One row: the fast path on ``parts``, the exact reference (all of it, or some columns).

    ``sampled_errors``: errors on sampled pairs even where exact columns are timed.
    """
    n = len(parts)
    rng = np.random.default_rng(seed + 1)
    D_fast, fast_s, fast_cpu = _timed(dm.distance_matrix_fast, parts, voxel_size=voxel_size,
                                      n_jobs=n_jobs)
    exact_s = exact_cpu = exact_basis = rel = None
    if n <= exact_max and (not exact_columns or n <= exact_columns):
        D_exact, exact_s, exact_cpu = _timed(dm.distance_matrix_exact, parts)
        off = ~np.eye(n, dtype=bool)
        rel = _rel_errors(D_fast[off], D_exact[off])
        basis = exact_basis = "all"
    elif exact_columns and n <= exact_max:
        # S[:, cols] costs one KD-tree per column queried with all N parts' points: linear in
        # the columns. D on the pairs among those parts comes from S[cols, cols] and its transpose.
        cols = np.sort(rng.choice(n, min(exact_columns, n), replace=False))
        offsets = np.cumsum([0] + [len(p) for p in parts[:-1]])
        S, s, c = _timed(dm._exact_columns, np.vstack(parts), offsets,
                         [parts[k] for k in cols], dm.T_DEFAULT)
        exact_s, exact_cpu = s * n / len(cols), c * n / len(cols)
        exact_basis = f"{len(cols)} of {n} columns, scaled"
        if not sampled_errors:
            D_exact = S[cols] + S[cols].T
            off = ~np.eye(len(cols), dtype=bool)
            rel = _rel_errors(D_fast[np.ix_(cols, cols)][off], D_exact[off])
            basis = f"all pairs of {len(cols)} parts"
    if rel is None:
        rel = _sampled_errors(parts, D_fast, sample_pairs, rng)
        basis = "sampled"
    sizes = [len(p) for p in parts]
    row = {
        "source": source,
        "n_parts": n, "n_points": int(round(np.mean(sizes))),
        "voxel_size": voxel_size if voxel_size is not None else dm.T_DEFAULT / 5,
        "n_jobs": n_jobs,
        "exact_s": None if exact_s is None else round(exact_s, 3),
        "fast_s": round(fast_s, 3),
        "speedup": None if exact_s is None else round(exact_s / fast_s, 1),
        "mean_rel_error": round(float(rel.mean()), 5),
        "max_rel_error": round(float(rel.max()), 5),
        "error_pairs": int(rel.size), "error_basis": basis,
        "exact_basis": exact_basis,
        "exact_cpu_s": None if exact_cpu is None else round(exact_cpu, 3),
        "fast_cpu_s": round(fast_cpu, 3),
    }
    if source != "synthetic":
        row["n_points_total"] = int(np.sum(sizes))
    return row


def bench_library(args):
    """learn on the training library (stage times), then a row on its part candidates."""
    from partgrasp_drake.learn.dictionary import DEFAULT_DICTIONARY
    from partgrasp_drake.learn.learning import learn_dictionary

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "library.npz"
        t = time.perf_counter()
        learner, _ = learn_dictionary(LIBRARY_DEMOS, out, seed=0, compact=True)
        total = time.perf_counter() - t
        identical = out.read_bytes() == DEFAULT_DICTIONARY.read_bytes()
    stages = {k: round(v, 2) for k, v in learner.timings_.items()}
    learn = {"demos": str(LIBRARY_DEMOS.relative_to(ROOT)), "n_candidates": len(learner.candidates_),
             "n_prototypes": len(learner.dictionary_), "stages_s": stages,
             "other_s": round(total - sum(learner.timings_.values()), 2),  # loading, saving
             "total_s": round(total, 2), "identical_to_shipped": identical}
    parts = [c.points for c in learner.candidates_]
    # A few exact columns give the time estimate, but no pair in both directions: the errors
    # are measured on sampled pairs.
    row = bench_parts(parts, exact_max=len(parts), exact_columns=args.library_exact_columns,
                      voxel_size=args.voxel_size, n_jobs=args.jobs,
                      sample_pairs=args.sample_pairs, seed=args.seed, source="library",
                      sampled_errors=True)
    return row, learn


def _print_row(r):
    ex = "-" if r["exact_s"] is None else f"{r['exact_s']:.2f}"
    sp = "-" if r["speedup"] is None else f"{r['speedup']:.1f}x"
    exc = "-" if r["exact_cpu_s"] is None else f"{r['exact_cpu_s']:.2f}"
    print(f"{r['source']:>9} {r['n_parts']:>6} {r['n_points']:>5} {ex:>9} {r['fast_s']:>8.2f} "
          f"{sp:>8} {exc:>9} {r['fast_cpu_s']:>8.2f} {100 * r['mean_rel_error']:>8.2f}% "
          f"{100 * r['max_rel_error']:>7.2f}%  {r['error_basis']} ({r['error_pairs']} pairs)"
          + ("" if r["exact_basis"] in (None, "all") else f"; exact: {r['exact_basis']}"),
          flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="100,500,1000,5000",
                    help="comma-separated numbers of parts (default 100,500,1000,5000)")
    ap.add_argument("--points", type=int, default=300, help="points per part (default 300)")
    ap.add_argument("--exact-max", type=int, default=1000,
                    help="largest N for which the exact matrix is timed (default 1000)")
    ap.add_argument("--exact-columns", type=int, default=150,
                    help="above this many parts, time the exact matrix on this many columns and "
                         "scale (default 150; 0: always the whole matrix)")
    ap.add_argument("--voxel-size", type=float, default=None,
                    help="fast-path voxel size in metres (default T/5 = 0.004)")
    ap.add_argument("--jobs", type=int, default=1, help="fast-path joblib workers (default 1)")
    ap.add_argument("--sample-pairs", type=int, default=2000,
                    help="pairs checked exactly where the exact matrix is not computed")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--no-library", dest="library", action="store_false",
                    help="skip the training library (its row and the learn stage times)")
    ap.add_argument("--library-exact-columns", type=int, default=12,
                    help="columns of the library's exact matrix timed for its estimate (default 12)")
    ap.add_argument("--json", metavar="PATH", help="also write the rows as JSON")
    args = ap.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",") if s.strip()]

    # The first fast-path call of a process imports numba and loads the compiled kernels
    # (or compiles them, once per checkout): reported apart, not in any row's time.
    _, warmup_s, _ = _timed(dm.distance_matrix_fast, synthetic_parts(3, 20, seed=args.seed))
    print(f"first fast-path call (numba import, kernel cache load or compile): {warmup_s:.2f} s")
    header = (f"{'source':>9} {'N':>6} {'pts':>5} {'exact s':>9} {'fast s':>8} {'speedup':>8} "
              f"{'exact cpu':>9} {'fast cpu':>8} {'mean err':>9} {'max err':>8}  basis")
    print(header)
    print("-" * len(header))
    rows = []
    for n in sizes:
        r = bench_parts(synthetic_parts(n, args.points, seed=args.seed), args.exact_max,
                        args.exact_columns, args.voxel_size, args.jobs, args.sample_pairs,
                        args.seed)
        rows.append(r)
        _print_row(r)
    learn = None
    if args.library:
        r, learn = bench_library(args)
        rows.append(r)
        _print_row(r)
        st = learn["stages_s"]
        print(f"learn {learn['demos']} ({learn['n_candidates']} candidates -> "
              f"{learn['n_prototypes']} prototypes): "
              + ", ".join(f"{k} {v:.1f} s" for k, v in st.items())
              + f", other {learn['other_s']:.1f} s; total {learn['total_s']:.1f} s; "
              f"byte-identical to the shipped dictionary: {learn['identical_to_shipped']}")
    if args.json:
        write_json_atomic(args.json, {"benchmark": "distance_matrix",
                                      "warmup_s": round(warmup_s, 3), "rows": rows,
                                      "learn": learn})
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
