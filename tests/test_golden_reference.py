"""The project's own stored pictures, through the golden plugin: GL renders of the demo against
goldens that the float64 twin wrote (tests/golden/demo-METHOD.png).

No golden here is a picture of the code under test: `--update-golden` writes each from
shading/reference.py's float64 evaluation of the method on the GL G-buffer (the writer
test below), and the GL render only reads it (update=False). Tolerance: the plugin's
default, max_abs 2e-3 with edges free to move one pixel (docs/testing.md): an exact
method differs from its twin by float32 rounding, <= 1.4e-5 at 320x240 on llvmpipe, and
a second GL (softpipe, below) by <= 6.9e-4, except where it puts a pixel centre on an
edge's other side (0.25 at 1 of 7004 pixels here), which the one-pixel shift admits.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from helpers import REPO, run_env
from optional import in_ci

METHODS = ("phong", "duff", "hybrid")   # the exact methods (hybrid: its specular; its diffuse per vertex)
W, H = 160, 120
GOLDEN = REPO / "tests" / "golden"


def _demo():
    import pyrender_app as pa
    return pa.load_scene(REPO / "assets" / "demo.toml").with_size(W, H)


@pytest.mark.parametrize("method", METHODS)
def test_the_golden_is_the_float64_twin(golden, offscreen_renderer, method):
    """The writer: the golden is (and under --update-golden becomes) the twin's picture."""
    from pyrender_app.shading.options import Options

    with offscreen_renderer.gl():   # the twin where the GL engine samples, as the engine draws the scene
        golden.check(offscreen_renderer.engine("gl").reference(_demo(), Options(method)), f"demo-{method}")


@pytest.mark.parametrize("method", METHODS)
def test_the_gl_render_matches_the_float64_golden(golden, offscreen_renderer, method):
    golden.check(offscreen_renderer.render(_demo(), method=method), f"demo-{method}", update=False)


def test_the_gl_render_is_not_bit_equal_to_the_golden(offscreen_renderer):
    """The comparison above is not vacuous: the golden is not the GL picture itself."""
    from pyrender_app.testing import read_golden
    from pyrender_app.testing.png16 import quantize, to_float

    img = to_float(quantize(offscreen_renderer.render(_demo(), method="phong")))
    assert (img != read_golden(GOLDEN / "demo-phong.png")).any()


# A second GL implementation in this machine's Mesa: softpipe shares no code with llvmpipe's
# shader compiler or rasterizer, so it stands in for "another GL" where no GPU is lent.
SOFTPIPE = """
import json, sys
import pyrender_app as pa
from pyrender_app.testing import assert_images_close, read_golden
scene = pa.load_scene(sys.argv[1]).with_size(%d, %d)
out = {}
with pa.OffscreenRenderer() as r:
    with r.gl() as gl:
        out["renderer"] = gl.ctx.info["GL_RENDERER"]
    for m in %r:
        try:
            assert_images_close(r.render(scene, method=m), read_golden(sys.argv[2] + "/demo-" + m + ".png"))
            out[m] = "pass"
        except AssertionError as e:
            out[m] = str(e)
print(json.dumps(out))
""" % (W, H, METHODS)


def test_softpipe_passes_the_same_goldens_with_the_default_tolerances():
    env = run_env(GALLIUM_DRIVER="softpipe", PYRENDER_APP_GL="egl")
    p = subprocess.run([sys.executable, "-c", SOFTPIPE, str(REPO / "assets" / "demo.toml"), str(GOLDEN)],
                       capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout.strip().splitlines()[-1])
    if "softpipe" not in out["renderer"]:
        msg = f"Mesa gave {out['renderer']!r} for GALLIUM_DRIVER=softpipe (no softpipe in this Mesa)"
        if in_ci():
            pytest.fail(msg + "; under CI=true this is a failure")
        pytest.skip(msg)
    assert {m: out[m] for m in METHODS} == {m: "pass" for m in METHODS}
