"""A jobs file (JSON Lines, docs/batch.md) -> validated Jobs, every line checked before any job runs.

One job a line: {"name", "scene", "method", "vectors", "highlight", "engine", "precision",
"camera", "width", "height", "outputs"}. A bad line is refused in one line naming the
file and its line number; what only a render can tell (a scene file that is broken or
missing, camera values that clash with the scene's) fails that job alone.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field, fields
from pathlib import Path

from ..constants import MAX_JOB_NAME_BYTES, MAX_JOBS_BYTES, MAX_SIZE
from ..errors import InputError
from ..scene.safe_read import BOM, read_bounded
from ..scene.scene import Camera, is_mesh_file
from ..scene.validate import show
from ..shading import methods as M
from ..shading.options import DEFAULT_ENGINE, DEFAULT_PRECISION, Options

# what each output is called on disk: DIR/<name><suffix>
SUFFIXES = {"png": ".png", "depth": ".depth.npy", "ids": ".ids.npy"}
DEFAULT_OUTPUTS = ("png",)
KEYS = ("name", "scene", "method", "vectors", "highlight", "engine", "precision", "camera",
        "width", "height", "outputs")


@dataclass(frozen=True)
class Job:
    """One validated job. scene: an absolute path (a worker elsewhere in the cluster reads the
    same file); camera: [camera] keys over the scene's; width/height: None keeps the camera's."""
    name: str
    scene: str
    method: str = M.REFERENCE
    vectors: str | None = None
    highlight: str = M.DEFAULT_HIGHLIGHT
    engine: str = DEFAULT_ENGINE
    precision: str = DEFAULT_PRECISION
    camera: dict = field(default_factory=dict)
    width: int | None = None
    height: int | None = None
    outputs: tuple = DEFAULT_OUTPUTS
    where: str = ""   # "JOBS.jsonl:LINE", as messages name the job's line

    def files(self, out) -> dict:
        """output kind -> its path in the folder `out`."""
        return {kind: Path(out) / (self.name + SUFFIXES[kind]) for kind in self.outputs}


def _fail(where: str, what: str):
    raise InputError(where, what)


def _name(where: str, v) -> str:
    if not isinstance(v, str) or not v:
        _fail(where, f"name: expected a non-empty string, got {show(v)}")
    seps = {"/", "\\", os.sep} | ({os.altsep} if os.altsep else set())
    if any(s in v for s in seps):
        _fail(where, f"name {v!r} holds a path separator: a name is the stem of its files in --out")
    if v in (".", "..") or v.startswith("."):
        _fail(where, f"name {v!r} starts with '.': files of a job are never hidden (temp files are)")
    if any(ord(c) < 32 or ord(c) == 127 for c in v):
        _fail(where, f"name {v!r} holds a control character")
    if len(v.encode("utf-8", "surrogatepass")) > MAX_JOB_NAME_BYTES:
        _fail(where, f"name is {len(v.encode('utf-8', 'surrogatepass'))} bytes, over the limit of "
                     f"{MAX_JOB_NAME_BYTES}")
    return v


def _scene(where: str, v, base: Path) -> str:
    if not isinstance(v, str) or not v:
        _fail(where, f"scene: expected a file name (a scene or mesh file), got {show(v)}")
    path = Path(v) if Path(v).is_absolute() else base / v
    if not (path.suffix.lower() == ".toml" or is_mesh_file(path)):
        _fail(where, f"scene {v!r}: neither a scene file (.toml) nor a mesh file trimesh reads "
                     f"(by its extension)")
    return os.path.abspath(path)


def _size(where: str, key: str, v):
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= MAX_SIZE:
        _fail(where, f"{key}: expected an integer in [1, {MAX_SIZE}], got {show(v)}")
    return v


CAMERA_KEYS = tuple(f.name for f in fields(Camera))


def _camera(where: str, v) -> dict:
    if v is None:
        return {}
    if not isinstance(v, dict):
        _fail(where, f"camera: expected an object of [camera] keys, got {show(v)}")
    unknown = [k for k in v if k not in CAMERA_KEYS]
    if unknown:
        _fail(where, f"camera: unknown key {unknown[0]!r} (keys of [camera]: {', '.join(CAMERA_KEYS)})")
    return dict(v)


def _outputs(where: str, v) -> tuple:
    if v is None:
        return DEFAULT_OUTPUTS
    if not isinstance(v, list) or not v:
        _fail(where, f"outputs: expected a non-empty list of {', '.join(map(repr, SUFFIXES))}, got {show(v)}")
    for o in v:
        if o not in SUFFIXES:
            _fail(where, f"outputs: unknown output {show(o)} (expected {', '.join(map(repr, SUFFIXES))})")
    if len(set(v)) != len(v):
        _fail(where, f"outputs: {show(v)} names an output twice")
    return tuple(k for k in SUFFIXES if k in v)   # one order: png, depth, ids


def job(where: str, record, base: Path) -> Job:
    """One job's JSON object, checked key by key; errors start with `where`."""
    if not isinstance(record, dict):
        _fail(where, f"expected a JSON object (one job), got {show(record)}")
    unknown = [k for k in record if k not in KEYS]
    if unknown:
        _fail(where, f"unknown key {unknown[0]!r} (a job's keys: {', '.join(KEYS)})")
    for key in ("name", "scene"):
        if key not in record:
            _fail(where, f"{key}: missing (every job names itself and its scene)")
    choices = {k: record[k] for k in ("method", "vectors", "highlight", "engine", "precision") if k in record}
    for key, value in choices.items():
        if key != "vectors" and value is None:
            _fail(where, f"{key}: expected a string, got null")
    options = Options(**{"method": M.REFERENCE, **choices})
    options.validate(api=where)   # "JOBS:LINE: method 'x' is unknown (phong, ...)"
    return Job(name=_name(where, record["name"]), scene=_scene(where, record["scene"], base),
               method=options.method, vectors=options.vectors, highlight=options.highlight,
               engine=options.engine, precision=options.precision,
               camera=_camera(where, record.get("camera")),
               width=_size(where, "width", record.get("width")),
               height=_size(where, "height", record.get("height")),
               outputs=_outputs(where, record.get("outputs")), where=where)


def _add(jobs: list, seen: dict, j: "Job") -> None:
    """Append j to jobs unless another job has its name (its files would overwrite the other's)."""
    if j.name in seen:
        raise InputError(j.where, f"name {j.name!r} is also the name of the job at {seen[j.name]}: "
                                  f"a job's files are named by it")
    seen[j.name] = j.where
    jobs.append(j)


def read_jobs(path) -> list:
    """The Jobs of a jobs file, in file order; InputError naming FILE:LINE for the first bad line."""
    file = str(path)
    raw = read_bounded(path, "jobs file", MAX_JOBS_BYTES)
    if raw.startswith(BOM):
        raw = raw[len(BOM):]
    base = Path(path).parent
    jobs, seen = [], {}
    for number, line in enumerate(raw.split(b"\n"), start=1):
        where = f"{file}:{number}"
        if not line.strip():
            continue   # blank lines (a trailing newline, spacing) hold no job
        try:
            text = line.decode("utf-8")
        except UnicodeDecodeError as e:
            raise InputError(where, f"not UTF-8 text (byte {e.start} of the line)") from None
        try:
            record = json.loads(text)
        except (json.JSONDecodeError, RecursionError) as e:
            what = e.msg if isinstance(e, json.JSONDecodeError) else "nested too deeply"
            raise InputError(where, f"not JSON ({what}): one job a line, a JSON object") from None
        _add(jobs, seen, job(where, record, base))
    return jobs


def from_records(records, where: str = "render_many") -> list:
    """Jobs given in Python (dicts as the file's lines; scene paths relative to the current folder)."""
    try:
        items = list(records)
    except TypeError:
        raise InputError(where, f"jobs: expected a jobs file or a list of job dicts, got {show(records)}") from None
    jobs, seen = [], {}
    for i, r in enumerate(items):
        _add(jobs, seen, job(f"{where}: jobs[{i}]", r, Path(".")))
    return jobs
