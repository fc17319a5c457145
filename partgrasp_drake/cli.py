"""The ``partgrasp`` command line.

Results go to stdout (tables, or one JSON object where a command promises
it); progress and logs go to stderr. Bad input exits with status 2 and a
one-line message naming the file and field at fault.
"""

from __future__ import annotations

import argparse
import logging
import sys

from .errors import PartGraspError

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


if __name__ == "__main__":
    sys.exit(main())
