"""`compare`: report.json's exact schema from a real small run, its pictures, and bad input."""

import json
import subprocess

import numpy as np
import pytest
from helpers import APP, run_env, write_scene
from PIL import Image

from pyrender_app import cli
from pyrender_app.shading import methods as M

# A coarse sphere (80 triangles) so interpolated normals are far from unit length,
# a point light and a local viewer so L and V vary per fragment. 48x36 pixels.
SCENE = """
[mesh]
primitive = "icosphere"
subdivisions = 1

[[lights]]
type = "point"
position = [1.5, 1.5, 2.5]

[[lights]]
type = "directional"
direction = [0.3, -0.5, -1.0]
intensity = 0.5

[camera]
position = [0.0, 0.0, 2.6]
width = 48
height = 36
viewer = "local"
"""

REPORT_KEYS = {"scene", "width", "height", "reference", "engine", "precision", "reference_sampling", "methods"}
METHOD_KEYS = {"max_abs_error", "rmse", "flip_mean", "nan_pixels", "covered_pixels"}


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    d = tmp_path_factory.mktemp("compare")
    scene = write_scene(d, SCENE)
    out = d / "out"
    assert cli.main(["compare", str(scene), "--out", str(out)]) == 0
    return scene, out, json.loads((out / "report.json").read_text())


def test_report_schema(compared):
    scene, out, r = compared
    assert set(r) == REPORT_KEYS
    assert r["scene"] == str(scene) and r["reference"] == "phong"
    assert (r["engine"], r["precision"]) == ("gl", "float32") and "perspective-correct" in r["reference_sampling"]
    assert (r["width"], r["height"]) == (48, 36)
    assert list(r["methods"]) == list(M.NAMES)          # default: all, in registry order
    for name, m in r["methods"].items():
        assert set(m) == METHOD_KEYS, name
        assert all(isinstance(m[k], float) for k in ("max_abs_error", "rmse", "flip_mean")), name
        assert all(type(m[k]) is int for k in ("nan_pixels", "covered_pixels")), name


def test_report_numbers_tell_exact_from_approximate(ctx, compared):
    scene, out, r = compared
    from pyrender_app.shading.reference import reference_image
    from pyrender_app.gl.renderer import Renderer
    from pyrender_app.scene.scene import load_scene

    s = load_scene(scene)
    renderer = Renderer(ctx)
    tri, _ = renderer.gbuffer(s)
    ms = r["methods"]
    for name, m in ms.items():
        assert m["covered_pixels"] == int((tri >= 0).sum()) > 0
        assert m["nan_pixels"] == 0
        assert 0.0 <= m["rmse"] <= m["max_abs_error"] <= 1.0
    # phong and duff equal float64 Phong up to float32 rounding (1e-4 is ~40 float32 ulps of 1:
    # rounding in N, L, V, R and the pow amplifies ulps by the exponent 40).
    for name in ("phong", "duff"):
        assert ms[name]["max_abs_error"] < 1e-4, name
        assert ms[name]["flip_mean"] < 1e-3, name
    # on 80 triangles not normalizing is visibly wrong: the error floor lies far above rounding
    for name in ("gouraud", "unnormalized", "newton", "hybrid", "reflection"):
        assert ms[name]["max_abs_error"] > 1e-3, name
    assert ms["unnormalized"]["rmse"] > ms["newton"]["rmse"]   # one Newton step helps
    # the report's numbers are of this method against the independent float64 Phong
    ref = np.clip(reference_image(renderer, s)[..., :3], 0, 1)
    from pyrender_app.shading.options import Options
    img = np.clip(renderer.render(s, Options("newton"))[..., :3], 0, 1)
    cov = tri >= 0
    assert ms["newton"]["max_abs_error"] == pytest.approx(np.abs(ref - img)[cov].max(), rel=1e-6)


def test_pictures_and_page(compared):
    scene, out, r = compared
    names = list(r["methods"])
    for name in names:
        im = Image.open(out / f"{name}.png")
        assert im.size == (48, 36) and im.mode == "RGBA"
        for kind in ("diff", "flip"):
            heat = Image.open(out / f"{name}-{kind}.png")
            assert heat.width >= 48 and heat.height > 36        # picture plus its colour scale
    grid = Image.open(out / "grid.png")
    assert grid.height > grid.width                               # one row per method, plus the reference
    page = (out / "index.html").read_text()
    for name in names:
        assert f"<td>{name}</td>" in page and f"{name}-diff.png" in page and f"{name}-flip.png" in page
    for src in ("reference.png", "grid.png"):
        assert src in page and (out / src).exists()


def test_method_subset_in_given_order(tmp_path):
    scene = write_scene(tmp_path, SCENE)
    out = tmp_path / "out"
    assert cli.main(["compare", str(scene), "--methods", "reflection,phong", "--out", str(out)]) == 0
    r = json.loads((out / "report.json").read_text())
    assert list(r["methods"]) == ["reflection", "phong"]
    assert not (out / "gouraud.png").exists()


def _one_line_error(capsys, argv, *needles):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    for n in needles:
        assert n in err
    return err


def test_missing_scene_exits_2_without_output(tmp_path):
    out = tmp_path / "out"
    p = subprocess.run(APP + ["compare", str(tmp_path / "nope.toml"), "--out", str(out)],
                       capture_output=True, text=True, env=run_env(), timeout=120)
    assert p.returncode == 2
    assert len(p.stderr.strip().splitlines()) == 1 and "nope.toml" in p.stderr
    assert not out.exists()


def test_unknown_method_exits_2_and_leaves_old_report(tmp_path, capsys):
    scene = write_scene(tmp_path, SCENE)
    out = tmp_path / "out"
    out.mkdir()
    (out / "report.json").write_text("old")
    _one_line_error(capsys, ["compare", str(scene), "--methods", "phong,blinnphong", "--out", str(out)],
                    "--methods", "blinnphong")
    assert (out / "report.json").read_text() == "old"


def test_unwritable_out_exits_2(tmp_path, capsys):
    scene = write_scene(tmp_path, SCENE)
    blocker = tmp_path / "file"
    blocker.write_text("x")
    _one_line_error(capsys, ["compare", str(scene), "--out", str(blocker)], str(blocker))
    _one_line_error(capsys, ["compare", str(scene), "--out", str(blocker / "sub")], "--out")
    assert blocker.read_text() == "x"
