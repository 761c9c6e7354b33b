"""`batch --executor dask` on real dask.distributed clusters (worker processes, no mocks): a local
cluster made for the run and an existing one reached by its address give the files of the
local pool, byte for byte, and its manifest; a worker that dies has its job rescheduled."""

from __future__ import annotations

import pytest

from helpers import scene_toml, write_scene
from optional import in_ci
from test_batch import latest, run_batch, temp_files, write_jobs

import pyrender_app as pa
from pyrender_app.batch import worker

try:
    import distributed
except ImportError:   # the [cluster] extra, which make setup installs
    if in_ci():
        raise
    pytest.skip("needs dask.distributed: pip install -e '.[cluster]' (make setup does)", allow_module_level=True)


@pytest.fixture
def jobs_file(tmp_path):
    d = tmp_path / "scenes"
    d.mkdir()
    write_scene(d, scene_toml('primitive = "torus"', ['type = "directional"\ndirection = [0.3, -1.0, -1.0]'],
                              camera="position = [0.0, 1.5, 3.0]\nwidth = 64\nheight = 48"), "torus.toml")
    write_scene(d, scene_toml('primitive = "icosphere"\nsubdivisions = 2',
                              ['type = "point"\nposition = [1.0, 1.0, 2.0]'], camera="width = 48\nheight = 48"),
                "sphere.toml")
    write_scene(d, scene_toml('path = "missing.obj"', ['type = "directional"\ndirection = [0.0, 0.0, -1.0]']),
                "broken.toml")   # its mesh file is missing
    jobs = [{"name": f"t{i}", "scene": "scenes/torus.toml", "method": m, "outputs": ["png", "depth"],
             "camera": {"position": [i - 2.0, 1.5, 3.0]}}
            for i, m in enumerate(("phong", "reflection", "gouraud", "hybrid"))]
    jobs += [{"name": f"s{i}", "scene": "scenes/sphere.toml", "width": 40 + 8 * i, "outputs": ["depth", "png"]}
             for i in range(3)]
    jobs.append({"name": "broken", "scene": "scenes/broken.toml"})
    return write_jobs(tmp_path / "jobs.jsonl", jobs)


def files(out) -> dict:
    return {p.name: p.read_bytes() for p in out.iterdir() if p.name != "manifest.jsonl"}


def outcome(out) -> dict:
    """The manifest less the times: {name: (status, error)}."""
    return {n: (r["status"], r["error"]) for n, r in latest(out).items()}


def test_a_local_dask_cluster_gives_the_pools_files_and_manifest_and_survives_a_dying_worker(jobs_file, tmp_path):
    pool = pa.render_many(jobs_file, tmp_path / "pool", workers=2)
    assert (pool["done"], pool["failed"]) == (7, 1)
    marker = tmp_path / "crashed-once"
    run = run_batch(jobs_file, tmp_path / "dask", "--executor", "dask", "--workers", "2",
                    env={worker.CRASH_HOOK: f"t2:{marker}"})
    assert run.returncode == 1, run.stderr
    assert marker.exists()   # t2's first worker process exited; dask ran t2 again on another
    assert files(tmp_path / "dask") == files(tmp_path / "pool")   # every file, byte for byte
    assert outcome(tmp_path / "dask") == outcome(tmp_path / "pool")
    assert len((tmp_path / "dask" / "manifest.jsonl").read_text().splitlines()) == 8
    assert temp_files(tmp_path / "dask") == []


def test_an_existing_cluster_by_its_address_gives_the_same_files(jobs_file, tmp_path):
    pa.render_many(jobs_file, tmp_path / "pool", workers=1)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True, dashboard_address=None) as c:
        summary = pa.render_many(jobs_file, tmp_path / "dask", executor="dask", address=c.scheduler_address)
        assert (summary["done"], summary["failed"]) == (7, 1)
        again = pa.render_many(jobs_file, tmp_path / "dask", executor="dask", address=c.scheduler_address)
        assert (again["skipped"], again["failed"]) == (7, 1)   # the rerun: only the broken job again
    assert files(tmp_path / "dask") == files(tmp_path / "pool")
    assert outcome(tmp_path / "dask") == outcome(tmp_path / "pool")
    assert "missing.obj" in outcome(tmp_path / "dask")["broken"][1]


def test_an_address_where_no_scheduler_answers_is_one_line(jobs_file, tmp_path, monkeypatch):
    import socket

    from pyrender_app.batch import cluster

    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT", "2s")   # the real wait is longer; the message is the same
    with socket.socket() as s:   # a port of this machine that nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with pytest.raises(pa.InputError, match=rf"^--address: no dask scheduler answers at tcp://127.0.0.1:{port} "):
        pa.render_many(jobs_file, tmp_path / "out", executor="dask", address=f"tcp://127.0.0.1:{port}")
    assert not (tmp_path / "out" / "manifest.jsonl").exists()   # nothing ran


def test_the_cluster_extra_is_declared_and_installed_by_make():
    import re

    from helpers import REPO

    try:
        import tomllib
    except ModuleNotFoundError:
        import tomli as tomllib
    extra = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["optional-dependencies"]["cluster"]
    assert [e.split(">")[0] for e in extra] == ["distributed"]
    extras = re.search(r"pip install -q -e '\.\[([\w,]+)\]'", (REPO / "Makefile").read_text()).group(1)
    assert "cluster" in extras.split(",")
