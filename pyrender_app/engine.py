"""The one engine interface: `Engine.render(scene, options) -> Frame`, for the GL engine and the
scan-line engine alike, and the one place a scene is rescaled for drawing.

A scene reaches an engine as its user wrote it (docs/scene-format.md: units). Where it is far
from unit size the engine draws it rescaled by a power of two (scene/scale.py: exact, and the
picture is the same) and hands back what it drew in the scene's own units: depth divided by
the same power of two, and every check a user can read (near, far, the mesh's depths) made on
the scene as written, before the rescale, so its numbers are the user's. Nothing above this
module rescales, and nothing above it dispatches on the engine's name: OffscreenRenderer,
compare, bench, the viewer and the claims' GL timings all take an Engine from `Engines`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .shading import methods as M
from .shading.options import Options

if TYPE_CHECKING:
    from .gl.renderer import Renderer
    from .scene.scene import Scene


@dataclass(frozen=True)
class Frame:
    """What one engine call gives back, every length in the scene's own units.

    rgba: float32 (H, W, 4), linear RGB before clamping, coverage in alpha, row 0 at the top.
    depth: float32 (H, W) eye-space distance along the view axis, inf where uncovered (asked for).
    ids: int32 (H, W) object index per pixel, -1 where uncovered (asked for; None otherwise).
    faces: int64 (H, W) the mesh face each pixel shows, -1 where uncovered: the scan-line
    raster's own, which its float64 reference is evaluated on (asked for)."""
    rgba: np.ndarray
    depth: np.ndarray | None = None
    ids: np.ndarray | None = None
    faces: np.ndarray | None = None


class Units:
    """The one rescale (scene/scale.py), kept for the last scene: the same object for the same
    scene, shared by the engines of one Engines, so a scene drawn on both is rescaled (and its
    meshes copied and uploaded) once."""

    def __init__(self) -> None:
        self._last = (None, None, 1.0)   # (scene given, the scene drawn, the power of two between)

    def unit(self, scene: "Scene") -> tuple:
        """(the scene as the engines draw it, the power of two its lengths were multiplied by)."""
        given, unit, factor = self._last
        if given is not scene:
            from .scene.scale import Scaled, unit_factor, unit_scaled

            if given is not None and given.objects is scene.objects and given.material == scene.material:
                # the same objects with another camera or lights (the viewer's every frame):
                # the scaled meshes are the last ones, so nothing is uploaded again
                unit = unit_scaled(scene, like=Scaled(unit, factor)) if factor != 1.0 else scene
            else:
                unit, factor = unit_scaled(scene), unit_factor(scene)
            self._last = (scene, unit, factor)
        return self._last[1], self._last[2]


class Engine:
    """An engine behind the one interface. strict=False (the viewer, whose camera moves): a pose
    whose near/far cannot be fitted to the mesh draws with the camera's own (an empty view where
    the mesh lies outside them) instead of raising InputError."""

    name = ""
    sampling = ""        # where the float64 reference samples the surface for this engine's images
    sampled = ""         # the same in two words (the viewer's status line)
    own_raster = False   # the reference is evaluated on this engine's own raster (Frame.faces)

    def __init__(self, strict: bool = True, units: "Units | None" = None) -> None:
        self.strict = strict
        self.units = units if units is not None else Units()   # Engines gives both engines one

    def unit(self, scene: "Scene") -> tuple:
        """(the scene as this engine draws it, the power of two its lengths were multiplied by)."""
        return self.units.unit(scene)

    def check(self, scene: "Scene") -> None:
        """near/far against the mesh as the user wrote them (InputError naming their numbers)."""
        if self.strict:
            from .scene.depth import fitted_camera

            fitted_camera(scene)

    def render(self, scene: "Scene", options: Options, depth: bool = False, ids: bool = False,
               faces: bool = False) -> Frame:
        """The frame of (scene, options): options an Options already validated for this engine."""
        self.check(scene)
        unit, factor = self.unit(scene)
        frame = self._render(unit, options, depth, ids, faces)
        if depth and factor != 1.0:   # back to the scene's own units (exact: a power of two), in
            np.divide(frame.depth, np.float32(factor), out=frame.depth)   # place: no fresh pages
        return frame

    def reference(self, scene: "Scene", options: Options, frame: Frame | None = None) -> np.ndarray:
        """float64 (H, W, 4): `options` (the reference method) evaluated in float64 where this
        engine samples the surface; frame: this engine's frame of the scene (with faces) where the
        sampling is its own raster's."""
        return self._reference(self.unit(scene)[0], options, frame)

    def reference_key(self, frame: Frame):
        """What the reference depends on besides the scene: a frame with the same key has the same."""
        return frame.faces if self.own_raster else None

    def _render(self, unit, options, depth, ids, faces) -> Frame:
        raise NotImplementedError

    def _reference(self, unit, options, frame) -> np.ndarray:
        raise NotImplementedError


class GLEngine(Engine):
    """The GL engine on a gl.renderer.Renderer, whose context the caller keeps current."""

    name = "gl"
    sampling = "perspective-correct (the GL G-buffer's barycentrics)"
    sampled = "perspective-correct"

    def __init__(self, renderer: "Renderer", strict: bool = True, units: "Units | None" = None) -> None:
        super().__init__(strict, units)
        self.renderer = renderer

    def draw(self, scene: "Scene", options: Options) -> "Renderer":
        """Draw into the renderer's target, not read back (the viewer copies it, strips read it)."""
        self.check(scene)
        self.renderer.draw_scene(self.unit(scene)[0], options)
        return self.renderer

    def prepare(self, scene: "Scene", options: Options):
        """The prepared VAO of (scene, options) on the renderer: what bench's timed draws repeat."""
        self.check(scene)
        return self.renderer.prepare(self.unit(scene)[0], options)[1]

    def gbuffer(self, scene: "Scene") -> tuple:
        """(triangle id per pixel, barycentrics) of the scene as drawn."""
        return self.renderer.gbuffer(self.unit(scene)[0])

    def _render(self, unit, options, depth, ids, faces) -> Frame:
        r = self.renderer
        r.draw_scene(unit, options, depth=depth, ids=ids)
        rgba, z, obj = r.read_frame(depth, ids)
        return Frame(rgba, z, obj, faces=r.gbuffer(unit)[0] if faces else None)

    def _reference(self, unit, options, frame) -> np.ndarray:
        from .shading.reference import reference_image

        return reference_image(self.renderer, unit, options)


class ScanlineEngine(Engine):
    """The paper's scan-line engine (numba, imported on first use: the GL path never loads it)."""

    name = M.SCANLINE
    sampling = "screen-space linear, on the scan-line engine's own pixels"
    sampled = "screen-space linear"
    own_raster = True

    def _render(self, unit, options, depth, ids, faces) -> Frame:
        from . import scanline

        if not (depth or ids or faces):
            return Frame(scanline.render(unit, options, strict=self.strict))
        rgba, z, obj, tri = scanline.outputs(unit, options, depth, ids, faces, strict=self.strict)
        return Frame(np.ascontiguousarray(rgba, dtype=np.float32), z, obj, tri)

    def _reference(self, unit, options, frame) -> np.ndarray:
        from .shading.reference import screen_reference

        if frame is None or frame.faces is None:
            frame = self._render(unit, options, False, False, True)
        return screen_reference(unit, options, frame.faces)


class Engines:
    """The two engines, sharing one GL Renderer (the scan-line engine's reference never needs it;
    compare's perspective-correct check does): engines[options.engine]."""

    def __init__(self, renderer: "Renderer | None", strict: bool = True) -> None:
        self.units = Units()
        self.gl = GLEngine(renderer, strict, self.units) if renderer is not None else None
        self.scanline = ScanlineEngine(strict, self.units)

    def use_renderer(self, renderer: "Renderer") -> None:
        """The GL engine on this renderer (made once it exists), sharing the scan-line engine's rescale."""
        self.gl = GLEngine(renderer, self.scanline.strict, self.units)

    def __getitem__(self, name: str) -> Engine:
        if name == M.SCANLINE:
            return self.scanline
        if self.gl is None:
            raise RuntimeError("Engines: no GL renderer was given")
        return self.gl
