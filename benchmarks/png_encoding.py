"""What save_png spends a picture on, and the PNG deflate level: size against time.

    .venv/bin/python benchmarks/png_encoding.py

Renders spot.obj (the batch benchmark's jobs: its own camera on an orbit, 4 views a size) and
times, in this one process and in CPU time (time.process_time: what a worker spends, whatever
the machine's load), variants interleaved round by round (pyrender_app/interleave.py):
the float -> 8-bit codes by the formula (codes8: a pow per channel, what save_png did before)
and by the exact table (to_rgba8), and the PNG file of those codes through Pillow (its default,
zlib level 6, and level 1: every row tried with all five filters) and through png_bytes (every
row filtered Up) at zlib levels 1-6. Medians; sizes are the mean over the views.
"""

from __future__ import annotations

import io
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from PIL import Image

sys.path.insert(0, str(Path(__file__).resolve().parent))
from api_vs_pyrender import SCENE  # noqa: E402  (benchmarks/ is not a package)
from batch import SPOT, load, orbit  # noqa: E402

import pyrender_app as pa  # noqa: E402
from pyrender_app.interleave import interleave  # noqa: E402
from pyrender_app.output import images as I  # noqa: E402

SIZES = ((320, 240), (640, 480), (1920, 1080))
LEVELS = (1, 2, 3, 4, 6)


def views(w: int, h: int, n: int = 4) -> list:
    with tempfile.TemporaryDirectory() as d:
        scene = Path(d) / "spot.toml"
        scene.write_text(SCENE.format(mesh=SPOT, forward=[-1.0, -0.4, -2.0], w=w, h=h))
        base = pa.load_scene(scene)
        with pa.OffscreenRenderer() as r:
            return [r.render(base.with_camera(position=orbit(i, n))) for i in range(n)]


def pil(pic, **kw) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(pic, "RGBA").save(buf, format="PNG", **kw)
    return buf.getvalue()


def up(level: int):
    def encode(pic) -> bytes:
        I.PNG_DEFLATE_LEVEL = level
        return I.png_bytes(pic)
    return encode


def formula(img) -> np.ndarray:
    out = np.empty(img.shape[:2] + (4,), np.uint8)
    out[..., :3] = I.codes8(img[..., :3])
    out[..., 3] = np.where(img[..., 3] > 0.5, 255, 0)
    return out


def main() -> int:
    print(f"load average before: {load()}")
    kept = I.PNG_DEFLATE_LEVEL
    for w, h in SIZES:
        imgs = views(w, h)
        pics = [I.to_rgba8(img) for img in imgs]
        assert all((formula(img) == p).all() for img, p in zip(imgs, pics))
        variants = {"codes: formula (a pow a channel)": (formula, imgs), "codes: table": (I.to_rgba8, imgs),
                    "PNG: Pillow, level 6 (its default)": (pil, pics),
                    "PNG: Pillow, level 1": (lambda p: pil(p, compress_level=1), pics),
                    **{f"PNG: Up, level {k}": (up(k), pics) for k in LEVELS}}
        reps = max(2, int(2e6 / (w * h)))

        def sample(label):
            f, inputs = variants[label]
            times, sizes = [], []
            for _ in range(reps):
                for x in inputs:
                    t = time.process_time()
                    out = f(x)
                    times.append(time.process_time() - t)
                    if isinstance(out, bytes):
                        sizes.append(len(out))
            return times, sizes

        res = interleave(list(variants), 3, sample)
        print(f"\n{w}x{h}:\n\n| step | CPU ms (median) | file KiB |\n| --- | --- | --- |")
        for label, rounds in res.items():
            times = [t for ts, _ in rounds for t in ts]
            sizes = [s for _, ss in rounds for s in ss]
            size = f"{statistics.mean(sizes) / 1024:.1f}" if sizes else ""
            print(f"| {label} | {1000 * statistics.median(times):.2f} | {size} |")
    I.PNG_DEFLATE_LEVEL = kept
    print(f"\nload average after: {load()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
