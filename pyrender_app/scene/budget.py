"""Memory budgets checked before anything large is allocated (constants.py, "input budgets")."""

from __future__ import annotations

from ..constants import COMPARE_BYTES_PER_PIXEL, FRAME_MEMORY_BUDGET, MAX_TRIANGLES, MESH_BYTES_PER_TRIANGLE, RENDER_BYTES_PER_PIXEL, SCANLINE_RENDER_BYTES_PER_PIXEL
from ..errors import InputError


def check_triangles(count: int, where: str) -> None:
    if count > MAX_TRIANGLES:
        raise InputError(where, f"{count} triangles exceed the budget of {MAX_TRIANGLES} "
                                f"(~{MAX_TRIANGLES * MESH_BYTES_PER_TRIANGLE / 1e9:.1f} GB at "
                                f"{MESH_BYTES_PER_TRIANGLE} bytes a triangle)")


def check_frame(width: int, height: int, bytes_per_pixel: int, command: str) -> None:
    """Refuse a frame whose buffers would pass FRAME_MEMORY_BUDGET."""
    need = width * height * bytes_per_pixel
    if need > FRAME_MEMORY_BUDGET:
        most = int((FRAME_MEMORY_BUDGET / bytes_per_pixel) ** 0.5)
        raise InputError("--width/--height", f"{command} at {width}x{height} needs ~{need / 2**30:.1f} GiB "
                                             f"({bytes_per_pixel} bytes a pixel), over the budget of "
                                             f"{FRAME_MEMORY_BUDGET / 2**30:.0f} GiB (at most ~{most}x{most})")


def check_render(scene, scanline: bool) -> None:
    """The frame budget of one picture (scanline: drawn by the scan-line engine, which holds
    more per pixel): the API's render and the command line's pass here."""
    per_pixel = SCANLINE_RENDER_BYTES_PER_PIXEL if scanline else RENDER_BYTES_PER_PIXEL
    check_frame(scene.camera.width, scene.camera.height, per_pixel, "render")


def check_compare(scene) -> None:
    """The frame budget of a comparison (pa.compare, compare, bench: all pass through accuracy())."""
    check_frame(scene.camera.width, scene.camera.height, COMPARE_BYTES_PER_PIXEL, "compare")
