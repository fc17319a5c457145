"""Progress of long work: a tqdm bar on a terminal, plain periodic lines otherwise (CI logs).

``progress(total, desc)`` is a context manager yielding an object with
``update(n=1, note="")``. ``initial`` counts work already done (a resumed
run): it shows in the count, not in the rate, so the ETA is that of the work
left at this run's pace.
"""

from __future__ import annotations

import sys
import time
from contextlib import contextmanager


class _Lines:
    """Plain progress lines: at most one every ``every`` seconds, and at the end."""

    def __init__(self, total, desc, initial, stream, every):
        self.total, self.desc, self.n, self.stream, self.every = total, desc, initial, stream, every
        self._start_n, self._t0, self._last = initial, time.perf_counter(), -1e9

    def update(self, n: int = 1, note: str = "") -> None:
        self.n += n
        now = time.perf_counter()
        if now - self._last >= self.every or self.n >= self.total:
            self._last = now
            done = self.n - self._start_n
            elapsed = now - self._t0
            eta = elapsed / done * (self.total - self.n) if done else float("nan")
            print(f"{self.desc}: {self.n}/{self.total} ({elapsed:.0f} s, ~{eta:.0f} s left)"
                  + (f" {note}" if note else ""), file=self.stream, flush=True)


class _Bar:
    def __init__(self, bar):
        self._bar = bar

    def update(self, n: int = 1, note: str = "") -> None:
        if note:
            self._bar.set_postfix_str(note, refresh=False)
        self._bar.update(n)


class _Silent:
    def update(self, n: int = 1, note: str = "") -> None:
        pass


@contextmanager
def progress(total: int, desc: str, initial: int = 0, enabled: bool = True, stream=None,
             every: float = 10.0):
    """A progress reporter for ``total`` steps (see the module doc)."""
    stream = stream or sys.stderr
    if not enabled or total <= 0:
        yield _Silent()
        return
    if getattr(stream, "isatty", lambda: False)():
        from tqdm import tqdm

        with tqdm(total=total, desc=desc, initial=initial, file=stream, unit="it",
                  dynamic_ncols=True) as bar:
            yield _Bar(bar)
    else:
        yield _Lines(total, desc, initial, stream, every)
