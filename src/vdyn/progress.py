"""A progress bar on stderr for long runs (``check``, ``snapshot``, sweeps run point by point,
and the phases of one long run: the envelope's rows, then its summary's searches).

Shown only when stderr is a terminal, and only once the run has taken a second: a short run
and any pipe or file get nothing (rich is imported only when the bar appears). The bar is
transient: it is erased when the run ends, so what stays on the terminal is the output.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any, TextIO

#: Seconds a run must have taken before its bar appears
DELAY = 1.0


class Progress:
    """Counts finished items of ``total``; draws a bar on ``stream`` after :data:`DELAY` s."""

    def __init__(self, total: int, label: str, stream: TextIO | None = None, delay: float = DELAY) -> None:
        self.total, self.label, self.delay = total, label, delay
        self.stream = stream if stream is not None else sys.stderr
        self.done = 0
        self._bar: Any = None
        self._task: Any = None
        self._lock = threading.Lock()
        self._timer: threading.Timer | None = None
        try:
            enabled = total > 1 and bool(self.stream.isatty())
        except (AttributeError, ValueError, OSError):
            enabled = False
        if enabled:
            self._timer = threading.Timer(delay, self._show)
            self._timer.daemon = True
            self._timer.start()

    def advance(self, n: int = 1) -> None:
        with self._lock:
            self.done += n
            if self._bar is not None:
                self._bar.update(self._task, completed=self.done)

    def _show(self) -> None:
        with self._lock:
            if self._timer is not None and self.done < self.total:
                self._start()

    def _start(self) -> None:
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeElapsedColumn
        from rich.progress import Progress as Bar

        console = Console(file=self.stream, highlight=False, markup=False, emoji=False)
        self._bar = Bar(
            TextColumn(self.label),
            BarColumn(),
            MofNCompleteColumn(),
            TimeElapsedColumn(),
            console=console,
            transient=True,
        )
        self._bar.start()
        self._task = self._bar.add_task(self.label, total=self.total, completed=self.done)

    def close(self) -> None:
        with self._lock:
            if self._timer is not None:
                self._timer.cancel()
                self._timer = None
            if self._bar is not None:
                self._bar.stop()
                self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def counted(items: Iterable[Any], progress: Progress) -> Iterator[Any]:
    """``items`` as they are, ``progress`` advanced as each is done with (its successor asked for)."""
    for item in items:
        yield item
        progress.advance()


#: Whether a run's own phases may show a bar: only inside :func:`phases_shown` (the CLI's
#: one-off run), never in a library call, a check, a snapshot or a sweep's point (whose own
#: bar counts the runs)
_PHASES: ContextVar[bool] = ContextVar("vdyn_progress_phases", default=False)


@contextmanager
def phases_shown() -> Iterator[None]:
    """Within it, :func:`phases` bars are shown (on a terminal, after :data:`DELAY` s)."""
    token = _PHASES.set(True)
    try:
        yield
    finally:
        _PHASES.reset(token)


def phases(total: int, label: str, stream: TextIO | None = None) -> Progress:
    """A bar of one run's ``total`` phases (advanced as each ends), shown only within
    :func:`phases_shown`; elsewhere it counts and draws nothing."""
    return Progress(total if _PHASES.get() else 0, label, stream, delay=DELAY)
