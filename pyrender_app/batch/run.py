"""pa.render_many: a jobs file (or job dicts) rendered into a folder by an executor, the
manifest appended as jobs finish, the jobs done before skipped (docs/batch.md)."""

from __future__ import annotations

import os
import time

from ..atomic import check_out_dir
from ..constants import MAX_COUNT
from ..errors import InputError
from ..scene.validate import show
from . import worker
from .jobs import from_records, read_jobs
from .manifest import Manifest, remove_temp_files
from .progress import Progress

EXECUTORS = ("local", "dask")


def default_workers() -> int:
    """The CPUs this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def _check(where: str, workers, executor, address, progress) -> int:
    if executor not in EXECUTORS:
        raise InputError(where, f"executor {show(executor)} is unknown ({', '.join(EXECUTORS)})")
    if workers is None:
        workers = default_workers()
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= MAX_COUNT:
        raise InputError(where, f"workers: expected an integer in [1, {MAX_COUNT}], got {show(workers)}")
    if address is not None and (executor != "dask" or not isinstance(address, str) or not address):
        raise InputError(where, f"address: a dask scheduler's address (with executor='dask'), got {show(address)}")
    if not isinstance(progress, bool):
        raise InputError(where, f"progress: expected True or False, got {show(progress)}")
    return workers


def render_many(jobs, out, workers: int | None = None, executor: str = "local", address: str | None = None,
                progress: bool = False, *, _out_option: str = "out") -> dict:
    """Render every job not done in `out` before; returns {"jobs", "done", "failed", "skipped",
    "seconds", "images_per_second", "errors": {name: error}, "manifest"}.

    jobs: a jobs file (JSON Lines, scene paths relative to it) or a list of job dicts (scene paths
    relative to the current folder); every job is checked before any runs (InputError naming the
    line). out: the output folder (made if missing). workers: processes (default: the CPUs).
    executor: "local" (a process pool here) or "dask" (address: an existing scheduler; None: a
    local cluster of `workers` processes). progress: report on stderr.
    """
    where = "render_many"
    workers = _check(where, workers, executor, address, progress)
    jobs = read_jobs(jobs) if isinstance(jobs, (str, os.PathLike)) else from_records(jobs, where)
    out = check_out_dir(out, _out_option)
    manifest = Manifest(out)
    pending = [j for j in jobs if not manifest.is_done(j, out)]
    for j in pending:
        remove_temp_files(j, out)   # what a killed run left
    hook = os.environ.get(worker.CRASH_HOOK) or None
    errors, counts = {}, {"done": 0, "failed": 0}
    t0 = time.perf_counter()

    with Progress(len(pending), len(jobs) - len(pending), enabled=progress) as bar:
        def record(rec):
            manifest.append(rec)
            counts[rec["status"]] += 1
            if rec["status"] == "failed":
                errors[rec["name"]] = rec["error"]
            bar.update(rec)

        if pending and executor == "local":
            from . import local
            local.run(pending, out, workers, hook, record)
        elif pending:
            from . import cluster
            cluster.run(pending, out, workers, address, hook, record)
    seconds = time.perf_counter() - t0
    done = counts["done"]
    return {"jobs": len(jobs), "done": done, "failed": counts["failed"], "skipped": len(jobs) - len(pending),
            "seconds": seconds, "images_per_second": done / seconds if seconds > 0 else 0.0,
            "errors": errors, "manifest": str(manifest.path)}
