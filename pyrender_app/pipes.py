"""Standard output whose reader may stop early (`pyrender-app methods | head -3`).

Once the pipe is closed, further output is dropped instead of raising
BrokenPipeError, so the command finishes its work (files, exit status) and
ends without a traceback. The descriptor is pointed at /dev/null so that the
interpreter's own flush at exit is quiet too.
"""

from __future__ import annotations

import os
import sys
from contextlib import contextmanager


class _DropWhenClosed:
    def __init__(self, stream):
        self._stream = stream
        self.closed_early = False

    def _closed(self) -> None:
        self.closed_early = True
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), self._stream.fileno())
        except (OSError, ValueError):  # no descriptor (a test's capture): nothing to redirect
            pass

    def write(self, text: str) -> int:
        if not self.closed_early:
            try:
                return self._stream.write(text)
            except BrokenPipeError:
                self._closed()
        return len(text)

    def flush(self) -> None:
        if not self.closed_early:
            try:
                self._stream.flush()
            except BrokenPipeError:
                self._closed()

    def __getattr__(self, name):
        return getattr(self._stream, name)


@contextmanager
def quiet_when_closed():
    """sys.stdout drops output once its reader has gone; flushed on the way out."""
    saved = sys.stdout
    sys.stdout = wrapped = _DropWhenClosed(saved)
    try:
        yield
        wrapped.flush()
    finally:
        sys.stdout = saved
