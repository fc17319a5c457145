"""The ``partgrasp`` subcommands that run many trials: ``evaluate``, ``evaluate-clutter``
and ``demo`` (``cli`` registers them)."""

from __future__ import annotations

from pathlib import Path

from .cli_args import add_robot_arg, add_trial_run_args, numbers, planner_choices


# --- evaluate ---------------------------------------------------------------------------------

def _add_evaluate(sub):
    p = sub.add_parser(
        "evaluate", help="grasp every object of a file many times and report success rates",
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
    p.add_argument("--planner", default="part", choices=planner_choices())
    p.add_argument("--ranker", metavar="RANKER.npz",
                   help="the grasp-success model that orders the grasps (train-ranker; "
                        "default: the one shipped with the package)")
    p.add_argument("--preset", default="default",
                   choices=["default", "rules", "clutter", "paper"],
                   help="the planner's settings: default (what PartGraspPlanner() uses: "
                        "every generator proposes, the shipped grasp-success model "
                        "chooses), rules (the hand-set rules that chose before it), "
                        "clutter (what evaluate-clutter uses), paper (the paper's method "
                        "alone: prototypes fitted by the fit cost, collisions filtered)")
    p.add_argument("--output", metavar="RESULTS.jsonl", help="one JSON line per trial")
    p.add_argument("--summary-json", metavar="PATH", help="also write the summary as JSON")
    add_trial_run_args(p, "skip trials already in --output")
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
    p.add_argument("--object-friction", type=float, default=None, metavar="MU",
                   help="friction of the object in the simulated world, in place of its "
                        "model's; the planner is not told (default: the model's)")
    p.add_argument("--depth-noise", type=float, default=0.0, metavar="M",
                   help="Gaussian depth noise, standard deviation in metres (default 0)")
    p.add_argument("--dropout", type=float, default=0.0, metavar="F",
                   help="fraction of depth pixels without a return (default 0)")
    add_robot_arg(p)
    p.set_defaults(func=_cmd_evaluate)


def _cmd_evaluate(args) -> int:
    from .sim.evaluate import Protocol, evaluate, format_summary

    protocol = Protocol(camera=args.camera, blind=args.blind, pad_friction=args.pad_friction,
                        depth_noise=args.depth_noise, dropout=args.dropout,
                        robot=args.robot or "gantry", object_friction=args.object_friction)
    summary = evaluate(args.dictionary, args.objects, args.trials_per_object, args.seed,
                       args.planner, args.output, args.summary_json, args.resume, args.workers,
                       protocol, args.scheduler, preset=args.preset,
                       ranker_path=args.ranker)
    print(format_summary(summary))
    return 0


# --- evaluate-clutter -------------------------------------------------------------------------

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
    p.add_argument("--method", default="part", choices=planner_choices(),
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
    from .sim.evaluate import Protocol, check_evaluation_outputs

    # Every output path, before any scene is drawn (evaluate_clutter writes them at the end
    # of each scene and of the run).
    check_evaluation_outputs(args.output, args.summary_json, args.resume, args.objects,
                             args.dictionary)
    protocol = Protocol(camera=args.camera, pad_friction=args.pad_friction)
    summary = evaluate_clutter(args.objects, args.layout, args.scenes, args.objects_per_scene,
                               args.seed, args.method, args.dictionary, args.output,
                               args.summary_json, args.resume, args.workers, protocol,
                               show_progress=not args.no_progress)
    print(format_clutter_summary(summary))
    return 0


# --- demo -------------------------------------------------------------------------------------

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
    add_robot_arg(p)
    p.set_defaults(func=_cmd_demo)


#: What ``demo --clutter`` writes into its output folder.
CLUTTER_DEMO_FILES = ("clutter.html", "clutter.json")


def _cmd_demo(args) -> int:
    from .sim.demo import run_demo

    if args.clutter:
        if args.robot == "arm":
            from .errors import ConfigError

            raise ConfigError("--robot arm: not with --clutter (the clutter loop runs the "
                              "gantry only)")
        from .sim.clutter_demo import run_clutter_demo
        from .sim.results import check_output_dir

        check_output_dir(args.output, CLUTTER_DEMO_FILES)  # before the scene is run
        print(run_clutter_demo(Path(args.output), args.objects, args.layout, seed=args.seed,
                               dictionary_path=args.dictionary))
        return 0

    summary = run_demo(Path(args.output), args.object,
                       numbers(args.object_pose, 3, "--object-pose", "x y yaw"), args.seed,
                       args.dictionary, robot=args.robot or "gantry")
    print(summary)
    return 0


#: The subcommands this module adds, in ``partgrasp --help`` order.
COMMANDS = [_add_evaluate, _add_evaluate_clutter, _add_demo]
