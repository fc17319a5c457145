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


def learn_dictionary(demos_path, output, clusters="auto", figures=None, seed=0, rois=None,
                     spacing=0.004, distance="auto"):
    """The ``learn`` command as a function: fit, save, and optionally draw the figures."""
    from .dictionary import PartDictionaryLearner
    from .figures import write_learning_figures

    learner = PartDictionaryLearner(rois=rois, spacing=spacing, n_clusters=clusters,
                                    distance=distance, random_state=seed)
    try:
        learner.fit(demos_path)
    except ValueError as e:
        if isinstance(e, PartGraspError):
            raise
        raise ConfigError(f"{demos_path}: {e}") from None
    dictionary = learner.dictionary_
    dictionary.save(output)
    written = write_learning_figures(dictionary, figures) if figures else []
    return learner, written


def _cmd_learn(args) -> int:
    learner, figures = learn_dictionary(args.demos, args.output, _parse_clusters(args.clusters),
                                        args.figures, args.seed, args.rois, args.spacing,
                                        args.distance)
    d = learner.dictionary_
    t = learner.timings_
    print(f"{len(d)} prototypes from {len(learner.candidates_)} part candidates of "
          f"{len(d.grasps)} demonstrated grasps (sqrt(sigma) = {learner.sigma_ ** 0.5:.0f}, "
          f"kernel PCA d = {learner.n_components_}, clusters = "
          f"{'auto -> ' if args.clusters == 'auto' else ''}{learner.n_clusters_})")
    print()
    print(d.summary_table())
    print()
    print(f"dictionary: {args.output}")
    for f in figures:
        print(f"figure: {f}")
    log.info("timings: candidates %.2fs, distance matrix %.2fs, clustering %.2fs",
             t["candidates"], t["distance_matrix"], t["clustering"])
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
    p.add_argument("--meshcat", action="store_true", help="show the trial live in Meshcat")
    p.add_argument("--record", metavar="FILE.html",
                   help="write a standalone Meshcat HTML replay of the trial")
    p.set_defaults(func=_cmd_simulate)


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


def _simulate_grasp(args) -> dict:
    """The grasp arguments of run_trial: a scripted X_OG (issue 4 adds a planner here)."""
    from .transforms import make_pose

    if args.grasp is None:
        raise ConfigError("--grasp is required: give the grasp as \"x y z roll pitch yaw\"")
    x, y, z, roll, pitch, yaw = _numbers(args.grasp, 6, "--grasp", "x y z roll pitch yaw")
    if args.width is not None and not 0 <= args.width <= 0.110:
        raise ConfigError(f"--width: expected an opening in [0, 0.110] m, got {args.width}")
    return {"X_OG": make_pose((x, y, z), rpy=[math.radians(a) for a in (roll, pitch, yaw)]),
            "grasp_width": args.width}


def _cmd_simulate(args) -> int:
    from .sim.trial import run_trial

    config = _simulate_config(args)
    grasp = _simulate_grasp(args)
    meshcat = None
    if args.meshcat:
        from pydrake.geometry import Meshcat

        meshcat = Meshcat()
        log.info("Meshcat is at %s", meshcat.web_url())
    result = run_trial(config, **grasp, meshcat=meshcat, live=args.meshcat, record=args.record,
                       realtime_rate=1.0 if args.meshcat else 0.0)
    print(json.dumps(result.to_dict()))
    sys.stdout.flush()
    if args.meshcat and sys.stdin.isatty():
        log.info("the replay is in Meshcat at %s; press Enter to exit", meshcat.web_url())
        try:
            input()
        except EOFError:
            pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
