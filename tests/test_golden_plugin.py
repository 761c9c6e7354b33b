"""The golden-picture plugin as a test writer meets it: real pytest runs in fresh folders (pytester).

The plugin is the one installed with the package (entry point pytest11), loaded by
each inner run on its own, as in any project of this environment. The inner runs
that render do so in a subprocess (their own GL context, as a user's run); those
that only feed arrays run in this process.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import png
import pytest

from helpers import REPO

pytest_plugins = ["pytester"]

# A user's first golden test, as docs/testing.md gives it.
FIRST_TEST = '''
from pathlib import Path
import pyrender_app as pa

def test_torus(golden, offscreen_renderer):
    scene = pa.load_scene(Path(__file__).with_name("scene.toml"))
    golden.check(offscreen_renderer.render(scene, method="phong"), "torus")
'''

KEY_LIGHT = "intensity = 0.8"   # the demo's directional light
QUIET = ("-p", "no:cacheprovider")   # nothing in the folder but what the plugin writes


def _scene_text(intensity: float = 0.8) -> str:
    text = (REPO / "assets" / "demo.toml").read_text()
    assert KEY_LIGHT in text
    text = text.replace(KEY_LIGHT, f"intensity = {intensity!r}")
    return text.replace("width = 640", "width = 96").replace("height = 480", "height = 72")


@pytest.fixture
def folder(pytester, monkeypatch):
    """A fresh folder holding only scene.toml and test_scene.py (the first test)."""
    monkeypatch.setenv("PYTHONDONTWRITEBYTECODE", "1")
    pytester.path.joinpath("scene.toml").write_text(_scene_text())
    pytester.makepyfile(test_scene=FIRST_TEST)
    return pytester


def _run(pytester, *args):
    return pytester.runpytest_subprocess(*QUIET, *args, timeout=300)


def _files(root: Path) -> set:
    return {p.relative_to(root).as_posix() for p in root.rglob("*") if p.is_file()}


def _error_line(result, start: str) -> str:
    """The first `E   ...` line of the output that starts with `start` (after the E)."""
    for line in result.outlines:
        m = re.match(r"E\s+(.*)", line)
        if m and m.group(1).startswith(start):
            return m.group(1)
    raise AssertionError(f"no E line starting {start!r} in:\n" + "\n".join(result.outlines))


def _png_info(path: Path) -> dict:
    w, h, _, info = png.Reader(filename=str(path)).read()
    return {"size": (w, h), "bitdepth": info["bitdepth"], "planes": info["planes"], "gamma": info.get("gamma")}


def test_a_fresh_folder_update_pass_fail_and_a_missing_golden(folder):
    root = folder.path
    golden = root / "golden" / "torus.png"

    r = _run(folder)   # no golden yet: fails with the command that writes it
    r.assert_outcomes(failed=1)
    assert "`pytest --update-golden test_scene.py::test_torus` writes it" in _error_line(r, "AssertionError: golden")

    r = _run(folder, "--update-golden")
    r.assert_outcomes(passed=1)
    r.stdout.fnmatch_lines(["written golden/torus.png", "1 written or replaced, 0 unchanged*"])
    assert _png_info(golden) == {"size": (96, 72), "bitdepth": 16, "planes": 4, "gamma": 1.0}
    written = golden.read_bytes()

    _run(folder).assert_outcomes(passed=1)
    assert not (root / "golden-report").exists()   # the first run's picture went with the pass

    # inside the tolerance: the key light 0.01% brighter moves pixels by < 1e-4
    (root / "scene.toml").write_text(_scene_text(0.8 * 1.0001))
    _run(folder).assert_outcomes(passed=1)
    r = _run(folder, "--update-golden")   # within tolerance: the golden is left as it is
    r.stdout.fnmatch_lines(["0 written or replaced, 1 unchanged*"])
    assert golden.read_bytes() == written

    (root / "scene.toml").write_text(_scene_text(0.8 * 0.6))
    r = _run(folder)
    r.assert_outcomes(failed=1)
    first = _error_line(r, "AssertionError: torus.png:")
    m = re.search(r"torus\.png: (\d+) of (\d+) covered pixels differ by more than 0\.002 \(edges may move 1 "
                  r"pixel\); "
                  r"the largest difference is ([0-9.e-]+) at x=(\d+), y=(\d+); expected, actual and difference "
                  r"pictures in (\S+)$", first)
    assert m, first
    n, covered, largest = int(m.group(1)), int(m.group(2)), float(m.group(3))
    assert 0.5 * covered < n <= covered and 0.05 < largest < 0.5   # the key light lights most of the torus
    report = root / m.group(6)
    assert report == root / "golden-report" / "test_scene" / "torus"
    assert _files(report) == {"expected.png", "actual.png", "difference.png"}
    from PIL import Image
    with Image.open(report / "expected.png") as e, Image.open(report / "actual.png") as a:
        assert e.size == a.size == (96, 72) and np.asarray(e).mean() > np.asarray(a).mean()   # the dimmer one
    with Image.open(report / "difference.png") as d:
        assert d.size[1] > 72   # the heat map with its colour scale below it

    golden.unlink()
    r = _run(folder)
    r.assert_outcomes(failed=1)
    assert "--update-golden test_scene.py::test_torus" in _error_line(r, "AssertionError: golden picture")

    # nothing but the scene, the test, golden/ and the report folder (and pytester's captures)
    assert {f for f in _files(root) if not f.startswith(("golden/", "golden-report/"))} == \
        {"scene.toml", "test_scene.py", "stdout", "stderr"}


def test_pytest_n_2_writes_checks_and_reports(folder):
    folder.makepyfile(test_more=FIRST_TEST.replace("test_torus", "test_duff").replace('"phong"', '"duff"')
                      .replace('"torus")', '"torus-duff")'))
    r = _run(folder, "-n", "2", "--update-golden")
    r.assert_outcomes(passed=2)
    r.stdout.fnmatch_lines(["*2 written or replaced, 0 unchanged*"])
    assert _files(folder.path / "golden") == {"torus.png", "torus-duff.png"}
    _run(folder, "-n", "2").assert_outcomes(passed=2)
    (folder.path / "scene.toml").write_text(_scene_text(0.8 * 0.6))
    r = _run(folder, "-n", "2")
    r.assert_outcomes(failed=2)
    assert _files(folder.path / "golden-report") == {
        f"{t}/{n}/{p}" for t, n in (("test_scene", "torus"), ("test_more", "torus-duff"))
        for p in ("expected.png", "actual.png", "difference.png")}


# --- what only needs arrays: inner runs in this process ---------------------------------------

ARRAYS = '''
import numpy as np
from pyrender_app.testing import write_golden

def disc(w=16, h=12, level=0.5):
    y, x = np.mgrid[0:h, 0:w]
    img = np.zeros((h, w, 4), np.float32)
    inside = (x - w / 2) ** 2 + (y - h / 2) ** 2 < (min(w, h) / 3) ** 2
    img[inside] = (level, level * 0.8, level * 0.6, 1.0)
    return img
'''


def test_bad_input_is_one_line_naming_what_is_wrong(pytester):
    (pytester.path / "golden").mkdir()
    from pyrender_app.testing import write_golden
    from PIL import Image
    y = np.zeros((12, 16, 4), np.float32)
    y[..., 3] = 1
    write_golden(pytester.path / "golden" / "small.png", y[:6, :8])
    Image.fromarray(np.zeros((12, 16, 4), np.uint8)).save(pytester.path / "golden" / "eight.png")
    pytester.makepyfile(test_bad=ARRAYS + '''
import pytest

def test_size(golden): golden.check(disc(), "small")
def test_dtype(golden): golden.check((disc() * 255).astype(np.uint8), "a")
def test_shape(golden): golden.check(disc()[..., :3], "b")
def test_tuple(golden): golden.check((disc(), None), "c")
def test_slash(golden): golden.check(disc(), "sub/name")
def test_backslash(golden): golden.check(disc(), "sub\\\\name")
def test_dotdot(golden): golden.check(disc(), "..")
def test_negative(golden): golden.check(disc(), "d", max_abs=-1e-3)
def test_nan_tolerance(golden): golden.check(disc(), "e", flip=float("nan"))
def test_eight_bit(golden): golden.check(disc(), "eight")
def test_shift(golden): golden.check(disc(), "f", shift=1.5)
''')
    rec = pytester.inline_run(*QUIET, "--golden-report-dir", "rep")
    failed = {r.nodeid.split("::")[1]: r for r in rec.getfailures()}
    expect = {
        "test_size": "golden.check: golden picture golden/small.png is 8x6 pixels, the image checked 16x12",
        "test_dtype": "golden.check: rgba: expected a float (height, width, 4) RGBA image as render returns it, "
                      "got an array of shape (12, 16, 4) and dtype uint8",
        "test_shape": "golden.check: rgba: expected a float (height, width, 4) RGBA image as render returns it, "
                      "got an array of shape (12, 16, 3) and dtype float32",
        "test_tuple": "golden.check: rgba: expected a float (height, width, 4) RGBA image",
        "test_slash": "golden.check: name: expected a file name without a folder",
        "test_backslash": "golden.check: name: expected a file name without a folder",
        "test_dotdot": "golden.check: name: expected a file name without a folder",
        "test_negative": "golden.check: max_abs: expected a number >= 0 or None, got -0.001",
        "test_nan_tolerance": "golden.check: flip: expected a number >= 0 or None, got nan",
        "test_shift": "golden.check: shift: expected a whole number of pixels in [0, 3], got 1.5",
        "test_eight_bit": "golden.check: golden/eight.png: expected a 16-bit linear RGBA PNG as --update-golden writes it, "
                          "got 8-bit RGBA: write it again with --update-golden",
    }
    assert set(failed) == set(expect)
    for name, start in expect.items():
        crash = failed[name].longrepr.reprcrash
        assert crash.message.startswith("pyrender_app.errors.InputError: " + start), (name, crash.message)
        assert "\n" not in crash.message
        assert crash.path.endswith("test_bad.py"), (name, crash.path)   # the user's line, not the plugin's
    assert not (pytester.path / "rep").exists()   # bad input writes nothing
    assert sorted(p.name for p in (pytester.path / "golden").iterdir()) == ["eight.png", "small.png"]


def test_two_tests_with_one_golden_name_are_an_error_not_an_overwrite(pytester):
    pytester.makepyfile(test_two=ARRAYS + '''
def test_a(golden): golden.check(disc(level=0.5), "same")
def test_b(golden): golden.check(disc(level=0.9), "same")
def test_twice(golden):
    golden.check(disc(), "twice")
    golden.check(disc(), "twice")
''')
    rec = pytester.inline_run(*QUIET, "--update-golden")
    rec.assertoutcome(passed=1, failed=2)
    msgs = {r.nodeid.split("::")[1]: r.longrepr.reprcrash.message
            for r in rec.getreports("pytest_runtest_logreport") if r.failed}
    assert "golden/same.png is already the golden of test_two.py::test_a" in msgs["test_b"]
    assert "twice.png: checked twice in this test" in msgs["test_twice"]
    from pyrender_app.testing import read_golden
    assert read_golden(pytester.path / "golden" / "same.png")[6, 8, 0] == pytest.approx(0.5, abs=1e-4)   # test_a's


def test_two_xdist_workers_writing_one_golden_fail_the_run(pytester, monkeypatch):
    """Under xdist each worker sees only its own tests: the clash is found when they report back."""
    monkeypatch.setenv("PYTHONDONTWRITEBYTECODE", "1")
    pytester.makepyfile(test_two=ARRAYS + '''
import pytest

@pytest.mark.xdist_group("one")
def test_a(golden): golden.check(disc(level=0.5), "same")

@pytest.mark.xdist_group("two")
def test_b(golden): golden.check(disc(level=0.9), "same")
''')
    r = pytester.runpytest_subprocess(*QUIET, "-n", "2", "--dist", "loadgroup", "-v", "--update-golden",
                                      timeout=300)
    out = r.stdout.str()
    assert r.ret == pytest.ExitCode.TESTS_FAILED, out
    assert {"[gw0]", "[gw1]"} <= set(re.findall(r"\[gw\d\]", out))   # one test on each worker
    assert re.search(r"golden: golden/same\.png is the golden of two tests, test_two\.py::test_[ab]\S* and "
                     r"test_two\.py::test_[ab]\S*: they overwrite each other", out), out


def test_an_image_differing_only_in_coverage_fails(pytester):
    pytester.makepyfile(test_cov=ARRAYS + '''
import numpy as np

def test_write(golden): golden.check(disc(level=0.0), "black")
''')
    pytester.inline_run(*QUIET, "--update-golden").assertoutcome(passed=1)
    pytester.makepyfile(test_cov=ARRAYS + '''
def test_write(golden):
    img = disc(level=0.0)
    img[0, 0, 3] = 1.0   # one more pixel covered, black like the others
    golden.check(img, "black")
''')
    rec = pytester.inline_run(*QUIET)
    rec.assertoutcome(failed=1)
    msg = rec.getfailures()[0].longrepr.reprcrash.message
    assert "black.png: 1 of 46 covered pixels differ by more than 0.002 (edges may move 1 pixel), 1 covered in " \
        "one image only; the largest difference is 1 at x=0, y=0" in msg


def test_the_ini_options_move_the_goldens_and_the_report(pytester, monkeypatch):
    pytester.makeini("[pytest]\ngolden_dir = pictures\ngolden_report_dir = out/report\n")
    sub = pytester.mkpydir("sub")
    (sub / "test_ini.py").write_text(ARRAYS + '''
import os
def test_a(golden): golden.check(disc(level=float(os.environ.get("LEVEL", "0.5"))), "a")
def test_reader(golden): golden.check(disc(), "never", update=False)
''')
    rec = pytester.inline_run(*QUIET, "--update-golden")
    rec.assertoutcome(passed=1, failed=1)
    assert "golden picture pictures/never.png does not exist: this check does not write it (update=False)" in \
        rec.getfailures()[0].longrepr.reprcrash.message
    assert sorted(p.name for p in (pytester.path / "pictures").iterdir()) == ["a.png"]
    monkeypatch.setenv("LEVEL", "0.9")
    rec = pytester.inline_run(*QUIET, "-k", "test_a")
    rec.assertoutcome(failed=1)
    assert "pictures in out/report/sub/test_ini/a" in rec.getfailures()[0].longrepr.reprcrash.message
    assert sorted(p.name for p in (pytester.path / "out/report/sub/test_ini/a").iterdir()) == \
        ["actual.png", "difference.png", "expected.png"]


def test_the_plugin_loads_without_numpy_gl_or_matplotlib():
    """pytest imports the plugin in every run of any project in this environment."""
    code = ("import sys, pyrender_app.testing.plugin; "
            "print(sorted({m.split('.')[0] for m in sys.modules} & "
            "{'numpy', 'moderngl', 'numba', 'matplotlib', 'PIL', 'png', 'flip_evaluator', 'scipy', 'trimesh'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_the_entry_point_names_the_plugin():
    from importlib.metadata import entry_points
    assert [e.value for e in entry_points(group="pytest11") if e.name == "pyrender_app"] == \
        ["pyrender_app.testing.plugin"]
