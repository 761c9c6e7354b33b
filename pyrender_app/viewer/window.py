"""`pyrender-app view`: an interactive window (moderngl-window, pyglet) that
shows the scene with the same programs the headless renderer uses.

Each frame the method and phong (exact vectors, same highlight) are drawn by
renderer.Renderer into its float32 target at the window's size and copied
into two float textures; a screen pass (glsl/viewer/) shows the method clamped
to [0, 1] as the PNGs store it, or the heat map of |method - phong|, or the
split view; an error pass reduces max |method - phong| over 16 x 16 blocks on
the GPU so only a small texture is read back. The error is float32 GPU
against float32 GPU phong of the same view (cheap enough for every frame);
`compare` measures against float64.

ViewPipeline needs only a moderngl context (tests run it headless);
Viewer adds the window, its events and the status line. pyglet is imported
only when a window is opened: its import already needs a display.
"""

from __future__ import annotations

import time
from pathlib import Path

import moderngl
import numpy as np

from . import logic as logic
from ..constants import ERROR_BLOCK
from ..errors import InputError, NoOpenGLError
from ..output.images import BACKGROUND  # uncovered pixels, as in every opaque picture
from ..shading.options import Options
from ..gl.renderer import Renderer
from ..engine import Engines
from ..gl.shaders import ProgramCache
from ..scene.scene import min_ymag
HEAT_MAP = "inferno"
NO_DISPLAY_HINT = ("run it on a desktop, or under a virtual X server: "
                   "xvfb-run -a pyrender-app view SCENE (Debian/Ubuntu: apt-get install xvfb)")


def heat_lut(name: str = HEAT_MAP) -> np.ndarray:
    """(256, 3) float32 colour map for the diff view (matplotlib's, perceptually uniform)."""
    import matplotlib

    return np.asarray(matplotlib.colormaps[name](np.linspace(0.0, 1.0, 256))[:, :3], np.float32)


class ViewPipeline:
    """One viewer frame on any moderngl context: method + phong renders, error, screen pass."""

    def __init__(self, ctx, scene, programs: ProgramCache | None = None):
        self.ctx = ctx
        # `is None`: an empty cache is falsy (len 0) and must still be shared
        self.programs = programs if programs is not None else ProgramCache(ctx)
        self.scene = scene
        # programs are shared: a resize or a new eye re-uploads, but compiles nothing
        self.renderer = Renderer(ctx, self.programs, strict_depth=False)
        # both engines lenient: a pose near/far cannot be fitted to draws an empty view, not an error
        self.engines = Engines(self.renderer, strict=False)
        self._targets = []
        self._target_size = None
        self.screen_prog = self.programs.get({}, "viewer/screen.vert", "viewer/screen.frag")
        self.error_prog = self.programs.get({}, "viewer/screen.vert", "viewer/max_error.frag")
        self.overlay_prog = self.programs.get({}, "viewer/screen.vert", "viewer/overlay.frag")
        self._screen_vao = ctx.vertex_array(self.screen_prog, [])
        self._error_vao = ctx.vertex_array(self.error_prog, [])
        self._overlay_vao = ctx.vertex_array(self.overlay_prog, [])
        self.heat = ctx.texture((256, 1), 3, heat_lut().tobytes(), dtype="f4")
        self.heat.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.heat.repeat_x = self.heat.repeat_y = False
        self._overlay_tex = None
        self._overlay_key = None
        self.draw_ms = None
        self.image = None

    @property
    def size(self):
        return self.scene.camera.width, self.scene.camera.height

    def set_scene(self, scene) -> None:
        """A new camera, lights or size: applied before the next draw."""
        self.scene = scene

    def _sync(self):
        """The method's and phong's textures at the scene's size."""
        if self._target_size == self.size:
            return
        for t in self._targets:
            t.release()
        w, h = self._target_size = self.size
        self.main_tex = self.ctx.texture((w, h), 4, dtype="f4")
        self.ref_tex = self.ctx.texture((w, h), 4, dtype="f4")
        self.main_fbo = self.ctx.framebuffer([self.main_tex])
        self.ref_fbo = self.ctx.framebuffer([self.ref_tex])
        ew, eh = -(-w // ERROR_BLOCK), -(-h // ERROR_BLOCK)
        self.err_tex = self.ctx.texture((ew, eh), 1, dtype="f4")
        self.err_fbo = self.ctx.framebuffer([self.err_tex])
        self._targets = [self.main_fbo, self.ref_fbo, self.main_tex, self.ref_tex, self.err_fbo, self.err_tex]
        for t in (self.main_tex, self.ref_tex):
            t.filter = (moderngl.NEAREST, moderngl.NEAREST)

    def render_views(self, options: Options, reference: Options) -> float:
        """Draw the method and phong into their textures; returns the method's ms.

        The time is the method's prepare + draw, CPU wall clock between two
        glFinish calls (llvmpipe has no usable timer query).
        """
        self._sync()
        ctx, r = self.ctx, self.renderer
        ctx.finish()
        t0 = time.perf_counter()
        engine, gl = self.engines[options.engine], self.engines.gl
        if engine is gl:   # drawn into the GL target and copied there: nothing read back
            gl.draw(self.scene, options)
            ctx.finish()
            self.draw_ms = (time.perf_counter() - t0) * 1e3
            ctx.copy_framebuffer(self.main_fbo, r.fbo)
            self.image = None   # read back from main_tex only when asked (method_image)
        else:   # the paper's CPU loops: their image, uploaded
            self.image = engine.render(self.scene, options).rgba
            self.draw_ms = (time.perf_counter() - t0) * 1e3
            self.main_tex.write(self.image)   # top row first, as the GL engine's targets hold it
        gl.draw(self.scene, reference)
        ctx.copy_framebuffer(self.ref_fbo, r.fbo)
        return self.draw_ms

    def method_image(self) -> np.ndarray:
        """float32 (H, W, 4), row 0 at the top: the method's last image, unclamped."""
        if self.image is None:
            w, h = self.size
            self.image = np.frombuffer(self.main_tex.read(), np.float32).reshape(h, w, 4)
        return self.image

    def error64(self, options: Options, reference: Options) -> tuple:
        """(max over covered pixels of |clamp(method) - clamp(float64 phong)|, where the reference
        sampled the surface): compare's own measure (analysis/comparison.measure: the engine's
        image against the float64 evaluation of its own sampling). Seconds on a large view, so
        asked for only when still."""
        from ..analysis.comparison import measure
        from ..analysis.metrics import max_abs_error

        engine = self.engines[options.engine]
        img, ref, _ = measure(engine, self.scene, options, reference)
        return max_abs_error(ref, img), engine.sampled

    def max_error(self) -> float:
        """max over covered pixels of max-channel |clamp(method) - clamp(phong)| (float32 vs float32)."""
        ctx = self.ctx
        self.err_fbo.use()
        ctx.viewport = (0, 0, *self.err_tex.size)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE | moderngl.BLEND)
        self.main_tex.use(0)
        self.ref_tex.use(1)
        self.error_prog["u_main"] = 0
        self.error_prog["u_ref"] = 1
        self.error_prog["u_size"] = self.size
        self._error_vao.render(moderngl.TRIANGLES, vertices=3)
        return float(np.frombuffer(self.err_fbo.read(components=1, dtype="f4"), "f4").max())

    def compose(self, fbo, state: logic.ViewerState) -> None:
        """The screen pass into fbo (the window's framebuffer, or a test's)."""
        ctx, prog = self.ctx, self.screen_prog
        fbo.use()
        w, h = self.size
        ctx.viewport = (0, 0, w, h)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE | moderngl.BLEND)
        self.main_tex.use(0)
        self.ref_tex.use(1)
        self.heat.use(2)
        for name, value in (("u_main", 0), ("u_ref", 1), ("u_heat", 2), ("u_diff", state.diff),
                            ("u_split", state.split), ("u_split_x", w // 2), ("u_gain", float(state.gain)),
                            ("u_background", BACKGROUND)):
            prog[name] = value
        self._screen_vao.render(moderngl.TRIANGLES, vertices=3)

    def overlay(self, fbo, text: str) -> None:
        """Blend the text (help, status) over what compose drew."""
        w, h = self.size
        key = (text, w, h)
        if key != self._overlay_key:
            if self._overlay_tex is not None:
                self._overlay_tex.release()
            self._overlay_tex = self.ctx.texture((w, h), 4, text_image(text, w, h).tobytes())
            self._overlay_tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._overlay_key = key
        fbo.use()
        self.ctx.viewport = (0, 0, w, h)
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self._overlay_tex.use(0)
        self.overlay_prog["u_text"] = 0
        self._overlay_vao.render(moderngl.TRIANGLES, vertices=3)
        self.ctx.disable(moderngl.BLEND)

    def frame(self, fbo, state: logic.ViewerState):
        """Everything one frame draws; returns (draw ms, max error)."""
        ms = self.render_views(state.options(), state.reference_options())
        err = self.max_error()
        self.compose(fbo, state)
        return ms, err


def text_image(text: str, width: int, height: int) -> np.ndarray:
    """RGBA8 (height, width, 4), row 0 at the top: white text on a translucent box."""
    from PIL import Image, ImageDraw, ImageFont

    img = Image.new("RGBA", (width, height), (0, 0, 0, 0))
    draw = ImageDraw.Draw(img)
    font = ImageFont.load_default()
    box = draw.multiline_textbbox((6, 6), text, font=font, spacing=2)
    draw.rectangle((box[0] - 4, box[1] - 4, box[2] + 4, box[3] + 4), fill=(0, 0, 0, 170))
    draw.multiline_text((6, 6), text, font=font, fill=(255, 255, 255, 255), spacing=2)
    return np.asarray(img, np.uint8)


def read_framebuffer(fbo, size) -> np.ndarray:
    """uint8 (H, W, 3), row 0 at the top: what fbo holds."""
    w, h = size
    data = np.frombuffer(fbo.read(viewport=(0, 0, w, h), components=3, alignment=1), np.uint8)
    return np.ascontiguousarray(data.reshape(h, w, 3)[::-1])


# --- the window ----------------------------------------------------------------

def open_window(width: int, height: int, title: str = "pyrender-app view", vsync: bool = True,
                resizable: bool = True):
    """A moderngl-window pyglet window with a GL 3.3 core context; NoOpenGLError if none opens."""
    import os

    display = os.environ.get("DISPLAY")
    if not display:  # pyglet would say 'Cannot connect to "None"'
        raise NoOpenGLError(f"view: cannot open a window: no display (DISPLAY is not set); {NO_DISPLAY_HINT}")
    try:
        from moderngl_window.context.pyglet import Window
    except Exception as e:  # pyglet's import already connects to the display
        why = f"no X display answers at DISPLAY={display}" if "Cannot connect" in str(e) else _first_line(e)
        raise NoOpenGLError(f"view: cannot open a window: {why}; {NO_DISPLAY_HINT}") from None
    try:
        return Window(title=title, size=(width, height), gl_version=(3, 3), resizable=resizable,
                      vsync=vsync, visible=True, cursor=True)
    except Exception as e:  # no GLX 3.3, no visual, ...
        raise NoOpenGLError(f"view: cannot open an OpenGL 3.3 window ({_first_line(e)}): {NO_DISPLAY_HINT}") from None


def open_headless_window(width: int, height: int):
    """moderngl-window's headless window: an EGL context whose framebuffer stands in for the screen."""
    from moderngl_window.context.headless import Window

    return Window(size=(width, height), gl_version=(3, 3), backend="egl")


def _first_line(e: Exception) -> str:
    s = str(e).strip()
    return s.splitlines()[0] if s else type(e).__name__


def key_names(keys) -> dict:
    """moderngl-window key constants -> the names viewer.logic.KEYS uses."""
    names = {getattr(keys, f"NUMBER_{i}"): str(i) for i in range(1, 10)}
    for k in logic.KEYS:
        if len(k) == 1 and k.isalpha():
            names[getattr(keys, k.upper())] = k
    names[keys.LEFT_BRACKET] = "["
    names[keys.RIGHT_BRACKET] = "]"
    names[keys.ESCAPE] = "escape"
    return names


class Viewer:
    """Window events -> ViewerState / camera / lights; draws frames into the window."""

    TITLE_EVERY_S = 0.25

    def __init__(self, wnd, scene, options: Options = Options(), screenshot_dir="."):
        self.wnd = wnd
        self.ctx = wnd.ctx
        self.initial = scene
        self.world_up = scene.camera.up
        self.scene = scene.with_size(*wnd.buffer_size)
        self.state = logic.ViewerState.from_options(options.validate())
        self.pipeline = ViewPipeline(self.ctx, self.scene)
        self.keys = key_names(wnd.keys)
        self.screenshot_dir = Path(screenshot_dir)
        self.status = ""
        self.max_error = None
        self.error64 = None          # against float64 phong, computed once the view is still
        self.sampled = None          # where that reference sampled the surface (Engine.sampled)
        self.draw_times = []         # the method's last draws (ms), at most MEDIAN_FRAMES
        self.median_ms = None
        self._view = None            # (scene, options) of the last frame, and for how many frames
        self._still = 0
        self.frame_ms = None
        self._last_frame = None
        self._last_title = 0.0
        self._want_screenshot = False
        self.saved = []
        wnd.key_event_func = self.on_key
        wnd.mouse_drag_event_func = self.on_drag
        wnd.mouse_scroll_event_func = self.on_scroll
        wnd.resize_func = self.on_resize

    # -- events -----------------------------------------------------------
    def _set_scene(self, scene):
        self.scene = scene
        self.pipeline.set_scene(scene)

    def on_key(self, key, action, modifiers=None):
        name = self.keys.get(key)
        if name is None:
            return
        if action == self.wnd.keys.ACTION_RELEASE:
            self.state.release(name)
            return
        if action != self.wnd.keys.ACTION_PRESS:
            return
        self.press(name)

    def press(self, name: str):
        """A key press by its viewer.logic.KEYS name (the window's keys and `view --keys`)."""
        done = self.state.press(name)
        if done == "quit":
            self.wnd.close()
        elif done == "screenshot":
            self._want_screenshot = True
        elif done == "reset":
            self.world_up = self.initial.camera.up
            self._set_scene(self.initial.with_size(*self.size))
        elif done == "help":
            print(logic.help_text(), flush=True)
        self._last_title = 0.0  # show the new mode at once

    def on_drag(self, x, y, dx, dy):
        m = self.wnd.mouse_states
        kind = self.state.drag_action(m.left, m.right, m.middle, bool(self.wnd.modifiers.shift))
        cam = self.scene.camera
        if kind == "orbit":
            self._set_scene(self.scene.with_camera(**_cam_fields(logic.orbit(cam, dx, dy, self.world_up))))
        elif kind == "pan":
            self._set_scene(self.scene.with_camera(**_cam_fields(logic.pan(cam, dx, dy, self.wnd.height))))
        elif kind == "light":
            self._set_scene(self.scene.with_lights(logic.move_lights(self.scene.lights, cam, dx, dy,
                                                                     self.world_up)))

    def on_scroll(self, x_offset, y_offset):
        self._set_scene(self.scene.with_camera(**_cam_fields(logic.zoom(self.scene.camera, y_offset,
                                                                         min_ymag(self.scene.mesh)))))

    def on_resize(self, width, height):
        if width > 0 and height > 0:
            self._set_scene(self.scene.with_size(width, height))

    # -- frames -----------------------------------------------------------
    @property
    def size(self):
        return self.scene.camera.width, self.scene.camera.height

    def frame(self):
        """Draw one frame into the window's back buffer (not swapped)."""
        now = time.perf_counter()
        if self._last_frame is not None:
            dt = (now - self._last_frame) * 1e3
            self.frame_ms = dt if self.frame_ms is None else 0.9 * self.frame_ms + 0.1 * dt
        self._last_frame = now
        ms, self.max_error = self.pipeline.frame(self.wnd.fbo, self.state)
        self._measure(ms)
        self.status = logic.status_line(self.state, ms, self.frame_ms, self.max_error,
                                        (self.median_ms, len(self.draw_times)), self.error64, self.sampled)
        if self.state.help:
            self.pipeline.overlay(self.wnd.fbo, logic.help_text() + "\n\n" + self.status)
        if now - self._last_title >= self.TITLE_EVERY_S:
            self.wnd.title = f"pyrender-app view {Path(self.initial.path).name} | {self.status}"
            self._last_title = now
        if self._want_screenshot:
            self._want_screenshot = False
            self.saved.append(self.save_screenshot(self._next_screenshot_path()))

    def _measure(self, ms: float) -> None:
        """The median of the method's last draws (reset when the method or engine changes), and
        its error against float64 phong once the view (scene and options) has stayed the same
        for STILL_FRAMES frames: the float64 evaluation costs far more than a frame."""
        options = self.state.options()
        if self._view is None or self._view[1] != options:
            self.draw_times = []
        self.draw_times = (self.draw_times + [ms])[-logic.MEDIAN_FRAMES:]
        self.median_ms = float(np.median(self.draw_times))
        view = (self.scene, options)
        if self._view is not None and self._view[0] is view[0] and self._view[1] == options:
            self._still += 1
        else:
            self._still, self.error64 = 1, None
        self._view = view
        if self._still == logic.STILL_FRAMES:
            self.error64, self.sampled = self.pipeline.error64(options, self.state.reference_options())

    def read_window(self) -> np.ndarray:
        """uint8 (H, W, 3), top row first: the window's framebuffer as drawn."""
        return read_framebuffer(self.wnd.fbo, self.size)

    def save_screenshot(self, path) -> Path:
        from ..output.images import write_png

        write_png(path, self.read_window())
        return Path(path)

    def _next_screenshot_path(self) -> Path:
        stem = Path(self.initial.path).stem
        for i in range(1, 10000):
            p = self.screenshot_dir / f"view-{stem}-{self.state.method}-{i:03d}.png"
            if not p.exists():
                return p
        raise InputError(str(self.screenshot_dir), "too many screenshots")


def _cam_fields(cam) -> dict:
    return {"position": cam.position, "target": cam.target, "up": cam.up}
