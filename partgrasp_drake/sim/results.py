"""JSON-lines results of long runs: one complete record per line, resumable, never mixed.

Every record carries ``run``: the parameters that made it (seed, planner,
hashes of the input files and of the planner's and the scene's effective
configurations, ...). ``ResultsFile(path, run, resume)`` refuses
an existing file unless resuming, and refuses to resume a file made with
other parameters, so that two runs are never mixed. A torn last line (the run
was killed mid-write) is dropped; a complete last record without its newline
is kept. Records are appended, flushed and synced one at a time.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
from pathlib import Path

from ..errors import ConfigError

log = logging.getLogger(__name__)


def file_sha256(path) -> str:
    """SHA-256 of a file's bytes (hex), to name an input in ``run``."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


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
        if self.path.exists() and self.path.stat().st_size > 0:
            if not resume:
                raise ConfigError(f"{self.path}: results file exists; pass --resume to "
                                  "continue it or choose another --output")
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
