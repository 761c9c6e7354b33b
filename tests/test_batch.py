"""`pyrender-app batch` and pa.render_many on the local process pool: outputs equal to the API's
renders, failures recorded and the others going on, reruns, a stop by SIGTERM, a worker that
dies, a bad jobs file refused before any job runs. The dask executor: test_batch_cluster.py."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time

import numpy as np
import pytest
from PIL import Image

from helpers import APP, run_env, scene_toml, write_scene
from optional import shared_mesh

import pyrender_app as pa
from pyrender_app.batch import worker
from pyrender_app.batch.jobs import read_jobs
from pyrender_app.batch.local import _Queue
from pyrender_app.batch.manifest import Manifest, remove_temp_files

METHODS = ("phong", "reflection", "gouraud", "duff", "hybrid")


def write_jobs(path, jobs) -> "os.PathLike":
    path.write_text("".join(json.dumps(j) + "\n" for j in jobs))
    return path


def run_batch(jobs_file, out, *extra, env=None, timeout=240):
    """The command line in a process of its own (this process's environment, with `env`)."""
    return subprocess.run([*APP, "batch", str(jobs_file), "--out", str(out), *extra], capture_output=True,
                          text=True, env=run_env(**(env or {})), timeout=timeout)


def manifest(out) -> list:
    return [json.loads(line) for line in (out / "manifest.jsonl").read_text().splitlines()]


def latest(out) -> dict:
    return {r["name"]: r for r in manifest(out)}


def temp_files(out) -> list:
    return sorted(p.name for p in out.iterdir() if ".tmp" in p.name)


def png_pixels(path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGBA"))


def api_outputs(renderer, job, tmp_path):
    """What the API gives for a job: its render, and its PNG as pa.save_png writes it."""
    scene = pa.load_scene(job["scene_path"]).with_camera(**job.get("camera", {}))
    scene = scene.with_size(job.get("width"), job.get("height"))
    rgba, depth = renderer.render(scene, method=job.get("method", "phong"), engine=job.get("engine", "gl"),
                                  depth=True)
    pa.save_png(rgba, tmp_path / "api.png")
    return png_pixels(tmp_path / "api.png"), depth


@pytest.fixture
def scenes(tmp_path):
    """A folder with a good scene (a sphere, 64x48, two lights) and a broken one."""
    d = tmp_path / "scenes"
    d.mkdir()
    write_scene(d, scene_toml('primitive = "icosphere"\nsubdivisions = 2',
                              ['type = "directional"\ndirection = [0.0, -1.0, -1.0]',
                               'type = "point"\nposition = [1.0, 1.5, 2.0]'],
                              material="shininess = 30.0",
                              camera='position = [0.0, 0.3, 3.0]\nwidth = 64\nheight = 48\nviewer = "local"'),
                "sphere.toml")
    (d / "broken.toml").write_text("[mesh]\nprimitive = 'no such primitive'\n")
    return d


def thirty_jobs(scenes):
    """30 views: of the sphere scene, every sixth of the real mesh spot.obj as a mesh-file scene,
    two on the scan-line engine."""
    jobs = []
    for i in range(30):
        scene = str(shared_mesh("spot.obj")) if i % 6 == 5 else "scenes/sphere.toml"
        jobs.append({"name": f"view{i:02d}", "scene": scene, "method": METHODS[i % len(METHODS)],
                     "camera": {"position": [np.sin(i / 5) * 3, 0.4, np.cos(i / 5) * 3]},
                     "outputs": ["png", "depth"], **({"width": 80, "height": 60} if i % 4 == 0 else {}),
                     **({"width": 96, "height": 72} if i % 6 == 5 else {}),
                     **({"engine": "scanline"} if i in (7, 8) else {})})
    return jobs


def test_thirty_jobs_and_a_broken_one_give_the_api_renders_and_a_rerun_rewrites_nothing(scenes, tmp_path):
    jobs = thirty_jobs(scenes)
    broken = {"name": "broken", "scene": "scenes/broken.toml"}
    jobs_file = write_jobs(tmp_path / "jobs.jsonl", jobs[:17] + [broken] + jobs[17:])
    out = tmp_path / "out"
    run = run_batch(jobs_file, out, "--workers", "2")
    assert run.returncode == 1, run.stderr
    records = latest(out)
    assert len(manifest(out)) == 31 and len(records) == 31
    assert [n for n, r in records.items() if r["status"] != "done"] == ["broken"]
    assert str(scenes / "broken.toml") in records["broken"]["error"] and "\n" not in records["broken"]["error"]
    assert all(r["error"] is None and r["seconds"] > 0 for n, r in records.items() if n != "broken")
    assert "images/s" in run.stderr.splitlines()[-1] and "30 done, 1 failed" in run.stderr
    assert temp_files(out) == [] and not (out / "broken.png").exists()

    with pa.OffscreenRenderer() as r:
        for job in jobs:
            png, depth = api_outputs(r, {**job, "scene_path": tmp_path / job["scene"]}, tmp_path)
            assert np.array_equal(png_pixels(out / f"{job['name']}.png"), png), job["name"]
            got = np.load(out / f"{job['name']}.depth.npy")
            assert got.dtype == np.float32 and got.tobytes() == depth.tobytes(), job["name"]   # bit for bit
    sizes = {png_pixels(out / f"{j['name']}.png").shape for j in jobs}
    assert sizes == {(48, 64, 4), (60, 80, 4), (72, 96, 4)}   # the jobs' own sizes, and the scene's

    stamps = {p.name: p.stat().st_mtime_ns for p in out.iterdir() if p.name != "manifest.jsonl"}
    again = pa.render_many(jobs_file, out, workers=2)   # the API's run is the command's
    assert (again["skipped"], again["failed"]) == (30, 1)   # the broken job is tried again, and fails again
    assert {p.name: p.stat().st_mtime_ns for p in out.iterdir() if p.name != "manifest.jsonl"} == stamps
    assert [r["name"] for r in manifest(out)[31:]] == ["broken"]

    (scenes / "broken.toml").write_text((scenes / "sphere.toml").read_text())   # mended
    assert pa.render_many(jobs_file, out, workers=2)["failed"] == 0
    assert latest(out)["broken"]["status"] == "done"
    lines = (out / "manifest.jsonl").stat().st_mtime_ns
    last = run_batch(jobs_file, out, "--workers", "1")
    assert last.returncode == 0 and "31 skipped" in last.stderr
    assert (out / "manifest.jsonl").stat().st_mtime_ns == lines   # nothing to do: nothing written


def test_sigterm_mid_run_stops_cleanly_and_the_next_run_finishes_the_rest(scenes, tmp_path):
    jobs = [{"name": f"big{i:02d}", "scene": "scenes/sphere.toml", "method": METHODS[i % 5], "width": 480,
             "height": 360, "outputs": ["png", "depth"]} for i in range(60)]
    jobs_file = write_jobs(tmp_path / "jobs.jsonl", jobs)
    out = tmp_path / "out"
    proc = subprocess.Popen([*APP, "batch", str(jobs_file), "--out", str(out), "--workers", "2"],
                            stderr=subprocess.PIPE, text=True, env=run_env())
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        m = out / "manifest.jsonl"
        if m.exists() and len(m.read_text().splitlines()) >= 3:
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 128 + signal.SIGTERM, err
    first = manifest(out)
    assert 3 <= len(first) < 60, "the run ended before the signal: nothing was stopped"
    assert all(r["status"] == "done" for r in first)
    assert temp_files(out) == []
    for r in first:   # each job the manifest calls done has its files, whole
        assert png_pixels(out / f"{r['name']}.png").shape == (360, 480, 4)
        assert np.load(out / f"{r['name']}.depth.npy").shape == (360, 480)
    for p in out.glob("*.npy"):   # any other file (a job stopped between its two files) is whole too
        np.load(p)

    rest = pa.render_many(jobs_file, out, workers=2)
    assert (rest["skipped"], rest["done"], rest["failed"]) == (len(first), 60 - len(first), 0)
    assert {n for n, r in latest(out).items() if r["status"] == "done"} == {j["name"] for j in jobs}
    assert len(manifest(out)) == 60   # the stopped jobs once each: none was recorded twice
    assert temp_files(out) == []


def test_a_worker_that_dies_has_its_job_retried_in_a_fresh_worker_and_the_run_goes_on(scenes, tmp_path,
                                                                                      monkeypatch):
    jobs = [{"name": f"j{i}", "scene": "scenes/sphere.toml", "method": METHODS[i % 5]} for i in range(8)]
    jobs_file = write_jobs(tmp_path / "jobs.jsonl", jobs)
    marker = tmp_path / "crashed-once"
    monkeypatch.setenv(worker.CRASH_HOOK, f"j3:{marker}")
    once = pa.render_many(jobs_file, tmp_path / "once", workers=2)
    assert marker.exists()   # j3's first worker did exit (os._exit) before rendering it
    assert (once["done"], once["failed"]) == (8, 0)
    assert all(r["status"] == "done" for r in manifest(tmp_path / "once")) and len(manifest(tmp_path / "once")) == 8

    monkeypatch.setenv(worker.CRASH_HOOK, "j3")
    always = run_batch(jobs_file, tmp_path / "always", "--workers", "2")
    assert always.returncode == 1
    records = latest(tmp_path / "always")
    assert [n for n, r in records.items() if r["status"] == "failed"] == ["j3"]
    assert "died running it, 2 times (exit status 70)" in records["j3"]["error"]
    assert len(records) == 8 and temp_files(tmp_path / "always") == []


@pytest.mark.parametrize("line, message", [
    ('{"name": "a", "scene": "scenes/sphere.toml"', "jobs.jsonl:2: not JSON"),
    ('{"name": "a", "scene": "scenes/sphere.toml", "colour": 1}', "jobs.jsonl:2: unknown key 'colour'"),
    ('{"name": "sub/a", "scene": "scenes/sphere.toml"}', "jobs.jsonl:2: name 'sub/a' holds a path separator"),
    ('{"name": "..", "scene": "scenes/sphere.toml"}', "jobs.jsonl:2: name '..' starts with '.'"),
    ('{"name": "first", "scene": "scenes/sphere.toml"}', "jobs.jsonl:2: name 'first' is also the name of the job "
                                                         "at "),
    ('{"name": "a", "scene": "scenes/sphere.toml", "method": "fast"}', "jobs.jsonl:2: method 'fast' is unknown"),
    ('{"name": "a", "scene": "scenes/sphere.toml", "camera": {"zoom": 2}}', "jobs.jsonl:2: camera: unknown key "
                                                                           "'zoom'"),
    ('{"name": "a", "scene": "scenes/sphere.toml", "outputs": ["png", "normals"]}', "jobs.jsonl:2: outputs: "
                                                                                   "unknown output 'normals'"),
    ('{"name": "a", "scene": "scenes/sphere.toml", "width": 0}', "jobs.jsonl:2: width: expected an integer"),
    ('{"name": "a", "scene": "scenes/notes.docx"}', "jobs.jsonl:2: scene 'scenes/notes.docx': neither a scene file"),
    ('{"scene": "scenes/sphere.toml"}', "jobs.jsonl:2: name: missing"),
    ('["a", "scenes/sphere.toml"]', "jobs.jsonl:2: expected a JSON object"),
])
def test_a_bad_jobs_file_is_refused_in_one_line_naming_its_line_before_any_job_runs(scenes, tmp_path, line,
                                                                                     message):
    jobs_file = tmp_path / "jobs.jsonl"
    jobs_file.write_text('{"name": "first", "scene": "scenes/sphere.toml"}\n' + line + "\n"
                         '{"name": "last", "scene": "scenes/sphere.toml"}\n')
    with pytest.raises(pa.InputError) as e:
        pa.render_many(jobs_file, tmp_path / "out")
    assert str(e.value).startswith(f"{tmp_path}{os.sep}{message}"), e.value
    assert not (tmp_path / "out").exists()   # refused before anything was made


def test_the_command_line_refuses_a_bad_jobs_file_with_status_2_and_one_line(scenes, tmp_path):
    jobs_file = write_jobs(tmp_path / "jobs.jsonl", [{"name": "a", "scene": "scenes/sphere.toml"},
                                                     {"name": "a", "scene": "scenes/sphere.toml"}])
    run = run_batch(jobs_file, tmp_path / "out")
    assert run.returncode == 2
    assert run.stderr.splitlines() == [f"pyrender-app: error: {jobs_file}:2: name 'a' is also the name of the "
                                       f"job at {jobs_file}:1: a job's files are named by it"]
    assert not (tmp_path / "out").exists()


def test_ids_and_depth_equal_the_apis_on_both_engines(scenes, tmp_path):
    """A job's ids and depth are render(..., depth=True, ids=True)'s, bit for bit, on either engine."""
    jobs = [{"name": f"v-{engine}", "scene": str(scenes / "sphere.toml"), "engine": engine,
             "outputs": ["png", "depth", "ids"]} for engine in ("gl", "scanline")]
    summary = pa.render_many(jobs, tmp_path / "out", workers=1)
    assert summary["done"] == 2 and summary["failed"] == 0
    with pa.OffscreenRenderer() as r:
        for engine in ("gl", "scanline"):
            rgba, depth, ids = r.render(pa.load_scene(scenes / "sphere.toml"), engine=engine, depth=True, ids=True)
            got = np.load(tmp_path / "out" / f"v-{engine}.ids.npy")
            assert got.dtype == np.int32 and np.array_equal(got, ids)
            assert np.array_equal(got >= 0, rgba[..., 3] > 0) and (got == 0).any()
            assert np.load(tmp_path / "out" / f"v-{engine}.depth.npy").tobytes() == depth.tobytes()


def test_render_many_takes_job_dicts_and_returns_what_happened(scenes, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)   # job dicts' scene paths are relative to the current folder
    jobs = [{"name": "a", "scene": "scenes/sphere.toml", "outputs": ["depth"]},
            {"name": "b", "scene": "scenes/broken.toml"}]
    summary = pa.render_many(jobs, "out", workers=1)
    assert {k: summary[k] for k in ("jobs", "done", "failed", "skipped")} == {"jobs": 2, "done": 1, "failed": 1,
                                                                            "skipped": 0}
    assert summary["errors"]["b"].startswith(str(tmp_path / "scenes" / "broken.toml") + ": ")
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["a.depth.npy", "manifest.jsonl"]
    with pytest.raises(pa.InputError, match=r"^render_many: jobs\[1\]: unknown key 'nmae'"):
        pa.render_many([jobs[0], {"nmae": "c", "scene": "scenes/sphere.toml"}], "out")
    with pytest.raises(pa.InputError, match=r"^render_many: executor 'spark' is unknown"):
        pa.render_many(jobs, "out", executor="spark")
    with pytest.raises(pa.InputError, match=r"^render_many: address: .*with executor='dask'"):
        pa.render_many(jobs, "out", address="tcp://127.0.0.1:8786")


def test_a_worker_keeps_its_renderer_programs_and_scene_from_job_to_job(scenes, tmp_path):
    """In one process, as a pool worker runs them: the second job of a scene loads nothing,
    uploads nothing new for the same eye, and compiles nothing for the same method."""
    (job,) = read_jobs(write_jobs(tmp_path / "jobs.jsonl", [{"name": "x", "scene": "scenes/sphere.toml"}]))
    s = worker.state()
    assert worker.run_job(job, str(tmp_path))["status"] == "done"
    scene = s.scenes[job.scene]
    with s.renderer.gl() as gl:
        programs, uploads = len(gl.programs), gl.uploads
    first = (tmp_path / "x.png").read_bytes()
    assert worker.run_job(job, str(tmp_path))["status"] == "done"
    assert s.scenes[job.scene] is scene and len(s.scenes) == 1
    with s.renderer.gl() as gl:
        assert (len(gl.programs), gl.uploads) == (programs, uploads)
    assert (tmp_path / "x.png").read_bytes() == first


def test_the_pool_hands_a_worker_jobs_of_the_scene_it_holds():
    class J:
        def __init__(self, scene, i):
            self.scene, self.i = scene, i

    q = _Queue([J("a", 0), J("b", 1), J("a", 2), J("b", 3), J("a", 4), J("c", 5)])
    first = q.take(None, held=set())
    second = q.take(None, held={"a"})
    assert (first.scene, second.scene) == ("a", "b")   # a second worker starts on a scene no one holds
    assert [q.take("a", {"b"}).i, q.take("b", {"a"}).i, q.take("a", {"b"}).i] == [2, 3, 4]
    assert q.take("a", {"b"}).scene == "c" and len(q) == 0   # a's jobs are gone: the next scene


def test_a_torn_manifest_line_is_passed_over_and_the_next_record_starts_a_line(tmp_path):
    (tmp_path / "manifest.jsonl").write_text('{"name": "a", "status": "done", "error": null, "seconds": 1}\n'
                                             '{"name": "b", "stat')
    m = Manifest(tmp_path)
    assert m.status == {"a": "done"}
    m.append({"name": "b", "status": "done", "error": None, "seconds": 0.5})
    assert Manifest(tmp_path).status == {"a": "done", "b": "done"}
    assert (tmp_path / "manifest.jsonl").read_text().splitlines()[-1].startswith('{"name": "b", "status"')


def test_a_killed_workers_temp_files_are_removed_and_no_one_elses(tmp_path):
    (job,) = read_jobs(write_jobs(tmp_path / "jobs.jsonl", [{"name": "v[1]", "scene": "s.toml",
                                                              "outputs": ["png", "depth"]}]))
    left = [".v[1].png.k2j3.tmp.png", ".v[1].depth.npy.x9.tmp.npy"]
    kept = [".v1.png.k2j3.tmp.png", "v[1].png", ".other.png.a.tmp.png"]
    for name in left + kept:
        (tmp_path / name).write_text("x")
    remove_temp_files(job, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != "jobs.jsonl") == sorted(kept)


def test_progress_on_a_terminal_is_a_bar_with_images_per_second(scenes, tmp_path):
    import pty

    jobs_file = write_jobs(tmp_path / "jobs.jsonl", [{"name": f"p{i}", "scene": "scenes/sphere.toml"}
                                                     for i in range(3)])
    master, slave = pty.openpty()
    proc = subprocess.Popen([*APP, "batch", str(jobs_file), "--out", str(tmp_path / "out"), "--workers", "1"],
                            stderr=slave, stdout=subprocess.DEVNULL, env=run_env(COLUMNS="100"))
    os.close(slave)
    seen = b""
    while True:
        try:
            chunk = os.read(master, 4096)
        except OSError:
            break
        if not chunk:
            break
        seen += chunk
    assert proc.wait(timeout=120) == 0
    text = seen.decode("utf-8", "replace")
    assert "━" in text or "\x1b[" in text   # rich drew its bar (box characters, cursor control)
    assert "3 done, 0 failed of 3 jobs" in text and "images/s" in text
