"""The viewer's pure logic: camera maths, key -> action, mode state, status text.

No window and no GL here (pyglet cannot even be imported without a display),
so all of it is tested directly. Cameras are scene.Camera values; the viewer
turns each change into a new Scene (`scene.with_camera`).

Orbit is a turntable: yaw about the scene's own up vector ("world up"), pitch
about the camera's right vector, the angle to world up kept inside
[PITCH_MARGIN, 180° - PITCH_MARGIN] so the view never flips. The Camera this
produces carries the orthonormal camera up (orthogonal to the view direction),
while ViewerState keeps world up for the next orbit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..scene import camera as cam_math
from ..shading import methods as M
from ..constants import MAX_YMAG
from ..shading.options import DEFAULT_ENGINE, DEFAULT_PRECISION, Options

ORBIT_RAD_PER_PX = 0.01
ZOOM_PER_STEP = 0.9            # distance factor per scroll step toward the target
PITCH_MARGIN = math.radians(1.0)
DEFAULT_GAIN = 10.0           # heat-map magnification of |method - phong|
GAINS = (1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0)
MEDIAN_FRAMES = 15            # the status line's median: the method's last draws, this many at most
STILL_FRAMES = 3              # frames of one unchanged view before the float64 error is computed


def _unit(v) -> np.ndarray:
    v = np.asarray(v, np.float64)
    return v / np.linalg.norm(v)


def rotate(v, axis, angle: float) -> np.ndarray:
    """Rodrigues' rotation of v about the unit axis by angle (right-handed)."""
    v = np.asarray(v, np.float64)
    k = _unit(axis)
    c, s = math.cos(angle), math.sin(angle)
    return v * c + np.cross(k, v) * s + k * np.dot(k, v) * (1.0 - c)


def camera_frame(cam):
    """(forward, right, up): unit, orthogonal; as gluLookAt builds them."""
    f = _unit(np.subtract(cam.target, cam.position))
    r = np.cross(f, cam.up)
    n = np.linalg.norm(r)
    if n < 1e-12:  # up parallel to the view: any right vector will do
        r = np.cross(f, [1.0, 0.0, 0.0] if abs(f[0]) < 0.9 else [0.0, 1.0, 0.0])
        n = np.linalg.norm(r)
    r /= n
    return f, r, np.cross(r, f)


def distance(cam) -> float:
    return float(np.linalg.norm(np.subtract(cam.position, cam.target)))


def _with_eye(cam, eye, target=None):
    target = np.asarray(cam.target if target is None else target, np.float64)
    moved = replace(cam, position=tuple(float(x) for x in eye), target=tuple(float(x) for x in target))
    _, _, up = camera_frame(replace(moved, up=cam.up))
    return replace(moved, up=tuple(float(x) for x in up))


def _turntable(offset, world_up, right, yaw: float, pitch: float) -> np.ndarray:
    """Offset rotated by yaw about world up, then pitch about right (clamped)."""
    up = _unit(world_up)
    o = rotate(offset, up, yaw)
    r = rotate(right, up, yaw)
    angle = math.acos(float(np.clip(np.dot(_unit(o), up), -1.0, 1.0)))  # angle to world up
    # pitch > 0 tilts the offset toward world up (angle shrinks)
    new_angle = float(np.clip(angle - pitch, PITCH_MARGIN, math.pi - PITCH_MARGIN))
    # about right, +theta turns the offset away from world up: rotate by the angle's change
    return rotate(o, r, new_angle - angle)


def orbit(cam, dx: float, dy: float, world_up=None, rad_per_px: float = ORBIT_RAD_PER_PX):
    """Left drag by (dx, dy) window pixels (y down): the eye circles the target."""
    world_up = cam.up if world_up is None else world_up
    f, r, _ = camera_frame(cam)
    offset = np.subtract(cam.position, cam.target)
    # drag right -> the object turns right -> the eye moves left: yaw = -dx
    # drag down -> the object tips toward the viewer -> the eye rises: pitch = +dy
    o = _turntable(offset, world_up, r, -dx * rad_per_px, dy * rad_per_px)
    return _with_eye(replace(cam, up=tuple(world_up)), np.asarray(cam.target, np.float64) + o)


def pan(cam, dx: float, dy: float, viewport_height: int):
    """Right/middle/shift drag: eye and target move together in the view plane.

    Scaled so that a point at the target's depth follows the cursor: one pixel
    is 2 d tan(fov_y/2) / height world units at distance d (orthographic:
    2 ymag / height at every depth).
    """
    _, r, u = camera_frame(cam)
    scale = 1.0 / cam_math.pixels_per_unit(replace(cam, height=max(viewport_height, 1)), distance(cam))
    shift = (-dx * r + dy * u) * scale  # y is down in window coordinates
    eye = np.asarray(cam.position, np.float64) + shift
    target = np.asarray(cam.target, np.float64) + shift
    return replace(cam, position=tuple(float(x) for x in eye), target=tuple(float(x) for x in target))


def zoom(cam, steps: float, min_ymag: float = 0.0):
    """Scroll: steps > 0 moves toward the target (distance x 0.9 per step).

    The distance stays within [4 near, far / 2] so the target never leaves the
    depth range. Orthographic: moving closer changes nothing on screen, so the
    view's half height ymag shrinks by the same factor instead, down to min_ymag
    (the scene's: scene.min_ymag(mesh)).
    """
    if cam.projection == cam_math.ORTHOGRAPHIC:
        return replace(cam, ymag=float(np.clip(cam.ymag * ZOOM_PER_STEP ** steps, min_ymag, MAX_YMAG)))
    d = distance(cam)
    lo, hi = 4.0 * cam.near, 0.5 * cam.far
    new = float(np.clip(d * ZOOM_PER_STEP ** steps, lo, hi))
    offset = np.subtract(cam.position, cam.target) * (new / d)
    eye = np.asarray(cam.target, np.float64) + offset
    return replace(cam, position=tuple(float(x) for x in eye))


def resize(cam, width: int, height: int):
    return replace(cam, width=max(int(width), 1), height=max(int(height), 1))


def move_lights(lights, cam, dx: float, dy: float, world_up=None, rad_per_px: float = ORBIT_RAD_PER_PX):
    """`l` + drag: the whole light rig turns about the target, as orbit turns the eye.

    Directional lights turn their direction, point lights their position about
    the target, spot lights both. Dragging right moves the lights right on screen.
    """
    world_up = cam.up if world_up is None else world_up
    _, r, _ = camera_frame(cam)
    target = np.asarray(cam.target, np.float64)
    up = _unit(world_up)
    yaw, pitch = dx * rad_per_px, -dy * rad_per_px

    def turn(v):  # the same rotation for every vector: yaw about up, then pitch about right
        v = rotate(v, up, yaw)
        return rotate(v, rotate(r, up, yaw), -pitch)

    out = []
    for light in lights:
        changes = {}
        if getattr(light, "direction", None) is not None:
            changes["direction"] = tuple(float(x) for x in turn(light.direction))
        if getattr(light, "position", None) is not None:
            changes["position"] = tuple(float(x) for x in target + turn(np.subtract(light.position, target)))
        out.append(replace(light, **changes))
    return tuple(out)


# --- keys and modes ----------------------------------------------------------

# key name -> (action, argument, help text); the help overlay is built from this.
KEYS = {
    **{str(i + 1): ("method", i, f"method {name}") for i, name in enumerate(M.NAMES)},
    "e": ("engine", None, f"switch engine: gl / {M.SCANLINE} (the paper's CPU scan-line loops)"),
    "b": ("highlight", None, "toggle phong / blinn highlight"),
    "v": ("vectors", None, "toggle exact / reflect light and view vectors"),
    "d": ("diff", None, "heat map of |method - phong| (magnified)"),
    "[": ("gain", -1, "heat-map gain down"),
    "]": ("gain", +1, "heat-map gain up"),
    "s": ("split", None, "split: left the method, right phong"),
    "l": ("light", None, "light mode: drag moves the lights (hold l or toggle)"),
    "p": ("screenshot", None, "save a screenshot PNG"),
    "h": ("help", None, "show / hide this help"),
    "r": ("reset", None, "reset camera and lights"),
    "q": ("quit", None, "quit (also Esc)"),
}

MOUSE_HELP = (
    "left drag: orbit",
    "right / middle / shift+left drag: pan",
    "scroll: zoom",
)


def help_text() -> str:
    keys = [f"{k:>3}  {KEYS[k][2]}" for k in KEYS]
    return "\n".join(["keys:"] + keys + ["mouse:"] + [f"     {m}" for m in MOUSE_HELP])


@dataclass
class ViewerState:
    """Everything the keys switch. method_index is 0-based into methods.NAMES."""

    method_index: int = 0
    vectors: str | None = None      # None: the method's default (its registry record)
    highlight: str = M.DEFAULT_HIGHLIGHT
    diff: bool = False
    split: bool = False
    light_mode: bool = False
    help: bool = False
    gain: float = DEFAULT_GAIN
    engine: str = DEFAULT_ENGINE
    precision: str = DEFAULT_PRECISION   # the scan-line engine's state (gl shades in float32)
    _l_held: bool = field(default=False, repr=False)
    _l_dragged: bool = field(default=False, repr=False)
    _l_was_on: bool = field(default=False, repr=False)

    @classmethod
    def from_options(cls, options: Options) -> "ViewerState":
        return cls(method_index=M.NAMES.index(options.method), vectors=options.vectors,
                   highlight=options.highlight, engine=options.engine, precision=options.precision)

    @property
    def method(self) -> str:
        return M.NAMES[self.method_index]

    def options(self) -> Options:
        """The method on screen; --precision applies while the scan-line engine draws."""
        precision = self.precision if self.engine == M.SCANLINE else DEFAULT_PRECISION
        return Options(self.method, self.vectors, self.highlight, engine=self.engine, precision=precision)

    def reference_options(self) -> Options:
        """Phong with exact vectors and the same highlight: what the error is measured against."""
        return Options(M.REFERENCE, "exact", self.highlight)

    def press(self, key: str) -> str | None:
        """Apply a key press; returns the action name, or None for an unbound key."""
        key = key.lower() if len(key) == 1 else key
        if key == "escape":
            return "quit"
        if key not in KEYS:
            return None
        action, arg, _ = KEYS[key]
        if action == "method":
            self.method_index = arg
        elif action == "engine":
            self.engine = M.ENGINES[(M.ENGINES.index(self.engine) + 1) % len(M.ENGINES)]
        elif action == "highlight":
            i = M.HIGHLIGHTS.index(self.highlight)
            self.highlight = M.HIGHLIGHTS[(i + 1) % len(M.HIGHLIGHTS)]
        elif action == "vectors":
            on = self.options().resolved_vectors() != "exact"
            self.vectors = "exact" if on else "reflect"
        elif action == "diff":
            self.diff = not self.diff
        elif action == "gain":
            i = min(range(len(GAINS)), key=lambda j: abs(GAINS[j] - self.gain))
            self.gain = GAINS[int(np.clip(i + arg, 0, len(GAINS) - 1))]
        elif action == "split":
            self.split = not self.split
        elif action == "light":
            # a tap toggles; holding l while dragging is momentary (see release)
            self._l_was_on = self.light_mode
            self.light_mode = not self.light_mode
            self._l_held, self._l_dragged = True, False
        elif action == "help":
            self.help = not self.help
        return action

    def release(self, key: str) -> None:
        if key.lower() == "l" and self._l_held:
            self._l_held = False
            if self._l_dragged:  # l was held for a drag: back to what it was before
                self.light_mode = self._l_was_on

    def drag_action(self, left: bool, right: bool, middle: bool, shift: bool) -> str | None:
        """Which drag this is: 'orbit', 'pan', 'light', or None (no button)."""
        if right or middle or (left and shift):
            return "pan"
        if left:
            if self.light_mode or self._l_held:
                if self._l_held:
                    self._l_dragged = True
                    self.light_mode = True
                return "light"
            return "orbit"
        return None


def _error_text(e: float) -> str:
    return "NaN" if not math.isfinite(e) else f"{e:.4f}"


def _error64_text(e: float) -> str:
    return "NaN" if not math.isfinite(e) else f"{e:.3g}"   # compare's table prints max_abs so


def status_line(state: ViewerState, draw_ms: float | None, frame_ms: float | None,
                max_error: float | None, median_ms: tuple | None = None,
                error64: float | None = None, sampled: str | None = None) -> str:
    """method | engine | vectors | highlight | ms/frame | median of the last frames |
    max error against phong (float32 vs float32, each frame) | against float64 phong sampled
    as `compare` samples it for this engine (`sampled`), in compare's format (once the view is
    still; "..." while it moves). median_ms: (ms, frames)."""
    opts = state.options()
    engine = state.engine + (f" {opts.precision}" if state.engine == M.SCANLINE else "")
    parts = [f"{state.method_index + 1}:{state.method}", engine, f"vectors {opts.resolved_vectors()}",
             f"highlight {state.highlight}"]
    if draw_ms is not None:
        parts.append(f"{draw_ms:.2f} ms/frame" + (f" (window {frame_ms:.1f} ms)" if frame_ms is not None else ""))
    if median_ms is not None:
        parts.append(f"median {median_ms[0]:.2f} ms of {median_ms[1]}")
    if max_error is not None:
        parts.append(f"max err vs phong {_error_text(max_error)}")
    if median_ms is not None:
        where = f" ({sampled})" if sampled else ""
        parts.append(f"vs float64 phong{where} {'...' if error64 is None else _error64_text(error64)}")
    modes = [m for m, on in (("diff x%g" % state.gain, state.diff), ("split", state.split),
                             ("light", state.light_mode)) if on]
    if modes:
        parts.append(" ".join(modes))
    return " | ".join(parts)
