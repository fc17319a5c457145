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


def load_yaml(path: str | os.PathLike, error: type[PartGraspError]) -> Any:
    """``yaml.safe_load`` of a file, with errors that name the file."""
    path = Path(path)
    if not path.is_file():
        raise error(f"{path}: file not found")
    try:
        return yaml.safe_load(path.read_text())
    except yaml.YAMLError as e:
        raise error(f"{path}: not valid YAML: {_yaml_problem(e)}") from None
    except UnicodeDecodeError as e:
        raise error(f"{path}: not a text file ({e.reason} at byte {e.start})") from None
    except RecursionError:
        raise error(f"{path}: not valid YAML: nested too deeply") from None
    except Exception as e:  # noqa: BLE001 - pyyaml's constructors raise ValueError
        # (2001-02-30), AttributeError (!!timestamp nope), ... on bad tagged or typed scalars
        raise error(f"{path}: not valid YAML: {type(e).__name__}: "
                    f"{' '.join(str(e).split())[:200]}") from None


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
