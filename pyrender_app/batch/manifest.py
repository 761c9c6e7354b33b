"""DIR/manifest.jsonl: one record a finished job, appended as jobs finish, by the one process
that runs the batch (workers return their records to it).

Each record is one write(2) of a whole line to a file opened O_APPEND, so a stop at any
moment leaves whole lines; a torn last line (a power cut) is passed over when read and
the next record starts on a line of its own. The latest record of a name is its state.
"""

from __future__ import annotations

import glob
import json
import os
from pathlib import Path

from ..errors import warn

NAME = "manifest.jsonl"


class Manifest:
    def __init__(self, out) -> None:
        self.path = Path(out) / NAME
        self.status: dict = {}   # name -> the latest record's status
        self._torn = False
        self._read()

    def _read(self) -> None:
        try:
            data = self.path.read_bytes()
        except FileNotFoundError:
            return
        lines = data.split(b"\n")
        self._torn = bool(lines[-1])   # no newline after the last record
        for number, line in enumerate(lines, start=1):
            if not line.strip():
                continue
            try:
                rec = json.loads(line)
                name, status = rec["name"], rec["status"]
            except (ValueError, TypeError, KeyError):
                if number < len(lines):   # a torn last line is the expected damage; others are told
                    warn(f"{self.path}:{number}", "not a manifest record: passed over")
                continue
            self.status[name] = status

    def is_done(self, job, out) -> bool:
        """Done in an earlier run, and each of its files still there."""
        return self.status.get(job.name) == "done" and all(p.is_file() for p in job.files(out).values())

    def append(self, record: dict) -> None:
        line = json.dumps(record, ensure_ascii=False) + "\n"
        if self._torn:
            line, self._torn = "\n" + line, False
        data = line.encode("utf-8")
        fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
        try:
            while data:   # a short write (a full disk) raises rather than tear the line silently
                n = os.write(fd, data)
                data = data[n:]
        except OSError as e:
            e.filename = str(self.path)
            raise
        finally:
            os.close(fd)
        self.status[record["name"]] = record["status"]


def remove_temp_files(job, out) -> None:
    """Delete the temp files (atomic.py's ".FILE.*.tmp.EXT") a killed worker left for the job."""
    for path in job.files(out).values():
        pattern = f".{glob.escape(path.name)}.*.tmp{glob.escape(path.suffix)}"
        for stale in Path(out).glob(pattern):
            try:
                stale.unlink()
            except FileNotFoundError:
                pass
