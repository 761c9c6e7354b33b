"""EGL by default, OSMesa where EGL is missing, exit status 3
with one line saying what to install when no GL context can be made.

The OSMesa tests need libosmesa6: .ci/run installs it and sets CI=true, where a
missing library fails them; elsewhere they skip naming the package (tests/optional.py).
"""

from __future__ import annotations

import subprocess

import numpy as np

from helpers import APP, PYTHON, run_env, write_scene
from optional import OSMESA, require
from pyrender_app import cli
from pyrender_app.gl import platforms
from pyrender_app.gl.platforms import egl, osmesa

SCENE = """
[mesh]
primitive = "torus"
major_sections = 12
minor_sections = 8
[material]
color = [0.8, 0.6, 0.4]
[[lights]]
type = "directional"
direction = [-0.3, -0.5, -1.0]
[[lights]]
type = "spot"
position = [0.5, -1.5, 2.0]
direction = [-0.2, 1.0, -1.0]
exponent = 6.0
attenuation = [1.0, 0.1, 0.05]
[camera]
position = [0.0, -2.0, 2.5]
up = [0.0, 0.0, 1.0]
width = 96
height = 72
viewer = "local"
"""

# Break EGL the way a machine without Mesa's EGL driver is broken: glvnd finds no
# vendor (and Mesa, if it is reached, no DRI driver).
NO_EGL = {"__EGL_VENDOR_LIBRARY_FILENAMES": "/nonexistent/vendor.json", "LIBGL_DRIVERS_PATH": "/nonexistent"}


def assert_no_gl_message(stderr: str):
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith("pyrender-app: no usable OpenGL")
    assert "apt-get install" in lines[0] and "libegl1" in lines[0] and "libosmesa6" in lines[0]
    assert "Traceback" not in stderr


def test_no_context_exits_3_with_what_to_install(tmp_path, monkeypatch, capsys):
    def fail(require):
        raise RuntimeError("simulated: no display, no driver")

    monkeypatch.setattr(egl, "create", fail)
    monkeypatch.setattr(osmesa, "create", fail)
    monkeypatch.setattr(platforms, "_context", None)  # the session's context is put back afterwards
    monkeypatch.setattr(platforms, "_pool", [])       # and the renderers' idle ones
    monkeypatch.delenv("PYRENDER_APP_GL", raising=False)
    scene = write_scene(tmp_path, SCENE)
    raw, png = tmp_path / "x.npy", tmp_path / "x.png"
    assert cli.main(["render", str(scene), "--raw", str(raw), "--output", str(png)]) == 3
    err = capsys.readouterr().err
    assert_no_gl_message(err)
    assert "egl: simulated" in err and "osmesa: simulated" in err  # both platforms were tried
    assert not raw.exists() and not png.exists()


def test_no_egl_driver_exits_3_in_a_real_process(tmp_path):
    scene = write_scene(tmp_path, SCENE)
    p = subprocess.run(APP + ["render", str(scene), "--raw", "x.npy"], cwd=tmp_path,
                       env=run_env(PYRENDER_APP_GL="egl", **NO_EGL), capture_output=True, text=True, timeout=120)
    assert p.returncode == 3
    assert_no_gl_message(p.stderr)
    assert not (tmp_path / "x.npy").exists()


RENDER = """
import sys
import numpy as np
from pyrender_app.shading.options import Options
from pyrender_app.gl.platforms import create_context, renderer_string
from pyrender_app.gl.renderer import Renderer
from pyrender_app.scene.scene import load_scene
ctx = create_context()
print("osmesa" if "osmesa" in (getattr(ctx, "extra", None) or {}) else "egl", renderer_string(ctx))
s = load_scene(sys.argv[1])
r = Renderer(ctx)
np.save(sys.argv[2], np.stack([r.render(s, Options(m)) for m in ("phong", "gouraud")]))
"""


def test_osmesa_renders_the_same_image_as_egl(tmp_path):
    require(OSMESA)
    scene = write_scene(tmp_path, SCENE)
    out = {}
    for name in ("egl", "osmesa"):
        p = subprocess.run([PYTHON, "-c", RENDER, str(scene), str(tmp_path / f"{name}.npy")],
                           env=run_env(PYRENDER_APP_GL=name), capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, p.stderr
        used, renderer = p.stdout.split(" ", 1)
        assert used == name, p.stdout  # the forced platform, no silent fallback
        assert renderer.strip()
        out[name] = np.load(tmp_path / f"{name}.npy")
    assert out["egl"][:, ..., 3].sum() > 2000
    # The same Mesa rasterizer and shader compiler behind both; allow float32 rounding
    # in case the two are different llvmpipe builds or vector widths.
    np.testing.assert_array_equal(out["osmesa"][..., 3], out["egl"][..., 3])
    np.testing.assert_allclose(out["osmesa"], out["egl"], atol=1e-6, rtol=0)


def test_osmesa_is_the_fallback_when_egl_fails(tmp_path):
    require(OSMESA)
    scene = write_scene(tmp_path, SCENE)
    p = subprocess.run(APP + ["render", str(scene), "--raw", "x.npy"], cwd=tmp_path,
                       env=run_env(**NO_EGL), capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    img = np.load(tmp_path / "x.npy")
    assert img.shape == (72, 96, 4) and img[..., 3].sum() > 2000


def test_renderer_string_is_reported(ctx):
    s = platforms.renderer_string(ctx)
    assert s and s != "unknown" and s == ctx.info["GL_RENDERER"]
    assert platforms.gl_version_string(ctx) == ctx.info["GL_VERSION"]
