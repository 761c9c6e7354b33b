"""The dask executor: the same jobs as tasks of a dask.distributed cluster, an existing one
(`address`) or a LocalCluster of `workers` processes made for the run; each worker process
holds one renderer (batch/worker.py), every record comes back here to the manifest.

The workers read the scene files and write into the output folder at the paths this process
gives (absolute): on a cluster of several machines both are on a shared file system. A task
whose worker dies is rescheduled by dask on another (or the restarted) worker; the cluster made
here allows BATCH_RETRIES such deaths per task before it fails with KilledWorker, an existing
cluster its own `distributed.scheduler.allowed-failures`.
"""

from __future__ import annotations

import logging
import uuid

from ..constants import BATCH_RETRIES
from ..errors import InputError
from . import worker
from .manifest import remove_temp_files

CONNECT_TIMEOUT = "20s"   # an --address that answers nothing fails in this time


def _engine():
    try:
        import dask
        import distributed
    except ImportError:
        raise InputError("--executor dask", "needs dask.distributed: pip install 'pyrender-app[cluster]'") from None
    return dask, distributed


def _client(address, workers: int):
    dask, distributed = _engine()
    if address is not None:
        try:
            return distributed.Client(address, timeout=CONNECT_TIMEOUT), None
        except (OSError, TimeoutError, ValueError) as e:
            raise InputError("--address", f"no dask scheduler answers at {address} ({e})") from None
    with dask.config.set({"distributed.scheduler.allowed-failures": BATCH_RETRIES}):
        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=logging.ERROR)
    return distributed.Client(cluster), cluster


def run(jobs, out, workers, address, hook, record, started=lambda seconds: None) -> None:
    """As local.run, on dask: `record(rec)` here as each task ends, in the order they end."""
    _, distributed = _engine()
    from distributed.scheduler import KilledWorker

    client, cluster = _client(address, min(workers, len(jobs)))
    futures, pending = [], {}
    try:
        precisions = worker.scanline_precisions(jobs)
        for seconds in client.run(worker.start, precisions).values():   # each worker's renderer, before the jobs
            started(seconds)
        run_id = uuid.uuid4().hex[:12]
        # jobs in scene order: dask hands a free worker the oldest task, so a worker's
        # consecutive jobs mostly share a scene, which it keeps loaded
        for i, j in enumerate(sorted(jobs, key=lambda j: j.scene)):
            f = client.submit(worker.run_job, j, str(out), hook, key=f"pyrender-app-batch-{run_id}-{i}",
                              pure=False)
            futures.append(f)
            pending[f.key] = j
        for f in distributed.as_completed(futures):
            j = pending.pop(f.key)
            try:
                rec = f.result()
            except KilledWorker as e:
                remove_temp_files(j, out)
                rec = {"name": j.name, "status": "failed", "seconds": None,
                       "error": f"its worker process died running it, {BATCH_RETRIES + 1} times "
                                f"(dask: {type(e).__name__}): a crash or out of memory"}
            except Exception as e:   # a task that could not run at all (pickling, a lost worker)
                rec = {"name": j.name, "status": "failed", "seconds": None, "error": worker.error_line(e)}
            record(rec)
    finally:
        if pending:
            client.cancel([f for f in futures if f.key in pending])
        client.close()
        if cluster is not None:
            cluster.close()
        for j in pending.values():   # a worker stopped with the cluster mid-write
            remove_temp_files(j, out)
