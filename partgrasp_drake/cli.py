"""The ``partgrasp`` command line.

Results go to stdout (tables, or one JSON object where a command promises
it); progress and logs go to stderr. Bad input exits with status 2 and a
one-line message naming the file and field at fault.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys

from .cli_args import add_robot_arg, add_trial_run_args, numbers, planner_choices
from .errors import ConfigError, PartGraspError

log = logging.getLogger("partgrasp")


def _setup_logging(verbose: int) -> None:
    level = logging.WARNING - 10 * verbose if verbose else logging.INFO
    logging.basicConfig(level=max(level, logging.DEBUG), stream=sys.stderr,
                        format="%(levelname)s %(name)s: %(message)s")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="partgrasp",
        description="Learn a dictionary of grasp-predicting parts and grasp novel objects in Drake.")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="more log output")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    from .cli_evaluate import COMMANDS as EVALUATION
    from .cli_experience import COMMANDS as EXPERIENCE
    from .cli_objects import COMMANDS as OBJECTS

    for add in _SUBCOMMANDS + EVALUATION + OBJECTS + EXPERIENCE:
        add(sub)
    return parser


# Each entry adds one subcommand (its parser, with set_defaults(func=...)).
_SUBCOMMANDS: list = []


def subcommand(add):
    _SUBCOMMANDS.append(add)
    return add


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    _setup_logging(args.verbose)
    try:
        return int(args.func(args) or 0)
    except PartGraspError as e:
        print(f"partgrasp {args.command}: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("partgrasp: interrupted", file=sys.stderr)
        return 130


# --- learn ----------------------------------------------------------------------------------

@subcommand
def _add_learn(sub):
    p = sub.add_parser(
        "learn", help="learn a part dictionary from demonstrated grasps",
        description="Cut part candidates around the demonstrated grasps, cluster them and "
                    "keep each cluster's central part as a prototype with its grasp. Prints "
                    "the prototypes as a table and writes the dictionary (.npz).")
    p.add_argument("demos", metavar="DEMOS", help="demonstrations file (YAML)")
    p.add_argument("-o", "--output", required=True, metavar="DICT.npz",
                   help="where to write the dictionary")
    p.add_argument("--clusters", default="auto", metavar="auto|K",
                   help="number of prototypes, or 'auto' for the eigengap rule (default)")
    p.add_argument("--figures", metavar="DIR",
                   help="write PNG figures like the paper's Fig. 5c, 7, 8 and 9 into DIR")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--rois", metavar="ROIS.yaml",
                   help="ROI sets per grasp type (default: the packaged rois.yaml)")
    p.add_argument("--spacing", type=float, default=0.004, metavar="M",
                   help="surface sample spacing in metres (default 0.004)")
    p.add_argument("--distance", choices=["auto", "exact", "fast"], default="auto",
                   help="distance-matrix implementation (default auto: exact below 64 parts)")
    p.add_argument("--dissimilarity", choices=["paper", "fpfh"], default="paper",
                   help="what to cluster on: the paper's truncated nearest-point "
                        "dissimilarity (default), or the scale-robust descriptor distance "
                        "(mean FPFH histogram plus global moments, partgrasp_drake.learn.features)")
    p.add_argument("--compact", action="store_true",
                   help="leave the n x n distance matrix out of the file (the planners do not "
                        "need it; the learning figures do)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="compute the distance blocks on this Dask cluster "
                        "(distributed.Client(ADDRESS))")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.set_defaults(func=_cmd_learn)


def _parse_clusters(text: str):
    if text == "auto":
        return "auto"
    try:
        k = int(text)
    except ValueError:
        k = 0
    if k < 1:
        raise ConfigError(f"--clusters: expected 'auto' or a positive integer, got {text!r}")
    return k


def _sqrt_sigma(sigma: float) -> str:
    """sqrt(sigma) for the summary line: whole numbers for the paper's point-count distances,
    three digits for the descriptor distances (of order 0.1)."""
    s = sigma ** 0.5
    return f"{s:.0f}" if s >= 10 else f"{s:.3g}"


def _cmd_learn(args) -> int:
    from .learn.learning import learn_dictionary

    if args.figures:  # -o is checked by learn_dictionary, before any learning too
        from .sim.results import check_output_dir

        check_output_dir(args.figures)
    learner, figures = learn_dictionary(args.demos, args.output, _parse_clusters(args.clusters),
                                        args.figures, args.seed, args.rois, args.spacing,
                                        args.distance, show_progress=not args.no_progress,
                                        compact=args.compact, scheduler=args.scheduler,
                                        dissimilarity=args.dissimilarity)
    d = learner.dictionary_
    t = learner.timings_
    n = len(learner.candidates_)
    print(f"{len(d)} prototypes from {n} part candidates of "
          f"{len(d.grasps)} demonstrated grasps (sqrt(sigma) = {_sqrt_sigma(learner.sigma_)}, "
          f"kernel PCA d = {learner.n_components_}, clusters = "
          f"{'auto -> ' if args.clusters == 'auto' else ''}{learner.n_clusters_}); "
          f"compression {n / len(d):.1f} candidates per prototype")
    print(f"time: candidates {t['candidates']:.1f} s, distance matrix "
          f"{t['distance_matrix']:.1f} s"
          + (f" (descriptors {t['descriptors']:.1f} s)" if "descriptors" in t else "")
          + f", clustering {t['clustering']:.1f} s")
    print()
    print(d.summary_table())
    print()
    print(f"dictionary: {args.output}")
    for f in figures:
        print(f"figure: {f}")
    return 0


# --- simulate -------------------------------------------------------------------------------

@subcommand
def _add_simulate(sub):
    p = sub.add_parser(
        "simulate", help="simulate one grasp in Drake and print its trial record as JSON",
        description="Simulate one grasp of an object on the table and print the trial record "
                    "as one JSON object on stdout.")
    p.add_argument("--object", required=True, metavar="MODEL.sdf",
                   help="object model (SDFormat/URDF file or package://partgrasp_drake/...)")
    p.add_argument("--grasp", metavar='"x y z roll pitch yaw"',
                   help="scripted grasp: the pose X_OG of the gripper frame G in the object "
                        "frame O (metres; degrees, Drake RollPitchYaw); write "
                        "--grasp=\"-0.1 ...\" when it starts with a minus")
    p.add_argument("--width", type=float, default=None, metavar="M",
                   help="pre-grasp opening between the pads in metres (default: fully open)")
    p.add_argument("--object-pose", default=None, metavar='"x y yaw"',
                   help="where the object rests on the table (metres, degrees; default 0 0 0, "
                        "or the --config file's object pose)")
    p.add_argument("--config", metavar="SCENE.yaml",
                   help="scene configuration (the fields of systems.scene.SceneConfig)")
    p.add_argument("--dictionary", metavar="DICT.npz",
                   help="plan the grasp from the camera snapshot with this part dictionary "
                        "(default without --grasp: the dictionary shipped with the package)")
    p.add_argument("--planner", default="part", choices=planner_choices(),
                   help="with --dictionary (or alone for antipodal/centroid): how to plan")
    p.add_argument("--seed", type=int, default=0, help="planner seed (default 0)")
    p.add_argument("--meshcat", action="store_true", help="show the trial live in Meshcat")
    add_robot_arg(p)
    p.add_argument("--record", metavar="FILE.html",
                   help="write a standalone Meshcat HTML replay of the trial")
    p.set_defaults(func=_cmd_simulate)


def _simulate_config(args):
    from .systems.scene import SceneConfig, load_scene_config

    config = load_scene_config(args.config) if args.config else SceneConfig()
    if args.robot is not None:  # else the scene file's (default gantry)
        config.robot = args.robot
    config.object.model = args.object
    if args.object_pose is not None:
        config.object.x, config.object.y, config.object.yaw_deg = numbers(
            args.object_pose, 3, "--object-pose", "x y yaw")
    return config


def _simulate_grasp(args, config) -> dict:
    """The grasp arguments of run_trial: a scripted X_OG, or a planner on the snapshot."""
    from .world.transforms import make_pose

    if args.grasp is not None and args.dictionary is not None:
        raise ConfigError("give either --grasp (a scripted grasp) or --dictionary (a planned "
                          "one), not both")
    if args.grasp is None:  # planned from the snapshot (the default dictionary if none given)
        from .systems.planner import PartGraspPlanner, planner_config_for

        pc = planner_config_for(config, args.planner)
        pc.matching.seed = pc.baselines.seed = args.seed
        return {"grasp_source": PartGraspPlanner(args.dictionary, pc)}
    x, y, z, roll, pitch, yaw = numbers(args.grasp, 6, "--grasp", "x y z roll pitch yaw")
    from .world.gripper import DEFAULT_GRIPPER

    stroke = DEFAULT_GRIPPER.stroke  # the scene's gripper is ours
    if args.width is not None and not 0 <= args.width <= stroke:
        raise ConfigError(f"--width: expected an opening in [0, {stroke}] m, got {args.width}")
    return {"X_OG": make_pose((x, y, z), rpy=[math.radians(a) for a in (roll, pitch, yaw)]),
            "grasp_width": args.width}


def _cmd_simulate(args) -> int:
    from .sim.trial import run_trial

    if args.record:  # written after the trial: checked before it
        from ._io import check_output_path
        from .sim.results import check_distinct

        check_output_path(args.record)
        check_distinct({"--record": args.record}, {"--object": args.object,
                                                   "--config": args.config,
                                                   "--dictionary": args.dictionary})
    config = _simulate_config(args)
    grasp = _simulate_grasp(args, config)
    meshcat = None
    if args.meshcat:
        from pydrake.geometry import Meshcat

        meshcat = Meshcat()
        log.info("Meshcat is at %s", meshcat.web_url())
    result = run_trial(config, **grasp, meshcat=meshcat, live=args.meshcat, record=args.record,
                       realtime_rate=1.0 if args.meshcat else 0.0)
    record = result.to_dict()
    source = grasp.get("grasp_source")
    if source is not None:
        record["plan"] = {**(record.get("plan") or {}), "planner": source.config.method}
    print(json.dumps(record))
    sys.stdout.flush()
    if args.meshcat and sys.stdin.isatty():
        log.info("the replay is in Meshcat at %s; press Enter to exit", meshcat.web_url())
        try:
            input()
        except EOFError:
            pass
    return 0


# --- validate-demos -------------------------------------------------------------------------

@subcommand
def _add_validate(sub):
    p = sub.add_parser(
        "validate-demos", help="execute demonstrated grasps in simulation and keep those that work",
        description="Execute every grasp of DEMOS in the Drake world (object at rest, the grasp "
                    "as given, N trials with small pose noise) and write the grasps whose trials "
                    "all succeed to KEPT.yaml, in the same format. Prints the rejections by "
                    "failure reason. Trial records go to KEPT.yaml.trials.jsonl as they finish; "
                    "--resume continues an interrupted run.")
    p.add_argument("demos", metavar="DEMOS", help="demonstrations file (YAML)")
    p.add_argument("-o", "--output", required=True, metavar="KEPT.yaml",
                   help="where to write the kept demonstrations")
    p.add_argument("--trials", type=int, default=1, metavar="N",
                   help="trials per grasp, each with small pose noise (default 1)")
    p.add_argument("--seed", type=int, default=0, help="seed of the pose noise (default 0)")
    add_trial_run_args(p, "skip trials already in the records")
    p.set_defaults(func=_cmd_validate)


def _cmd_validate(args) -> int:
    from .sim.validate import format_report, validate_demos

    report = validate_demos(args.demos, args.output, trials=args.trials, workers=args.workers,
                            scheduler=args.scheduler, seed=args.seed, resume=args.resume)
    print(format_report(report))
    return 0


if __name__ == "__main__":
    sys.exit(main())
