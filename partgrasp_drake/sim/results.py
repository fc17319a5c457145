"""JSON-lines results of long runs: one complete record per line, resumable, never mixed.

Every record carries ``run``: the parameters that made it (seed, planner,
hashes of the input files and of the planner's and the scene's effective
configurations, ...). ``ResultsFile(path, run, resume)`` refuses
an existing file unless resuming, and refuses to resume a file made with
other parameters, so that two runs are never mixed. A torn last line (the run
was killed mid-write) is dropped; a complete last record without its newline
is kept. Records are appended, flushed and synced one at a time.

``models_sha256`` names the object models a run uses (each model file and the mesh
files it names), so that an edited model is another run too. The ``check_*``
helpers refuse, before any work, an output path that cannot be written or that
is one of the run's inputs.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import re
from pathlib import Path

from .._io import check_output_path
from ..errors import ConfigError

log = logging.getLogger(__name__)


def file_sha256(path) -> str:
    """SHA-256 of a file's bytes (hex), to name an input in ``run``."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


#: The files an SDFormat or URDF model names: SDFormat's ``<uri>`` (meshes, includes) and
#: URDF's ``<mesh filename="...">``.
_REFERENCES = (re.compile(r"<uri>\s*([^<]*?)\s*</uri>"),
               re.compile(r"<mesh\b[^>]*?\bfilename\s*=\s*(?:\"([^\"]*)\"|'([^']*)')"))
_COMMENT = re.compile(r"<!--.*?-->", re.S)


def _referenced_files(model: Path) -> list[tuple[str, Path | None]]:
    """``(reference as written, resolved file or None)`` for each file ``model`` names."""
    from ..world.models import PACKAGE_PREFIX, resolve_uri

    try:
        text = _COMMENT.sub("", model.read_text(errors="replace"))
    except OSError:
        return []
    out = []
    for pattern in _REFERENCES:
        for m in pattern.finditer(text):
            ref = next(g for g in m.groups() if g is not None).strip()
            if not ref:
                continue
            target = ref[len("file://"):] if ref.startswith("file://") else ref
            if "://" in target and not target.startswith(PACKAGE_PREFIX):
                out.append((ref, None))  # model://, another package: named, not hashed
                continue
            try:
                out.append((ref, resolve_uri(target, model.parent)))
            except FileNotFoundError:
                out.append((ref, None))
    return out


def _model_digest(h, model: Path, seen: set, cache: dict) -> None:
    """Feeds ``h`` the bytes' hash of ``model`` and of the files it names (meshes, included
    models, recursively), each under the name the model gives it."""
    def digest(path: Path) -> bytes:
        if path not in cache:
            cache[path] = file_sha256(path) if path.is_file() else "missing"
        return cache[path].encode() + b"\n"

    if model in seen:
        return
    seen.add(model)
    h.update(digest(model))
    for ref, path in _referenced_files(model):
        h.update(f"  {ref}\0".encode())
        if path is None:
            h.update(b"unresolved\n")
        elif path.suffix.lower() in (".sdf", ".urdf"):
            _model_digest(h, path, seen, cache)
        else:
            h.update(digest(path))


def models_sha256(objects) -> str:
    """SHA-256 (hex) of the object models a run uses, to name them in ``run``: each
    object's resolved model file and the files its SDFormat/URDF names (meshes, included
    models), so that a run whose model or mesh was edited is another run.

    ``objects``: ``EvalObject``-like items (``.name``, ``.model``), a mapping name ->
    model path, or model paths. Paths are not hashed, only names and bytes: a checkout
    moved elsewhere still resumes. A missing or unresolvable file is hashed as such (the
    model's loader reports it, with a clear message, when the trial loads it).
    """
    from ..world.models import resolve_uri

    if isinstance(objects, dict):
        items = list(objects.items())
    else:
        items = [(getattr(o, "name", str(o)), getattr(o, "model", o)) for o in objects]
    h, cache = hashlib.sha256(), {}
    for name, model in items:
        h.update(f"{name}\0".encode())
        try:
            path = resolve_uri(model)
        except FileNotFoundError:
            h.update(f"{model}\0unresolved\n".encode())
            continue
        _model_digest(h, Path(path), set(), cache)
    return h.hexdigest()


def same_file(a, b) -> bool:
    """Whether paths ``a`` and ``b`` are one file (the same path, a link to it, a hard
    link); a path that does not exist yet is compared by its resolved form."""
    a, b = Path(a), Path(b)
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
        return a.resolve() == b.resolve()
    except OSError:
        return False


def check_distinct(outputs: dict, inputs: dict | None = None) -> None:
    """Refuses an output that is one of the run's inputs, or another of its outputs
    (``{flag: path}``; ``None`` paths are skipped), before any work."""
    def paths(d):
        return [(f, p) for f, p in (d or {}).items() if isinstance(p, (str, os.PathLike)) and p]

    outputs, inputs = paths(outputs), paths(inputs)
    for i, (flag, path) in enumerate(outputs):
        for other, src in inputs:
            if same_file(path, src):
                raise ConfigError(f"{flag} {path}: is the same file as the input {other} "
                                  f"{src}; writing it would destroy the input (choose another "
                                  "path)")
        for other, out in outputs[i + 1:]:
            if same_file(path, out):
                raise ConfigError(f"{flag} {path}: is the same file as {other} {out}; choose "
                                  "another path")


def check_output_dir(path, files=(), dirs=()) -> Path:
    """Fails now, with one line, if ``path`` cannot be made a writable folder holding
    ``files`` (names of files written in it) and ``dirs`` (names of subfolders)."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ConfigError(f"{path}: is not a directory; expected a folder to write into")
    ancestor = path
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise ConfigError(f"{path}: {ancestor} is not a directory")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise ConfigError(f"{path}: {ancestor} is not writable")
    for name in files:
        check_output_path(path / name)
    for name in dirs:
        check_output_dir(path / name)
    return path


def check_results_path(path, resume: bool = False) -> Path:
    """Fails now, with one line, if the results file ``path`` cannot be written: a
    directory, under a regular file, in a read-only folder, itself read-only, or an
    existing results file without ``resume``."""
    path = check_output_path(path)
    if path.exists():
        if not resume and path.stat().st_size > 0:
            raise ConfigError(f"{path}: results file exists; pass --resume to "
                              "continue it or choose another --output")
        if not os.access(path, os.R_OK | os.W_OK):
            raise ConfigError(f"{path}: is not writable")
    return path


def config_sha256(config) -> str:
    """SHA-256 of a configuration dataclass's fields (nested; Drake's config structs by
    their repr), to name it in ``run``: a run made with other defaults is another run."""
    from dataclasses import asdict

    text = json.dumps(asdict(config), sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()


def read_records(path) -> list[dict]:
    """The records of a results file (a torn last line is dropped with a warning)."""
    path = Path(path)
    if not path.exists():
        return []
    data = path.read_bytes()
    lines = data.split(b"\n")
    out = []
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except (ValueError, RecursionError):  # not JSON, not UTF-8, too deep, too many digits
            if i == len(lines) - 1:  # an interrupted write: that record is simply re-run
                log.warning("%s: dropping an incomplete last line", path)
                continue
            raise ConfigError(f"{path}:{i + 1}: not a JSON line; is this a results file?")
        if not isinstance(record, dict):
            raise ConfigError(f"{path}:{i + 1}: expected a JSON object (a record), "
                              f"got {type(record).__name__}")
        out.append(record)
    return out


def _differences(a: dict, b: dict) -> str:
    keys = sorted(set(a) | set(b))
    return ", ".join(f"{k} {a.get(k)!r} here vs {b.get(k)!r} asked" for k in keys
                     if a.get(k) != b.get(k))


class ResultsFile:
    """Appends records of one run to ``path`` (see the module doc)."""

    def __init__(self, path, run: dict, resume: bool = False):
        self.path, self.run = Path(path), json.loads(json.dumps(run))
        self.records: list[dict] = []
        check_results_path(self.path, resume)  # a bad path fails here, not at the first record
        if self.path.exists() and self.path.stat().st_size > 0:
            self.records = read_records(self.path)
            for i, r in enumerate(self.records):
                if r.get("run") != self.run:
                    if not isinstance(r.get("run"), dict):
                        raise ConfigError(f"{self.path}: record {i + 1} does not say which run "
                                          "made it (no 'run'); start a new --output")
                    raise ConfigError(f"{self.path}: made with other parameters "
                                      f"({_differences(r['run'], self.run)}); "
                                      "start a new --output")
            self._repair_tail()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._sink = None

    def _repair_tail(self) -> None:
        """Ends the file after its last complete record, on a newline."""
        data = self.path.read_bytes()
        if data.endswith(b"\n"):
            return
        cut = data.rfind(b"\n") + 1
        try:
            json.loads(data[cut:])
            complete = True
        except (ValueError, RecursionError):
            complete = False
        with open(self.path, "rb+") as f:
            if complete:
                f.seek(0, os.SEEK_END)
                f.write(b"\n")
            else:
                f.truncate(cut)

    def append(self, record: dict) -> None:
        record = {**record, "run": self.run}
        if self._sink is None:
            self._sink = open(self.path, "a", encoding="utf-8")
        self._sink.write(json.dumps(record) + "\n")
        self._sink.flush()
        os.fsync(self._sink.fileno())
        self.records.append(record)

    def close(self) -> None:
        if self._sink is not None:
            self._sink.close()
            self._sink = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
