"""Small file helpers: atomic writes and strict YAML/JSON loading."""

from __future__ import annotations

import json
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator

import yaml

from .errors import PartGraspError


@contextmanager
def atomic_path(path: str | os.PathLike, suffix: str = "") -> Iterator[Path]:
    """Yields a temporary path beside ``path``; renames it onto ``path`` on success.

    A reader never sees a half-written file: either the old file or the new
    one. The temporary file is removed if the body raises.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix or ".tmp",
                               dir=path.parent)
    os.close(fd)
    tmp = Path(tmp)
    # mkstemp creates 0600 files; give the result the usual permissions (0666 & ~umask).
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def write_text_atomic(path: str | os.PathLike, text: str) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def write_json_atomic(path: str | os.PathLike, data: Any) -> None:
    write_text_atomic(path, json.dumps(data, indent=2, sort_keys=False) + "\n")


#: Aliases (``*name``) may repeat at most this many values beyond those a YAML document
#: writes out: nested aliases otherwise expand exponentially ("billion laughs": 400 bytes
#: that are 10^9 values once read).
MAX_ALIAS_EXPANSION = 10_000


def load_yaml(path: str | os.PathLike, error: type[PartGraspError]) -> Any:
    """``yaml.safe_load`` of a file, with errors that name the file; aliases bounded
    (``MAX_ALIAS_EXPANSION``)."""
    path = Path(path)
    if not path.is_file():
        raise error(f"{path}: file not found")
    try:
        text = path.read_text()
    except UnicodeDecodeError as e:
        raise error(f"{path}: not a text file ({e.reason} at byte {e.start})") from None
    except OSError as e:
        raise error(f"{path}: cannot read the file: {e.strerror}") from None
    return parse_yaml(text, str(path), error)


def check_yaml(text: str, where: str, error: type[PartGraspError]) -> None:
    """Raises ``error`` (``{where}: ...``, one line) if ``text`` is not YAML or if its
    aliases expand beyond ``MAX_ALIAS_EXPANSION`` values or refer to themselves; tags are
    not interpreted (a Drake scene's ``!FovDegrees`` passes)."""
    parse_yaml(text, where, error, construct=False)


def parse_yaml(text: str, where: str, error: type[PartGraspError], construct: bool = True):
    """``yaml.safe_load(text)`` (with ``construct``; else only parsed and checked), its
    aliases bounded, every error one line ``{where}: ...``."""
    loader = None
    try:
        loader = yaml.SafeLoader(text)  # reads (and checks) the first characters already
        node = loader.get_single_node()
        if node is None:
            return None
        _check_aliases(node, where, error)
        return loader.construct_document(node) if construct else None
    except PartGraspError:
        raise
    except yaml.YAMLError as e:
        raise error(f"{where}: not valid YAML: {_yaml_problem(e)}") from None
    except RecursionError:
        raise error(f"{where}: not valid YAML: nested too deeply") from None
    except Exception as e:  # noqa: BLE001 - pyyaml's constructors raise ValueError
        # (2001-02-30), AttributeError (!!timestamp nope), ... on bad tagged or typed scalars
        raise error(f"{where}: not valid YAML: {type(e).__name__}: "
                    f"{' '.join(str(e).split())[:200]}") from None
    finally:
        if loader is not None:
            loader.dispose()


def _check_aliases(root, where: str, error: type[PartGraspError]) -> None:
    """Counts the values of the composed document ``root`` as written (each node once) and
    as read (an alias's node once per use), in time linear in the written size."""
    size: dict[int, int] = {}     # node id -> values under it, aliases expanded
    open_: set[int] = set()       # nodes whose children are being counted
    stack = [(root, False)]
    while stack:
        node, children_done = stack.pop()
        key = id(node)
        kids = _kids(node)
        if children_done:
            open_.discard(key)
            size[key] = 1 + sum(size[id(k)] for k in kids)
            continue
        if key in size:
            continue
        if key in open_:  # reached again below itself: &x [*x]
            mark = node.start_mark
            raise error(f"{where}: line {mark.line + 1}, column {mark.column + 1}: an alias "
                        "refers to a value that contains it (a recursive YAML alias)")
        open_.add(key)
        stack.append((node, True))
        for k in kids:
            if id(k) in open_:
                mark = k.start_mark
                raise error(f"{where}: line {mark.line + 1}, column {mark.column + 1}: an "
                            "alias refers to a value that contains it (a recursive YAML alias)")
            if id(k) not in size:
                stack.append((k, False))
    extra = size[id(root)] - len(size)
    if extra > MAX_ALIAS_EXPANSION:
        raise error(f"{where}: YAML aliases (*name) repeat {_count(extra)} values, more than "
                    f"{MAX_ALIAS_EXPANSION}: write the values out instead")


def _kids(node) -> list:
    if isinstance(node, yaml.SequenceNode):
        return node.value
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return []


def _count(n: int) -> str:
    return f"{n}" if n < 10 ** 12 else f"about 10^{len(str(n)) - 1}"


def _yaml_problem(e: yaml.YAMLError) -> str:
    """pyyaml's multi-line message as one line: where, then what."""
    mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
    problem = getattr(e, "problem", None) or getattr(e, "context", None)
    if mark is not None and problem:
        context = getattr(e, "context", None)
        what = f"{problem} ({context})" if context and context != problem else problem
        return f"line {mark.line + 1}, column {mark.column + 1}: {what}"
    return " ".join(str(e).split())


def check_output_path(path: str | os.PathLike, suffix: str = "") -> Path:
    """Fails now, with one line, if ``path`` cannot be written as a file (before hours of work):
    not a directory, under a regular file, in a writable folder, with ``suffix``."""
    from .errors import ConfigError

    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"{path}: is a directory; expected a file path")
    if suffix and path.suffix != suffix:
        raise ConfigError(f"{path}: expected a file name ending in {suffix}")
    parent = path.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise ConfigError(f"{path}: {parent} is not a directory")
    if not os.access(parent, os.W_OK):
        raise ConfigError(f"{path}: {parent} is not writable")
    return path
