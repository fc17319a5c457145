"""Success rates with 95 % Wilson intervals, per object, per group and overall."""

from __future__ import annotations

import math

import numpy as np


def wilson_interval(successes: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """95 % Wilson score interval of a success rate."""
    if n == 0:
        return (0.0, 1.0)
    p = successes / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (max(0.0, centre - half), min(1.0, centre + half))


def _stats(rows) -> dict:
    n = len(rows)
    k = sum(1 for r in rows if r["success"])
    ms = [r["planning_ms"] for r in rows if r.get("planning_ms") is not None]
    lo, hi = wilson_interval(k, n)
    reasons = {}
    for r in rows:
        if not r["success"]:
            reasons[r["failure_reason"]] = reasons.get(r["failure_reason"], 0) + 1
    # Pushed before closing (the trial went on; see sim.judge): reported beside the rate.
    pushed = sum(1 for r in rows if r.get("pushed_before_close"))
    return {"trials": n, "successes": k, "success_rate": k / n if n else 0.0,
            "wilson_95": [lo, hi], "pushed": pushed, "pushed_share": pushed / n if n else 0.0,
            "planning_ms_median": float(np.median(ms)) if ms else None,
            "planning_ms_mean": float(np.mean(ms)) if ms else None,
            "failures": reasons}


def summarize(rows, planner: str | None = None) -> dict:
    """Overall, per-object and per-group statistics of result rows."""
    summary = {"planner": planner, **_stats(rows)}
    summary["per_object"] = {name: _stats([r for r in rows if r["object"] == name])
                             for name in dict.fromkeys(r["object"] for r in rows)}
    groups = [g for g in dict.fromkeys(r.get("group", "") for r in rows) if g]
    summary["per_group"] = {g: _stats([r for r in rows if r.get("group") == g]) for g in groups}
    return summary


def format_summary(summary) -> str:
    rows = [("object", "group", "success", "rate", "95% interval", "pushed",
             "plan ms (median)")]

    def line(name, group, s):
        lo, hi = s["wilson_95"]
        ms = "-" if s["planning_ms_median"] is None else f"{s['planning_ms_median']:.0f}"
        rows.append((name, group, f"{s['successes']}/{s['trials']}",
                     f"{100 * s['success_rate']:.0f}%", f"[{100 * lo:.0f}, {100 * hi:.0f}]",
                     f"{s.get('pushed', 0)}", ms))

    obj_group = summary.get("_object_groups", {})
    for name, s in summary["per_object"].items():
        line(name, obj_group.get(name, ""), s)
    for g, s in summary.get("per_group", {}).items():
        line(f"[{g}]", g, s)
    line("ALL", "", summary)
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    out = ["  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
    out.insert(1, "  ".join("-" * w for w in widths))
    if summary.get("planner"):
        out.insert(0, f"planner: {summary['planner']}")
    return "\n".join(out)
