"""`pyrender-app render SCENE`: one method to PNG and/or raw float32 (docs/scene-format.md)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..shading import methods as M
from ..atomic import check_writable
from ..errors import InputError
from ..output.images import save_raw_strips, to_rgba8, write_npy, write_png
from ..offscreen import STRIP_ROWS, OffscreenRenderer
from ..shading.options import Options
from ..scene.scene import load_scene


def _npy_option(path, option: str, scene) -> None:
    if path is not None:
        if not str(path).lower().endswith(".npy"):
            raise InputError(path, f"{option} must name a .npy file")
        check_writable(path, option, inputs=[scene])


def run(args) -> int:
    options = Options(args.method, args.vectors, args.highlight, engine=args.engine,
                      precision=args.precision).validate()
    output = args.output
    if args.srgb and args.linear:
        raise InputError("--srgb/--linear", "give one: --linear stores the linear values, sRGB is the default")
    if output is None and args.raw is None and args.depth is None and args.ids is None:
        output = f"{Path(args.scene).stem}-{args.method}.png"
    if output is not None:
        if not str(output).lower().endswith(".png"):
            raise InputError(output, "--output must name a .png file")
        check_writable(output, "--output", inputs=[args.scene])
    elif args.srgb or args.linear or args.background is not None:
        raise InputError("--linear/--background", "apply to the PNG: give --output FILE.png too")
    for path, option in ((args.raw, "--raw"), (args.depth, "--depth"), (args.ids, "--ids")):
        _npy_option(path, option, args.scene)
    scene = load_scene(args.scene).with_size(args.width, args.height)

    extra = {}   # "depth", "ids" -> array, from the same draw as the image
    with OffscreenRenderer() as renderer:   # the Python API's renderer: its pixels and its frame budget
        shading = (scene, options.method, options.vectors, options.highlight, options.engine, options.precision)
        wanted = [k for k in ("depth", "ids") if getattr(args, k) is not None]
        if not wanted:
            drawn = renderer.strips(*shading)
        else:   # depth and ids come with the whole image (the streamed path keeps none)
            img, *arrays = renderer.render(*shading, **{k: True for k in wanted})
            extra = dict(zip(wanted, arrays))
            drawn = ((top, img[top:top + STRIP_ROWS]) for top in range(0, len(img), STRIP_ROWS))
        # Stream the readback: raw strips go straight to the file and PNG strips into
        # an 8-bit image, so peak memory holds no full float32 copy (docs/benchmarks.md).
        w, h = scene.camera.width, scene.camera.height
        rgba8 = np.empty((h, w, 4), np.uint8) if output is not None else None

        def strips():
            for top, strip in drawn:
                if rgba8 is not None:
                    to_rgba8(strip, out=rgba8[top:top + len(strip)], srgb=not args.linear, background=args.background)
                yield top, strip

        if args.raw is not None:
            save_raw_strips(args.raw, (h, w, 4), strips())
        else:
            for _ in strips():
                pass
    for key, array in extra.items():
        write_npy(getattr(args, key), array)
    if output is not None:
        write_png(output, rgba8)
    for path in (args.raw, args.depth, args.ids, output):
        if path is not None:
            print(f"wrote {path}")
    return 0
