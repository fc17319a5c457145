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
import os
import sys
from pathlib import Path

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
    for add in _SUBCOMMANDS:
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
    p.add_argument("--planner", default="part", choices=_planner_choices(),
                   help="with --dictionary (or alone for antipodal/centroid): how to plan")
    p.add_argument("--seed", type=int, default=0, help="planner seed (default 0)")
    p.add_argument("--meshcat", action="store_true", help="show the trial live in Meshcat")
    p.add_argument("--record", metavar="FILE.html",
                   help="write a standalone Meshcat HTML replay of the trial")
    p.set_defaults(func=_cmd_simulate)


def _planner_choices():
    from .plan.generators import METHODS
    return list(METHODS)


def _numbers(text: str, n: int, flag: str, meaning: str) -> list[float]:
    parts = str(text).replace(",", " ").split()
    try:
        values = [float(v) for v in parts]
    except ValueError:
        values = []
    if len(values) != n or not all(map(math.isfinite, values)):
        raise ConfigError(f"{flag}: expected {n} numbers \"{meaning}\", got {text!r}")
    return values


def _simulate_config(args):
    from .systems.scene import SceneConfig, load_scene_config

    config = load_scene_config(args.config) if args.config else SceneConfig()
    config.object.model = args.object
    if args.object_pose is not None:
        config.object.x, config.object.y, config.object.yaw_deg = _numbers(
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
    x, y, z, roll, pitch, yaw = _numbers(args.grasp, 6, "--grasp", "x y z roll pitch yaw")
    from .world.gripper import DEFAULT_GRIPPER

    stroke = DEFAULT_GRIPPER.stroke  # the scene's gripper is ours
    if args.width is not None and not 0 <= args.width <= stroke:
        raise ConfigError(f"--width: expected an opening in [0, {stroke}] m, got {args.width}")
    return {"X_OG": make_pose((x, y, z), rpy=[math.radians(a) for a in (roll, pitch, yaw)]),
            "grasp_width": args.width}


def _cmd_simulate(args) -> int:
    from .sim.trial import run_trial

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


def _add_trial_run_args(p, resume_help: str) -> None:
    """--workers, --scheduler and --resume: how a command of many trials runs."""
    p.add_argument("--workers", type=int, default=1, metavar="W",
                   help="simulation processes (default 1; this machine has %d cores)"
                        % (os.cpu_count() or 1))
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the trials on this Dask cluster (distributed.Client(ADDRESS))")
    p.add_argument("--resume", action="store_true",
                   help=f"continue an interrupted run: {resume_help} (only a run with the "
                        "same parameters)")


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
    _add_trial_run_args(p, "skip trials already in the records")
    p.set_defaults(func=_cmd_validate)


def _cmd_validate(args) -> int:
    from .sim.validate import format_report, validate_demos

    report = validate_demos(args.demos, args.output, trials=args.trials, workers=args.workers,
                            scheduler=args.scheduler, seed=args.seed, resume=args.resume)
    print(format_report(report))
    return 0


# --- evaluate ---------------------------------------------------------------------------------

@subcommand
def _add_evaluate(sub):
    p = sub.add_parser(
        "evaluate", help="grasp novel objects many times and report success rates",
        description="Run seeded grasp trials on every object of OBJECTS.yaml (random position "
                    "within ±4 cm and yaw, one snapshot from the fixed or a random camera), writing one "
                    "JSON line per trial, and print success rates with 95%% Wilson intervals.")
    p.add_argument("--dictionary", metavar="DICT.npz",
                   help="part dictionary of the part, per-example and whole-object planners "
                        "(default: the dictionary shipped with the package)")
    p.add_argument("--objects", required=True, metavar="OBJECTS.yaml",
                   help="objects to grasp: a list of name, model, rest_rpy_deg, group")
    p.add_argument("--trials-per-object", type=int, default=10, metavar="N")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--planner", default="part", choices=_planner_choices())
    p.add_argument("--output", metavar="RESULTS.jsonl", help="one JSON line per trial")
    p.add_argument("--summary-json", metavar="PATH", help="also write the summary as JSON")
    _add_trial_run_args(p, "skip trials already in --output")
    p.add_argument("--camera", choices=["fixed", "random"], default="fixed",
                   help="fixed: the scene's default camera; random: per trial, azimuth over "
                        "360°, elevation 30-55°, 0.5-0.8 m away, aimed at the object "
                        "(default fixed)")
    p.add_argument("--blind", action="store_true",
                   help="do not tell the planner where the camera is (no camera_poses, no "
                        "view points)")
    p.add_argument("--pad-friction", type=float, default=None, metavar="MU",
                   help="friction of the gripper's pads and fingers in the simulated world "
                        "(default: the gripper model's, 1.0)")
    p.add_argument("--depth-noise", type=float, default=0.0, metavar="M",
                   help="Gaussian depth noise, standard deviation in metres (default 0)")
    p.add_argument("--dropout", type=float, default=0.0, metavar="F",
                   help="fraction of depth pixels without a return (default 0)")
    p.set_defaults(func=_cmd_evaluate)


def _cmd_evaluate(args) -> int:
    from .sim.evaluate import Protocol, evaluate, format_summary

    protocol = Protocol(camera=args.camera, blind=args.blind, pad_friction=args.pad_friction,
                        depth_noise=args.depth_noise, dropout=args.dropout)
    summary = evaluate(args.dictionary, args.objects, args.trials_per_object, args.seed,
                       args.planner, args.output, args.summary_json, args.resume, args.workers,
                       protocol, args.scheduler)
    print(format_summary(summary))
    return 0


# --- evaluate-clutter -------------------------------------------------------------------------

@subcommand
def _add_evaluate_clutter(sub):
    p = sub.add_parser(
        "evaluate-clutter", help="clear cluttered tables, one depth view per attempt",
        description="Seeded scenes of several objects (packed side by side, or dropped in a "
                    "pile); per attempt one depth snapshot from a random camera, one planned "
                    "grasp; a lifted object is removed. Prints grasp success and declutter "
                    "rates with 95 %% Wilson intervals; one JSON line per attempt.")
    p.add_argument("--objects", required=True, metavar="OBJECTS.yaml",
                   help="the objects to draw scenes from (the evaluate format)")
    p.add_argument("--layout", required=True, choices=["packed", "pile"])
    p.add_argument("--scenes", type=int, required=True, metavar="N")
    p.add_argument("--objects-per-scene", type=int, required=True, metavar="K")
    p.add_argument("--seed", type=int, default=0, metavar="S")
    p.add_argument("--method", default="part", choices=_planner_choices(),
                   help="the planner (default part; antipodal is the geometric baseline)")
    p.add_argument("--dictionary", metavar="DICT.npz",
                   help="default: the dictionary shipped with the package")
    p.add_argument("--camera", default="random", choices=["fixed", "random"],
                   help="random (default): a new camera pose per attempt")
    p.add_argument("--pad-friction", type=float, default=0.5, metavar="MU",
                   help="friction of the gripper's pads (default 0.5)")
    p.add_argument("--output", metavar="RESULTS.jsonl", help="one JSON line per attempt")
    p.add_argument("--summary-json", metavar="PATH")
    p.add_argument("--resume", action="store_true",
                   help="continue an interrupted run (only one with the same parameters)")
    p.add_argument("--workers", type=int, default=1, metavar="W",
                   help="simulation processes, one scene each (default 1)")
    p.add_argument("--no-progress", action="store_true")
    p.set_defaults(func=_cmd_evaluate_clutter)


def _cmd_evaluate_clutter(args) -> int:
    from .sim.clutter_eval import evaluate_clutter, format_clutter_summary
    from .sim.evaluate import Protocol

    protocol = Protocol(camera=args.camera, pad_friction=args.pad_friction)
    summary = evaluate_clutter(args.objects, args.layout, args.scenes, args.objects_per_scene,
                               args.seed, args.method, args.dictionary, args.output,
                               args.summary_json, args.resume, args.workers, protocol,
                               show_progress=not args.no_progress)
    print(format_clutter_summary(summary))
    return 0


# --- demo -------------------------------------------------------------------------------------

@subcommand
def _add_demo(sub):
    p = sub.add_parser(
        "demo", help="learn the proof-of-concept dictionary, grasp a novel object",
        description="Learn the proof-of-concept dictionary (with figures), then grasp a novel "
                    "object from one depth snapshot with the default dictionary, headless; "
                    "writes everything under OUTPUT.")
    p.add_argument("--output", default="out/demo", metavar="DIR")
    p.add_argument("--object", default="package://partgrasp_drake/objects/novel/table_lamp.sdf",
                   metavar="MODEL.sdf", help="the novel object to grasp")
    p.add_argument("--object-pose", default="0.01 -0.02 30", metavar='"x y yaw"')
    p.add_argument("--dictionary", metavar="DICT.npz",
                   help="grasp with this dictionary (default: the one shipped with the package)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--clutter", action="store_true",
                   help="instead: clear one cluttered table (5 objects) and write its Meshcat "
                        "replay to OUTPUT/clutter.html")
    p.add_argument("--layout", default="packed", choices=["packed", "pile"],
                   help="with --clutter: the scene's layout (default packed)")
    p.add_argument("--objects", metavar="OBJECTS.yaml",
                   help="with --clutter: the objects to draw from (default "
                        "examples/clutter/objects.yaml)")
    p.set_defaults(func=_cmd_demo)


def _cmd_demo(args) -> int:
    from .sim.demo import run_demo

    if args.clutter:
        from .sim.clutter_demo import run_clutter_demo

        print(run_clutter_demo(Path(args.output), args.objects, args.layout, seed=args.seed,
                               dictionary_path=args.dictionary))
        return 0

    summary = run_demo(Path(args.output), args.object,
                       _numbers(args.object_pose, 3, "--object-pose", "x y yaw"), args.seed,
                       args.dictionary)
    print(summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
