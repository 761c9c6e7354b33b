"""The local executor: worker processes on this machine, each with one renderer (batch/worker.py),
fed one job at a time by this process, which alone writes the manifest.

A worker asks for its next job when it finishes one and gets, where there is one, a job of
the scene it has loaded; otherwise one of a scene no other worker holds. Workers are forked
from a fork server that has imported the package but never started GL (a process forked
after GL started would hang in the driver). A worker that dies (a crash, the OOM killer)
has its job run again in a fresh worker, BATCH_RETRIES times, and the others go on.
"""

from __future__ import annotations

import multiprocessing
import signal
from collections import OrderedDict, deque
from multiprocessing.connection import wait

from ..constants import BATCH_RETRIES
from ..errors import NoOpenGLError
from . import worker
from .manifest import remove_temp_files

# a worker's own GL work ends within this once SIGTERM reaches it; after it, SIGKILL
STOP_SECONDS = 30.0
START_FAILURES = 3   # workers that die before they are ready, in a row, before the run gives up


def _worker_main(conn, out, hook, precisions):
    """The worker process: start the renderer, then run jobs until told to stop."""
    from ..atomic import install_signal_handlers

    install_signal_handlers()   # SIGTERM unwinds like Ctrl-C: a file being written is removed
    try:
        try:
            seconds = worker.start(precisions)
        except NoOpenGLError as e:
            conn.send(("nogl", str(e)))
            return
        conn.send(("ready", seconds))
        while True:
            job = conn.recv()
            if job is None:
                return
            conn.send(("record", worker.run_job(job, out, hook)))
    except (KeyboardInterrupt, EOFError, BrokenPipeError):
        return


def _context():
    """Processes forked from a server that has the package imported (cheap, and GL-free)."""
    methods = multiprocessing.get_all_start_methods()
    if "forkserver" not in methods:
        return multiprocessing.get_context("spawn")
    ctx = multiprocessing.get_context("forkserver")
    # trimesh (the mesh loader's library) takes ~1-2 s to import: once in the server, not per worker
    ctx.set_forkserver_preload(["pyrender_app.batch.worker", "trimesh"])
    return ctx


class _Worker:
    def __init__(self, ctx, args, retry=None):
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_worker_main, args=(child, *args), daemon=True,
                                name="pyrender-app batch worker")
        self.proc.start()
        child.close()
        self.ready = False
        self.retry = retry          # (job, attempt): the job this fresh worker was started for
        self.job = None             # the job it runs now
        self.attempt = 0
        self.scene = None           # the scene of its last job (what it has loaded)


class _Queue:
    """Pending jobs grouped by scene, each group in file order."""

    def __init__(self, jobs):
        self.groups: OrderedDict = OrderedDict()
        for j in jobs:
            self.groups.setdefault(j.scene, deque()).append(j)

    def __len__(self):
        return sum(len(g) for g in self.groups.values())

    def take(self, loaded, held):
        """The next job for a worker that has `loaded` while others hold the scenes `held`."""
        if loaded not in self.groups:
            free = [s for s in self.groups if s not in held]
            loaded = free[0] if free else max(self.groups, key=lambda s: len(self.groups[s]))
        group = self.groups[loaded]
        job = group.popleft()
        if not group:
            del self.groups[loaded]
        return job


def _death(proc) -> str:
    code = proc.exitcode
    if code is not None and code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        return f"killed by {name}" + (" (out of memory?)" if -code == signal.SIGKILL else "")
    return f"exit status {code}"


def run(jobs, out, workers, hook, record, started=lambda seconds: None) -> None:
    """Run `jobs` on `workers` processes; `record(rec)` is called here as each job finishes
    (its manifest record), `started(seconds)` as each worker is ready."""
    ctx = _context()
    precisions = worker.scanline_precisions(jobs)
    args = (str(out), hook, precisions)
    queue = _Queue(jobs)
    pool = [_Worker(ctx, args) for _ in range(min(workers, len(jobs)))]
    stopped = []   # told to stop: they exit on their own
    start_failures = 0

    def give(w):
        """The worker's next job, or stop it when there is none."""
        if w.retry is not None:
            (w.job, w.attempt), w.retry = w.retry, None
        elif queue:
            held = {o.scene for o in pool if o is not w and o.job is not None}
            w.job, w.attempt = queue.take(w.scene, held), 1
        else:
            w.job = None
            w.conn.send(None)
            pool.remove(w)
            stopped.append(w)
            return
        w.scene = w.job.scene
        w.conn.send(w.job)

    def died(w):
        nonlocal start_failures
        w.proc.join()
        pool.remove(w)
        job, attempt = (w.job, w.attempt) if w.job is not None else (w.retry or (None, 0))
        start_failures = 0 if w.ready else start_failures + 1
        if job is not None:
            remove_temp_files(job, out)
            if attempt <= BATCH_RETRIES:
                pool.append(_Worker(ctx, args, retry=(job, attempt + 1)))
            else:
                record({"name": job.name, "status": "failed", "seconds": None,
                        "error": f"its worker process died running it, {attempt} times "
                                 f"({_death(w.proc)}): a crash or out of memory"})
        if start_failures >= START_FAILURES:
            for j in [j for g in queue.groups.values() for j in g]:
                record({"name": j.name, "status": "failed", "seconds": None,
                        "error": f"no worker process could start ({_death(w.proc)})"})
            queue.groups.clear()
        elif queue and len(pool) < workers:
            pool.append(_Worker(ctx, args))

    try:
        while pool:
            ready = wait([w.conn for w in pool] + [w.proc.sentinel for w in pool])
            for w in list(pool):
                if w.conn in ready or w.conn.poll():
                    try:
                        kind, value = w.conn.recv()
                    except (EOFError, ConnectionError):
                        died(w)
                        continue
                    if kind == "nogl":
                        raise NoOpenGLError(value)
                    if kind == "ready":
                        w.ready = True
                        started(value)
                    else:
                        record(value)
                    give(w)
                elif w.proc.sentinel in ready:
                    died(w)
    finally:
        _stop(pool, stopped, out, record)


def _stop(pool, stopped, out, record) -> None:
    """Stop the workers left (an interrupt, an error): SIGTERM, which each turns into a clean
    unwind, then SIGKILL past STOP_SECONDS; record what they finished; remove their temp files."""
    for w in pool:
        if w.proc.is_alive():
            w.proc.terminate()
    for w in pool + stopped:
        w.proc.join(STOP_SECONDS)
        if w.proc.is_alive():
            w.proc.kill()
            w.proc.join()
        try:
            while w.conn.poll():
                kind, value = w.conn.recv()
                if kind == "record":
                    record(value)
                    w.job = None
        except (EOFError, ConnectionError):
            pass
        if w.job is not None:
            remove_temp_files(w.job, out)
        w.conn.close()
