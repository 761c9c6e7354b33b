"""`pyrender-app render` writes what docs/scene-format.md says.

raw: float32 (H, W, 4), row 0 the top, linear RGB before clamping, alpha =
coverage with RGB 0 where uncovered. PNG: RGB clamped, 8 bits, no gamma,
alpha = coverage. Most cases call cli.main in this process (one GL context);
the console script and `python -m` run as real subprocesses.
"""

from __future__ import annotations

import subprocess

import numpy as np
import pytest
from PIL import Image

from helpers import APP, PYTHON, run_env, srgb_curve, write_scene
from pyrender_app import cli
from pyrender_app.shading import methods as M

# A plane in the upper half of the view only (the camera at z = 3 sees
# |y| < 3 tan 22.5 = 1.24 at z = 0): row 0 must be where it shows.
# A head-on light of intensity 3 with ks = 1 makes RGB > 1 on it.
UPPER = """
[mesh]
primitive = "plane"
size = [1.2, 0.6]
translate = [0.2, 0.6, 0.0]
[material]
color = [0.9, 0.5, 0.2]
ks = 1.0
shininess = 5.0
[[lights]]
type = "directional"
direction = [0.0, 0.0, -1.0]
intensity = 3.0
[camera]
width = 64
height = 48
"""

# A sphere with a soft light: every shade from dark to bright, for the PNG encoding.
SPHERE = """
[mesh]
primitive = "icosphere"
subdivisions = 3
[material]
ks = 0.0
kd = 0.9
[[lights]]
type = "directional"
direction = [1.0, -0.5, -1.0]
[camera]
width = 80
height = 60
"""


def render(tmp_path, text, *extra, name="scene.toml"):
    scene = write_scene(tmp_path, text, name)
    raw, png = tmp_path / "out.npy", tmp_path / "out.png"
    status = cli.main(["render", str(scene), "--raw", str(raw), "--output", str(png), *extra])
    assert status == 0
    return np.load(raw), np.asarray(Image.open(png)), Image.open(png)


def test_raw_layout_and_row_zero_at_the_top(tmp_path):
    raw, _, _ = render(tmp_path, UPPER)
    assert raw.dtype == np.float32 and raw.shape == (48, 64, 4)
    rows = np.flatnonzero(raw[..., 3].any(axis=1))
    cols = np.flatnonzero(raw[..., 3].any(axis=0))
    assert len(rows) > 5
    assert rows.max() < 24  # upper half only
    # and to the right of centre, like the mesh (x in [-0.4, 0.8])
    assert cols.min() > 16 and cols.max() > 40


def test_raw_is_unclamped_and_png_clamps(tmp_path):
    raw, png, _ = render(tmp_path, UPPER)
    cov = raw[..., 3] == 1.0
    # ka C + 3 (kd C + ks): red 0.045 + 3 (0.63 + 1) = 4.935 on the plane, head on
    np.testing.assert_allclose(raw[cov, 0], 0.05 * 0.9 + 3.0 * (0.7 * 0.9 + 1.0), rtol=1e-5)
    assert raw[..., :3].max() > 1.0
    assert np.all(png[cov, :3] == 255)


def test_alpha_is_coverage_and_rgb_is_zero_outside(tmp_path):
    raw, png, _ = render(tmp_path, SPHERE)
    assert set(np.unique(raw[..., 3])) == {0.0, 1.0}
    out = raw[..., 3] == 0.0
    assert out.sum() > 100 and (~out).sum() > 100
    np.testing.assert_array_equal(raw[out, :3], 0.0)
    np.testing.assert_array_equal(png[..., 3], np.where(out, 0, 255))
    np.testing.assert_array_equal(png[out, :3], 0)


def test_png_is_clamped_8_bit_srgb_by_default_and_linear_with_the_option(tmp_path):
    raw, png, im = render(tmp_path, SPHERE)
    assert im.mode == "RGBA" and png.dtype == np.uint8
    x = np.clip(raw[..., :3].astype(np.float64), 0.0, 1.0)
    srgb = np.rint(255.0 * srgb_curve(x))   # IEC 61966-2-1, from the standard
    assert len(np.unique(srgb)) > 50  # a real gradient: the curve moves most of it
    assert np.abs(png[..., :3] - srgb).max() <= 1 and (png[..., :3] == srgb).mean() > 0.99   # float32 rounding
    _, linear, _ = render(tmp_path, SPHERE, "--linear")
    np.testing.assert_array_equal(linear[..., :3], np.rint(x * 255.0))


def test_width_and_height_override_the_scene(tmp_path):
    raw, png, _ = render(tmp_path, SPHERE, "--width", "37", "--height", "23")
    assert raw.shape == (23, 37, 4) and png.shape == (23, 37, 4)
    raw_w, _, _ = render(tmp_path, SPHERE, "--width", "30", name="w.toml")
    assert raw_w.shape == (60, 30, 4)  # height from the scene
    # the aspect follows the new size: the sphere stays round (as wide as tall, in pixels)
    rows = np.flatnonzero(raw[..., 3].any(axis=1))
    cols = np.flatnonzero(raw[..., 3].any(axis=0))
    assert abs(len(rows) - len(cols)) <= 1


def test_method_option_changes_the_image(tmp_path):
    text = SPHERE.replace("subdivisions = 3", "subdivisions = 1").replace("ks = 0.0", "ks = 0.5")
    phong, _, _ = render(tmp_path, text)
    gouraud, _, _ = render(tmp_path, text, "--method", "gouraud")
    np.testing.assert_array_equal(phong[..., 3], gouraud[..., 3])
    assert np.abs(phong - gouraud).max() > 1e-2


def test_console_script_renders_default_png_name(tmp_path):
    write_scene(tmp_path, SPHERE, "ball.toml")
    # neither --output nor --raw: SCENE-METHOD.png in the current folder (README)
    p = subprocess.run(APP + ["render", "ball.toml", "--method", "gouraud"], cwd=tmp_path,
                       env=run_env(), capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stderr == ""
    im = Image.open(tmp_path / "ball-gouraud.png")
    assert im.size == (80, 60) and im.mode == "RGBA"


def test_python_dash_m_methods_lists_every_method(tmp_path):
    p = subprocess.run([PYTHON, "-m", "pyrender_app", "methods"], cwd=tmp_path, env=run_env(),
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    for name in ("phong", "gouraud", "duff", "hybrid", "reflection", "newton", "unnormalized"):
        assert name in p.stdout
    assert set(M.NAMES) == {"phong", "gouraud", "duff", "hybrid", "reflection", "newton", "unnormalized"}
    assert "Eq. 5" in p.stdout and "Eq. 9" in p.stdout  # with their equations


@pytest.mark.parametrize("argv", [["render", "SCENE", "--output", "x.jpg"],
                                  ["render", "SCENE", "--method", "nope"]])
def test_bad_render_options_exit_2_without_output(tmp_path, capsys, argv):
    scene = write_scene(tmp_path, SPHERE)
    argv = [str(scene) if a == "SCENE" else a for a in argv]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not (tmp_path / "x.jpg").exists() and not list(tmp_path.glob("*.png"))


def test_streamed_files_equal_the_in_process_render(ctx, tmp_path):
    # the CLI writes raw and PNG strip by strip (64 rows): 150 rows end on a partial strip
    from pyrender_app.shading.options import Options
    from pyrender_app.output.images import to_rgba8
    from pyrender_app.gl.renderer import Renderer
    from pyrender_app.scene.scene import load_scene

    raw, png, _ = render(tmp_path, UPPER.replace("ks = 1.0", "ks = 0.3"), "--width", "70", "--height", "150",
                         "--method", "gouraud")
    scene = load_scene(tmp_path / "scene.toml").with_size(70, 150)
    direct = Renderer(ctx).render(scene, Options("gouraud"))
    np.testing.assert_array_equal(raw, direct)
    np.testing.assert_array_equal(png, to_rgba8(direct))
