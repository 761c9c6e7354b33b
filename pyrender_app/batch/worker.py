"""What a batch worker process does: one OffscreenRenderer for its life (one GL context, its
programs and buffers reused from job to job), its latest scenes kept loaded, each job's
files written whole (atomic.py) and one manifest record returned.

The same `run_job` serves every executor: the local pool's processes and a dask worker.
"""

from __future__ import annotations

import os
import threading
import time
from collections import OrderedDict

from ..atomic import os_error_line
from ..constants import BATCH_SCENES_KEPT
from ..errors import InputError
from ..offscreen import OffscreenRenderer
from ..output.images import write_npy
from ..output.pictures import save_png
from ..scene.scene import load_scene
from ..shading import methods as M
from .jobs import Job

# The test-only hook (docs/batch.md): a job of this name makes its worker process exit at once,
# as a crash or the OOM killer would end it. "NAME" crashes every attempt; "NAME:FILE" only
# while FILE does not exist (the first attempt makes it), so the retry succeeds.
CRASH_HOOK = "PYRENDER_APP_BATCH_TEST_CRASH"
CRASH_STATUS = 70


class _State:
    """A process's renderer and scenes: made on its first job (or by `start`), kept for its life."""

    def __init__(self) -> None:
        self.renderer = OffscreenRenderer()
        self.scenes: OrderedDict = OrderedDict()   # absolute path -> Scene, most recent last
        self.lock = threading.Lock()   # a dask worker of several threads: one job at a time here

    def scene(self, path: str):
        scene = self.scenes.pop(path, None)
        if scene is None:
            scene = load_scene(path)
            while len(self.scenes) >= BATCH_SCENES_KEPT:
                self.scenes.popitem(last=False)
        self.scenes[path] = scene
        return scene


_state: _State | None = None


def state() -> _State:
    global _state
    if _state is None:
        _state = _State()
    return _state


def scanline_precisions(jobs) -> tuple:
    """The precisions the scan-line jobs among `jobs` run in (what `start` loads)."""
    return tuple(sorted({j.precision for j in jobs if j.engine == M.SCANLINE}))


def start(precisions=()) -> float:
    """Make this process's renderer and take its GL context now, so that a pool's start-up is
    paid before its first job, and load the scan-line engine in `precisions` from numba's cache
    (make setup compiled it). Returns the seconds it took."""
    from ..atomic import deferred_interrupts

    t = time.perf_counter()
    with deferred_interrupts():   # the mesh loader's library (trimesh swallows a signal while it imports)
        import trimesh  # noqa: F401
    s = state()
    with s.renderer.gl():
        pass
    if precisions:
        from .. import scanline

        scanline.compile(tuple(precisions))
    return time.perf_counter() - t


def _crash_if_asked(job: Job, hook: str | None) -> None:
    if not hook:
        return
    name, _, marker = hook.partition(":")
    if name != job.name:
        return
    if marker:
        if os.path.exists(marker):
            return
        open(marker, "w").close()
    os._exit(CRASH_STATUS)


def error_line(e: BaseException) -> str:
    """An exception as one manifest line: InputError's own line, an OS error naming its file."""
    if isinstance(e, InputError):
        text = str(e)
    elif isinstance(e, OSError):
        text = os_error_line(e)
    elif isinstance(e, MemoryError):
        text = "out of memory (MemoryError)"
    else:
        text = f"{type(e).__name__}: {e}"
    return " ".join(text.split())


def _render(s: _State, job: Job) -> tuple:
    """(rgba, depth or None, ids or None) of the job, through the public API."""
    scene = s.scene(job.scene)
    # the camera and the size in one step: each step copies and checks the scene (~1.5 ms a job)
    size = {k: v for k, v in (("width", job.width), ("height", job.height)) if v is not None}
    if job.camera or size:
        try:
            scene = scene.with_camera(**{**job.camera, **size})   # width, height over the camera's
        except InputError as e:
            raise InputError(job.scene, f"camera {e.what}" if e.where == "Camera" else str(e)) from None
    want = {k: True for k in ("depth", "ids") if k in job.outputs}
    got = s.renderer.render(scene, job.method, job.vectors, job.highlight, job.engine, job.precision, **want)
    if not want:
        return got, None, None
    got = list(got)
    rgba = got.pop(0)
    depth = got.pop(0) if "depth" in want else None
    ids = got.pop(0) if "ids" in want else None
    return rgba, depth, ids


def _write(job: Job, out: str, rgba, depth, ids) -> None:
    files = job.files(out)
    written = []
    try:
        for kind, path in files.items():
            if kind == "png":
                save_png(rgba, path)
            else:
                write_npy(path, depth if kind == "depth" else ids)
            written.append(path)
    except BaseException:
        for path in written:   # a failed job leaves none of this attempt's files
            try:
                os.unlink(path)
            except OSError:
                pass
        raise


def run_job(job: Job, out: str, hook: str | None = None) -> dict:
    """Render one job and write its files into `out`; its manifest record
    {"name", "status": "done" | "failed", "error", "seconds"}."""
    s = state()
    with s.lock:
        t = time.perf_counter()
        try:
            _crash_if_asked(job, hook)
            _write(job, out, *_render(s, job))
            status, error = "done", None
        except Exception as e:   # the job fails; the worker goes on with the next
            status, error = "failed", error_line(e)
        return {"name": job.name, "status": status, "error": error,
                "seconds": round(time.perf_counter() - t, 4)}
