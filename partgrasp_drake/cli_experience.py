"""The ``partgrasp`` subcommands of learning from experience: ``collect-experience``
(``sim.experience``) and ``train-ranker`` (``plan.ranker``); ``cli`` registers them."""

from __future__ import annotations

import json

from .cli_args import add_trial_run_args


def add_collect_experience(sub):
    p = sub.add_parser(
        "collect-experience", help="execute every generator's grasps on many snapshots",
        description="Per snapshot (random placement, camera and pad friction in 0.3-1.0) the "
                    "grasps of every generator that pass the filter are ranked, and the "
                    "--candidates best distinct ones, taken in turn from each generator, are "
                    "executed from the same initial state; one Parquet row per executed grasp "
                    "with its features and outcome, in the folder -o (resumable).")
    p.add_argument("--objects", required=True, metavar="OBJECTS.yaml",
                   help="the objects (the evaluate format; e.g. make-objects' objects.yaml)")
    p.add_argument("--snapshots-per-object", type=int, required=True, metavar="N")
    p.add_argument("--candidates", type=int, required=True, metavar="K",
                   help="grasps executed per snapshot")
    p.add_argument("-o", "--output", required=True, metavar="EXPERIENCE",
                   help="the experience folder (Parquet parts and _manifest.json)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--dictionary", metavar="DICT.npz",
                   help="the part dictionary (default: the one shipped with the package)")
    p.add_argument("--depth-noise-max", type=float, default=0.0, metavar="M",
                   help="per object, Gaussian depth noise drawn uniformly in [0, M] metres "
                        "(default 0: none)")
    p.add_argument("--dropout-max", type=float, default=0.0, metavar="F",
                   help="per object, a fraction of depth pixels without a return drawn "
                        "uniformly in [0, F] (default 0: none)")
    p.add_argument("--object-friction", type=float, nargs=2, metavar=("LO", "HI"),
                   help="per snapshot, the object's friction drawn uniformly in [LO, HI] in "
                        "place of its model's (default: the model's)")
    add_trial_run_args(p, "skip the snapshots already in the folder")
    p.add_argument("--no-progress", action="store_true")
    p.set_defaults(func=_cmd_collect_experience)


def _cmd_collect_experience(args) -> int:
    from .sim.experience import collect_experience

    out = collect_experience(args.objects, args.snapshots_per_object, args.candidates,
                             args.output, seed=args.seed, workers=args.workers,
                             scheduler=args.scheduler, resume=args.resume,
                             dictionary_path=args.dictionary,
                             depth_noise_max=args.depth_noise_max,
                             dropout_max=args.dropout_max,
                             object_friction=args.object_friction,
                             show_progress=not args.no_progress)
    print(json.dumps(out))
    return 0


def add_train_ranker(sub):
    p = sub.add_parser(
        "train-ranker", help="fit a grasp-success model to collected experience",
        description="Fit GraspRanker (gradient-boosted trees, or a logistic regression) to "
                    "the rows of one or more experience folders and save it as an .npz (no "
                    "pickle); with --validation, report how well it predicts there.")
    p.add_argument("experience", nargs="+", metavar="EXPERIENCE")
    p.add_argument("-o", "--output", required=True, metavar="RANKER.npz")
    p.add_argument("--validation", nargs="*", default=[], metavar="EXPERIENCE",
                   help="experience folders to report the fit on (never fitted to)")
    p.add_argument("--kind", choices=["boosting", "logistic"], default="boosting",
                   help="the model (default boosting)")
    p.add_argument("--C", type=float, default=1.0,
                   help="logistic: inverse regularization (default 1)")
    p.add_argument("--trees", type=int, default=200, help="boosting: trees (default 200)")
    p.add_argument("--learning-rate", type=float, default=0.05,
                   help="boosting: shrinkage per tree (default 0.05)")
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(func=_cmd_train_ranker)


def _cmd_train_ranker(args) -> int:
    from .errors import ConfigError
    from ._io import check_output_path
    from .plan.ranker import GraspRanker, ranker_report
    from .sim.experience import experience_xy

    check_output_path(args.output, ".npz")
    for flag, v in (("--C", args.C), ("--learning-rate", args.learning_rate),
                    ("--trees", args.trees)):
        if not v > 0:
            raise ConfigError(f"{flag}: expected > 0, got {v}")
    X, y = experience_xy(args.experience)
    try:
        ranker = GraspRanker(args.kind, C=args.C, max_iter=args.trees,
                             learning_rate=args.learning_rate,
                             random_state=args.seed).fit(X, y)
    except ValueError as e:
        raise ConfigError(str(e)) from None
    report = {"train": ranker_report(ranker, X, y)}
    if args.validation:
        report["validation"] = ranker_report(ranker, *experience_xy(args.validation))
    # The file depends on the training rows and the seed alone: the validation report is
    # printed, not saved, so that reporting on more validation rows changes no ranker.
    ranker.save(args.output, {"experience": [str(e) for e in args.experience],
                              "seed": args.seed, "report": {"train": report["train"]}})
    print(json.dumps(report, indent=1))
    return 0


COMMANDS = [add_collect_experience, add_train_ranker]
