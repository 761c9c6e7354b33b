"""A batch's progress on stderr: a rich bar on a terminal, else a line every
BATCH_PROGRESS_SECONDS; images per second counted from the run's start (the pool's
start-up included), and one closing line."""

from __future__ import annotations

import sys
import threading
import time

from ..constants import BATCH_PROGRESS_SECONDS


class Progress:
    def __init__(self, total: int, skipped: int, enabled: bool = True, stream=None) -> None:
        self.total, self.skipped, self.enabled = total, skipped, enabled
        self.stream = sys.stderr if stream is None else stream
        self.done = self.failed = 0
        self.t0 = time.perf_counter()
        self._bar = self._task = self._thread = None
        self._stop = threading.Event()

    def rate(self) -> float:
        elapsed = time.perf_counter() - self.t0
        return self.done / elapsed if elapsed > 0 else 0.0

    def line(self) -> str:
        failed = f", {self.failed} failed" if self.failed else ""
        return (f"batch: {self.done + self.failed}/{self.total} jobs{failed}, {self.rate():.2f} images/s, "
                f"{time.perf_counter() - self.t0:.0f} s")

    def __enter__(self) -> "Progress":
        if not self.enabled:
            return self
        if self.stream.isatty():
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress as Bar, TextColumn, \
                TimeElapsedColumn, TimeRemainingColumn

            self._bar = Bar(TextColumn("batch"), BarColumn(), MofNCompleteColumn(),
                            TextColumn("{task.fields[rate]:.2f} images/s{task.fields[failed]}"),
                            TimeElapsedColumn(), TimeRemainingColumn(),
                            console=Console(file=self.stream), transient=True)
            self._bar.start()
            self._task = self._bar.add_task("batch", total=self.total, rate=0.0, failed="")
        else:
            self._thread = threading.Thread(target=self._lines, daemon=True)
            self._thread.start()
        return self

    def _lines(self) -> None:
        while not self._stop.wait(BATCH_PROGRESS_SECONDS):
            print(self.line(), file=self.stream, flush=True)

    def update(self, record: dict) -> None:
        if record["status"] == "done":
            self.done += 1
        else:
            self.failed += 1
        if self._bar is not None:
            self._bar.update(self._task, completed=self.done + self.failed, rate=self.rate(),
                             failed=f", {self.failed} failed" if self.failed else "")

    def __exit__(self, *exc) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        if self._bar is not None:
            self._bar.stop()
        if self.enabled:
            skipped = f", {self.skipped} skipped (done before)" if self.skipped else ""
            stopped = " (stopped)" if exc[0] is not None else ""
            print(f"batch: {self.done} done, {self.failed} failed{skipped} of {self.total + self.skipped} jobs"
                  f"{stopped} in {time.perf_counter() - self.t0:.1f} s, {self.rate():.2f} images/s",
                  file=self.stream, flush=True)
