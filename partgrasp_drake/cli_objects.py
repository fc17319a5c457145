"""The ``partgrasp make-objects`` subcommand: a broad distribution of generated objects
(``world.object_families``), split by seed into train and validation, written as Drake
models and an objects file (``world.make_objects``). ``cli`` registers ``COMMANDS``."""

from __future__ import annotations

import sys


def add_make_objects(sub):
    from .world.object_families import FAMILIES

    p = sub.add_parser(
        "make-objects", help="generate graspable objects (train or validation split)",
        description="Draw COUNT objects from the generated families (convex hulls of boxes "
                    "and cylinders, flat slabs, bars, bodies with handles, lidded bodies) "
                    "and write them as Drake models (DIR/models/NAME/NAME.sdf, one convex "
                    "OBJ per part) with DIR/objects.yaml in the evaluate objects format. "
                    "The train and validation splits never share a seed; the same "
                    "parameters give the same files, and an existing DIR made with them is "
                    "left as it is.")
    p.add_argument("--count", type=int, required=True, metavar="N", help="number of objects")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="random seed (default 0)")
    p.add_argument("--split", required=True, choices=["train", "validation"])
    p.add_argument("--families", nargs="+", metavar="FAMILY",
                   help="families to draw, in turn (default all: %s)" % " ".join(FAMILIES))
    p.add_argument("-o", "--output", required=True, metavar="DIR",
                   help="folder to write (must not exist, be empty, or hold this very set)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_make_objects)


def _cmd_make_objects(args) -> int:
    from .world.make_objects import make_objects

    path = make_objects(args.output, args.count, args.seed, args.split, args.families,
                        show_progress=not args.no_progress)
    print(path, file=sys.stdout)
    return 0


COMMANDS = [add_make_objects]
