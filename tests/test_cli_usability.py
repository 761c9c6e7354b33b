"""What a new user meets at the command line: closed pipes, usage errors, what render
wrote, mesh errors that say where the mesh was named."""

from __future__ import annotations

import subprocess

import pytest

from helpers import APP, MINIMAL_SCENE, run_env, write_scene


def _closed_stdout(args, cwd):
    """Run with stdout a pipe whose read end is already closed: every write is EPIPE."""
    p = subprocess.Popen(APP + args, cwd=cwd, env=run_env(), stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    p.stdout.close()
    err = p.stderr.read()
    return p.wait(timeout=120), err


@pytest.mark.parametrize("args", [["methods"], ["render", "scene.toml", "--output", "x.png"]])
def test_output_closed_early_exits_quietly(tmp_path, args):
    write_scene(tmp_path, MINIMAL_SCENE)
    status, err = _closed_stdout(args, tmp_path)
    assert status == 0, err
    assert err == ""
    if args[0] == "render":
        assert (tmp_path / "x.png").stat().st_size > 0  # the work is done before the print


def test_usage_error_names_the_program_once(tmp_path):
    write_scene(tmp_path, MINIMAL_SCENE)
    p = subprocess.run(APP + ["render", "scene.toml", "-o", "x.png"], cwd=tmp_path, env=run_env(),
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert lines[0].startswith("pyrender-app: error: render: unrecognized arguments: -o x.png")
    assert lines[0].count("pyrender-app:") == 1
    assert not (tmp_path / "x.png").exists()


def test_render_prints_each_file_it_wrote(tmp_path):
    write_scene(tmp_path, MINIMAL_SCENE)
    p = subprocess.run(APP + ["render", "scene.toml", "--output", "a.png", "--raw", "b.npy"], cwd=tmp_path,
                       env=run_env(), capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert sorted(p.stdout.splitlines()) == ["wrote a.png", "wrote b.npy"]
    assert (tmp_path / "a.png").is_file() and (tmp_path / "b.npy").is_file()
    p = subprocess.run(APP + ["render", "scene.toml"], cwd=tmp_path, env=run_env(),
                       capture_output=True, text=True, timeout=120)
    assert p.stdout.splitlines() == ["wrote scene-phong.png"] and (tmp_path / "scene-phong.png").is_file()


@pytest.mark.parametrize("name, data", [("empty.obj", b""), ("two.obj", b"v 0 0 0\nv 1 0 0\n"),
                                        ("corrupt.ply", bytes(range(256)) * 3)])
def test_mesh_read_error_names_scene_file_and_key(tmp_path, name, data):
    (tmp_path / name).write_bytes(data)
    scene = MINIMAL_SCENE.replace('primitive = "icosphere"\nsubdivisions = 2', f'path = "{name}"')
    write_scene(tmp_path, scene, "my_scene.toml")
    p = subprocess.run(APP + ["render", "my_scene.toml", "--raw", "x.npy"], cwd=tmp_path, env=run_env(),
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2
    line, = p.stderr.strip().splitlines()
    assert line.startswith("pyrender-app: error: my_scene.toml: [mesh].path ") and name in line, line
    assert "Traceback" not in p.stderr and not (tmp_path / "x.npy").exists()


def test_closed_stdout_keeps_the_commands_own_status(tmp_path):
    status, err = _closed_stdout(["render", "missing.toml", "--output", "x.png"], tmp_path)
    assert status == 2
    assert err.startswith("pyrender-app: error: missing.toml") and len(err.strip().splitlines()) == 1
