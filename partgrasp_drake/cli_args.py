"""Arguments that several ``partgrasp`` subcommands share."""

from __future__ import annotations

import math
import os

from .errors import ConfigError


def planner_choices():
    from .plan.generators import METHODS
    return list(METHODS)


def numbers(text: str, n: int, flag: str, meaning: str) -> list[float]:
    parts = str(text).replace(",", " ").split()
    try:
        values = [float(v) for v in parts]
    except ValueError:
        values = []
    if len(values) != n or not all(map(math.isfinite, values)):
        raise ConfigError(f"{flag}: expected {n} numbers \"{meaning}\", got {text!r}")
    return values


def add_robot_arg(p) -> None:
    """--robot: what carries the gripper (``SceneConfig.robot``)."""
    p.add_argument("--robot", choices=["gantry", "arm"], default=None,
                   help="what carries the gripper: gantry (a floating gripper that reaches "
                        "any pose; the default) or arm (a 7-joint iiwa-14-style arm beside "
                        "the table; the planner keeps only grasps it can reach)")


def add_trial_run_args(p, resume_help: str) -> None:
    """--workers, --scheduler and --resume: how a command of many trials runs."""
    p.add_argument("--workers", type=int, default=1, metavar="W",
                   help="simulation processes (default 1; this machine has %d cores)"
                        % (os.cpu_count() or 1))
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the trials on this Dask cluster (distributed.Client(ADDRESS))")
    p.add_argument("--resume", action="store_true",
                   help=f"continue an interrupted run: {resume_help} (only a run with the "
                        "same parameters)")
