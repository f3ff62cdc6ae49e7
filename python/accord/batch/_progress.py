"""The progress display: a tqdm bar with done / failed / running and an ETA.

Without tqdm (it comes with the ``accord[dask]`` extra), a plain status line goes to stderr
every ten seconds instead, so the local pool needs nothing beyond accord itself.
"""

from __future__ import annotations

import importlib
import sys
import time
from typing import Any

__all__ = ["Progress"]


class Progress:
    """Counts of a running batch, shown on stderr unless disabled."""

    def __init__(self, total: int, skipped: int, *, enabled: bool, engine: str) -> None:
        self.total = total
        self.done = self.failed = self.running = 0
        self._enabled = enabled and total > 0
        self._bar: Any = None
        self._start = time.monotonic()
        self._last = self._start
        if not self._enabled:
            return
        try:
            tqdm: Any = importlib.import_module("tqdm").tqdm
        except ImportError:
            print(
                f"accord batch: {total} jobs to run on {engine} ({skipped} already stored)",
                file=sys.stderr,
                flush=True,
            )
            return
        self._bar = tqdm(
            total=total,
            unit="job",
            desc="accord batch",
            file=sys.stderr,
            dynamic_ncols=True,
            smoothing=0.05,
        )
        if skipped:
            self._bar.write(f"accord batch: {skipped} jobs already stored, skipped", sys.stderr)

    def update(self, done: int, failed: int, running: int) -> None:
        """New counts: jobs finished in this run (``failed`` of them failed), jobs in flight."""
        step = done - self.done
        self.done, self.failed, self.running = done, failed, running
        if not self._enabled:
            return
        if self._bar is not None:
            self._bar.set_postfix(
                {"done": done - failed, "failed": failed, "running": running}, refresh=False
            )
            self._bar.update(step)
            return
        now = time.monotonic()
        if now - self._last >= 10.0 or done == self.total:
            self._last = now
            rate = done / max(now - self._start, 1e-9)
            eta = (self.total - done) / rate if rate > 0 else float("inf")
            print(
                f"accord batch: {done}/{self.total} ({done - failed} done, {failed} failed, "
                f"{running} running), ETA {eta:.0f} s",
                file=sys.stderr,
                flush=True,
            )

    def close(self) -> None:
        """Remove the bar (the final counts stay on screen)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None
