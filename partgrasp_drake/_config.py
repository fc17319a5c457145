"""Typed configuration: dataclasses filled from plain mappings (``yaml.safe_load`` output).

``from_mapping(Config, data, where)`` checks every key and value against the
dataclass's annotations and raises ``ConfigError`` (or the ``error`` class
given) naming the offending field
(``scene.cameras[1].fov_y_deg: expected a number, got 'wide'``), so bad input
never surfaces as a ``TypeError`` from deep inside a constructor. Every user
file (scene, planner, demonstrations, ROIs, evaluation objects) goes through it.

Supported annotations: ``bool``, ``int``, ``float`` (finite), ``str``,
``Literal[...]``, ``NonEmptyStr``, ``Numbers(n)`` / ``Vector3`` (a list of n finite numbers,
reported as a whole), fixed-length ``tuple[...]``, ``tuple[X, ...]``, ``list[...]``,
``dict[str or Literal, ...]``, ``X | None`` and nested dataclasses. After filling a
dataclass, its ``validate(where)`` method (if any) may raise ``ValueError``.
"""

from __future__ import annotations

import dataclasses
import math
import reprlib
import types
import typing
from typing import Annotated, Any, Literal, NamedTuple

from .errors import ConfigError, PartGraspError

T = typing.TypeVar("T")


class _NonEmpty:
    """Marker: a string that must not be empty."""


NonEmptyStr = Annotated[str, _NonEmpty]


class _FixedNumbers(NamedTuple):
    n: int


def Numbers(n: int):  # noqa: N802 (reads like a type in annotations)
    """A list of ``n`` finite numbers, as a tuple of floats; errors show the whole list."""
    return Annotated[tuple[(float,) * n], _FixedNumbers(n)]


Vector3 = Numbers(3)


class _Ctx(NamedTuple):
    file: str | None
    error: type[PartGraspError]

    def fail(self, path: str, msg: str):
        raise self.error(f"{self.where(path)}: {msg}")

    def where(self, path: str) -> str:
        if self.file is None:
            return path
        return f"{self.file}: {path}" if path else self.file


def from_mapping(cls: type[T], data: Any, where: str = "", *, file: str | None = None,
                 error: type[PartGraspError] = ConfigError) -> T:
    """An instance of dataclass ``cls`` from ``data`` (a mapping; missing keys take defaults).

    Messages read ``{file}: {where}.field: ...``; ``where`` is the dotted path
    of ``data`` inside the file (empty for the whole file).
    """
    return _dataclass(cls, data, where, _Ctx(file, error))


#: At most this many characters of a value or a name appear in a message.
SHOWN = 80

_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxtuple, _REPR.maxdict = 3, 8, 8, 6
_REPR.maxstring, _REPR.maxother, _REPR.maxlong = SHOWN, SHOWN, 40


def shown(value, limit: int = SHOWN) -> str:
    """``repr(value)`` for a one-line message, cut to at most ``limit`` characters (a long
    list, or one that YAML aliases expanded, is never formatted whole)."""
    try:
        s = _REPR.repr(value)
    except Exception:  # noqa: BLE001 - e.g. an int too long to print
        s = f"<{type(value).__name__}>"
    return s if len(s) <= limit else s[:limit - 3] + "..."


def printable(name) -> str:
    """``name`` as it may appear in a one-line message: itself, or its repr if it holds line
    breaks or other non-printable characters; cut to ``SHOWN`` characters."""
    s = str(name)
    s = s if s.isprintable() else repr(s)
    return s if len(s) <= SHOWN else s[:SHOWN - 3] + "..."


def name_list(items, limit: int = 8) -> str:
    """``a, b, c`` of ``printable`` names; past ``limit``, ``..., and N more``."""
    items = [printable(i) for i in items]
    more = len(items) - limit
    return ", ".join(items[:limit]) + (f", ... and {more} more" if more > 0 else "")


def _child(path: str, name: str) -> str:
    name = printable(name)
    return f"{path}.{name}" if path else name


def _dataclass(cls, data, path, ctx):
    if data is None:
        data = {}
    if not isinstance(data, dict):
        ctx.fail(path, f"expected a mapping of {cls.__name__} fields, got {type(data).__name__}")
    hints = typing.get_type_hints(cls, include_extras=True)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(map(str, data)) - set(fields))
    if unknown:
        ctx.fail(path, f"unknown field(s) {name_list(unknown)} "
                       f"(expected some of: {', '.join(fields)})")
    missing = [n for n, f in fields.items() if n not in data
               and f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING]
    if missing:
        ctx.fail(path, f"missing field(s) {', '.join(missing)}")
    kwargs = {name: _convert(hints[name], value, _child(path, name), ctx)
              for name, value in data.items()}
    try:
        obj = cls(**kwargs)
    except (TypeError, ValueError) as e:
        raise ctx.error(f"{ctx.where(path)}: {e}") from None
    validate = getattr(obj, "validate", None)
    if callable(validate):
        try:
            validate(ctx.where(path))
        except ValueError as e:
            if isinstance(e, PartGraspError):
                raise
            raise ctx.error(str(e)) from None
    return obj


def to_mapping(obj) -> Any:
    """The inverse of ``from_mapping``: plain dicts, lists and numbers (for YAML/JSON)."""
    if dataclasses.is_dataclass(obj):
        return {f.name: to_mapping(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, (list, tuple)):
        return [to_mapping(v) for v in obj]
    if isinstance(obj, dict):
        return {k: to_mapping(v) for k, v in obj.items()}
    return obj


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _is_finite(v) -> bool:
    try:
        return math.isfinite(v)
    except OverflowError:  # an int too large for a float (YAML reads 1e400 as one)
        return False


def _convert(tp, value, path, ctx):
    origin = typing.get_origin(tp)
    if origin is Annotated:
        inner, *marks = typing.get_args(tp)
        for mark in marks:
            if isinstance(mark, _FixedNumbers):
                if (not isinstance(value, (list, tuple)) or len(value) != mark.n
                        or not all(_is_number(v) and _is_finite(v) for v in value)):
                    ctx.fail(path, f"expected a list of {mark.n} finite numbers, "
                                   f"got {shown(value)}")
                return tuple(float(v) for v in value)
        out = _convert(inner, value, path, ctx)
        if _NonEmpty in marks and not out:
            ctx.fail(path, f"expected a non-empty string, got {shown(value)}")
        return out
    if origin in (typing.Union, types.UnionType):
        args = typing.get_args(tp)
        if value is None and type(None) in args:
            return None
        (inner,) = [a for a in args if a is not type(None)]
        return _convert(inner, value, path, ctx)
    if dataclasses.is_dataclass(tp):
        return _dataclass(tp, value, path, ctx)
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, (list, tuple)):
            ctx.fail(path, f"expected a list of {len(args)} values, got {shown(value)}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(args[0], v, f"{path}[{i}]", ctx) for i, v in enumerate(value))
        if len(value) != len(args):
            ctx.fail(path, f"expected {len(args)} values, got {len(value)}")
        return tuple(_convert(a, v, f"{path}[{i}]", ctx)
                     for i, (a, v) in enumerate(zip(args, value)))
    if origin is list:
        (inner,) = typing.get_args(tp)
        if not isinstance(value, (list, tuple)):
            ctx.fail(path, f"expected a list, got {shown(value)}")
        return [_convert(inner, v, f"{path}[{i}]", ctx) for i, v in enumerate(value)]
    if origin is dict:
        key_tp, inner = typing.get_args(tp)
        if not isinstance(value, dict):
            ctx.fail(path, f"expected a mapping, got {shown(value)}")
        for k in value:
            if typing.get_origin(key_tp) is Literal and k not in typing.get_args(key_tp):
                ctx.fail(path, f"unknown key {shown(k)}; expected one of "
                               f"{list(typing.get_args(key_tp))}")
            if key_tp is str and not isinstance(k, str):
                ctx.fail(path, f"expected string keys, got {shown(k)}")
        return {k: _convert(inner, v, _child(path, str(k)), ctx) for k, v in value.items()}
    if origin is Literal:
        options = typing.get_args(tp)
        # A list is unhashable: compare, never look it up.
        if not any(type(value) is type(o) and value == o for o in options):
            ctx.fail(path, f"expected one of {list(options)}, got {shown(value)}")
        return value
    if tp is bool:
        if not isinstance(value, bool):
            ctx.fail(path, f"expected true or false, got {shown(value)}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            ctx.fail(path, f"expected an integer, got {shown(value)}")
        return value
    if tp is float:
        if not _is_number(value):
            ctx.fail(path, f"expected a number, got {shown(value)}")
        if not _is_finite(value):
            ctx.fail(path, f"expected a finite number, got {shown(value)}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            ctx.fail(path, f"expected a string, got {shown(value)}")
        return value
    if tp is Any:
        return value
    raise ConfigError(f"{ctx.where(path)}: unsupported field type {tp}")  # a bug in the dataclass
