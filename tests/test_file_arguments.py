"""The API's file arguments: save_png's path as `render --output` takes it, the loaders' path,
and pa.show's viewer, each failing with one InputError line naming the call and keyword
(not IsADirectoryError, FileNotFoundError, PIL's ValueError or a bare TypeError), and
writing nothing where it fails."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from PIL import Image

import pyrender_app as pa
from pyrender_app.constants import SHOWN_PICTURES

RGBA = np.full((3, 4, 4), 0.5, np.float32)


@pytest.mark.parametrize("name, rgba, message", [
    ("{d}", RGBA, r"save_png: path: .* is a folder: name a \.png file in it"),
    ("{d}/missing/x.png", RGBA, r"save_png: path: .*missing/x\.png: folder .*missing does not exist"),
    ("", RGBA, r"save_png: path: expected a file name, got ''"),
    ("{d}/x.jpg", RGBA, r"save_png: path: .*x\.jpg must name a \.png file"),
    ("{d}/x.png", np.zeros((0, 0, 4), np.float32), r"save_png: rgba: the image has no pixels \(shape \(0, 0, 4\)\)"),
])
def test_save_png_refuses_in_one_line_and_writes_nothing(tmp_path, name, rgba, message):
    with pytest.raises(pa.InputError, match="^" + message):
        pa.save_png(rgba, name.format(d=tmp_path))
    assert not list(tmp_path.iterdir())


def test_save_png_where_the_system_refuses_the_name(tmp_path):
    with pytest.raises(pa.InputError, match=r"^save_png: path: cannot write .*aaa\.png \(File name too long\)$"):
        pa.save_png(RGBA, tmp_path / ("a" * 300 + ".png"))
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("call, name", [
    (lambda: pa.load_objects(123), "load_objects"), (lambda: pa.Mesh.load(None), "Mesh.load"),
    (lambda: pa.Mesh.load(b"x.obj"), "Mesh.load"), (lambda: pa.load_scene(b"x.toml"), "load_scene"),
    (lambda: pa.load_objects(""), "load_objects"),
])
def test_a_path_that_is_no_file_name(call, name):
    with pytest.raises(pa.InputError, match=f"^{name}: path: expected a file name, got "):
        call()


def _show(tmp_path, viewer_body: str, calls: int = 1):
    """pa.show in a fresh process (no IPython) with DISPLAY set and `xdg-open` the given shell
    script, the way xdg-open answers (its exit status: 0 opened, 3 no tool, 4 failed)."""
    bin_dir, tmp = tmp_path / "bin", tmp_path / "tmp"
    bin_dir.mkdir()
    tmp.mkdir()
    opener = bin_dir / "xdg-open"
    opener.write_text("#!/bin/sh\n" + viewer_body)
    opener.chmod(0o755)
    code = textwrap.dedent(f"""
        import numpy as np, pyrender_app as pa
        for _ in range({calls}):
            try:
                print(pa.show(np.full((3, 4, 4), 0.5, np.float32)))
            except pa.InputError as e:
                print("InputError", e)
    """)
    env = dict(os.environ, DISPLAY=":99", PATH=f"{bin_dir}{os.pathsep}{os.environ['PATH']}", TMPDIR=str(tmp))
    env.pop("WAYLAND_DISPLAY", None)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return out.stdout.splitlines(), [p for p in tmp.rglob("*") if p.is_file()]


def test_show_without_a_working_viewer_says_so_and_leaves_no_file(tmp_path):
    lines, left = _show(tmp_path, "echo \"xdg-open: no method available for opening '$1'\" >&2\nexit 3\n")
    assert lines == ["InputError show: the system image viewer (xdg-open) could not open the picture "
                     "(exit status 3): use save_png(rgba, path) and open the file"]
    assert left == []


def test_show_with_a_viewer_hands_it_a_png_and_keeps_a_few(tmp_path):
    seen = tmp_path / "seen"
    seen.mkdir()
    lines, left = _show(tmp_path, f'cp "$1" "{seen}/$(basename "$1")"\n', calls=SHOWN_PICTURES + 4)
    assert lines == ["viewer"] * (SHOWN_PICTURES + 4)
    shown = sorted(seen.iterdir())
    assert len(shown) == SHOWN_PICTURES + 4
    assert all(np.asarray(Image.open(p)).shape == (3, 4, 4) for p in shown)
    assert len(left) == SHOWN_PICTURES                 # the newest kept for viewers still reading them
