"""The stages of a registration as its progress lines: ``accord: graph   12.3 ms  info``."""

from __future__ import annotations

import sys
import time
from typing import Callable

from .errors import RegistrationError

__all__ = ["Progress", "print_progress"]

Progress = Callable[[str, float, str], None]
"""A progress callback: ``(stage, seconds, info)``."""


class _Stages:
    """Times the pipeline's stages and reports each to the progress callback."""

    def __init__(self, progress: Progress | None) -> None:
        self.progress = progress
        self.timings: dict[str, float] = {}
        self.start = time.perf_counter()
        self.last = self.start

    def running(self, stage: str, what: str) -> Callable[[float], None] | None:
        """A progress callback for a long stage (``None`` without a progress callback).

        It reports ``stage`` with info ``"N % <what> (running)"`` at most every 5 s.
        """
        report = self.progress
        if report is None:
            return None
        last = [time.perf_counter()]

        def tick(fraction: float) -> None:
            now = time.perf_counter()
            if now - last[0] >= 5.0:
                last[0] = now
                report(stage, now - self.last, f"{100 * fraction:.0f} % {what} (running)")

        return tick

    def done(self, stage: str, info: str, seconds: float | None = None) -> None:
        """Report ``stage`` as finished.

        It took the time since the last stage ended, or ``seconds`` when a core call timed
        it (several stages of one call).
        """
        now = time.perf_counter()
        self.timings[stage] = now - self.last if seconds is None else seconds
        self.last = now
        if self.progress is not None:
            self.progress(stage, self.timings[stage], info)

    def finish(self) -> dict[str, float]:
        self.timings["total"] = time.perf_counter() - self.start
        return self.timings


def print_progress(stage: str, seconds: float, info: str) -> None:
    """A progress callback that prints one line per stage on stderr."""
    print(f"accord: {stage:<12} {seconds * 1e3:9.1f} ms  {info}", file=sys.stderr, flush=True)


def _progress(progress: bool | Progress | None) -> Progress | None:
    if progress is True:
        return print_progress
    if progress is False or progress is None:
        return None
    if not callable(progress):
        raise RegistrationError(f"progress must be a bool or a callable, got {progress!r}")
    return progress
