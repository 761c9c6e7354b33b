"""Regenerate docs/testing.md's picture of a failed golden check (docs/images/golden-failure.png).

    .venv/bin/python benchmarks/golden_failure_picture.py

A real pytest run in a scratch folder: the first golden test of docs/testing.md writes
its golden with --update-golden, the key light is dimmed to 0.6, and the run fails. The
picture is the failure's first line and the three pictures it left, side by side.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

REPO = Path(__file__).resolve().parent.parent
OUT = REPO / "docs" / "images" / "golden-failure.png"
TEST = '''from pathlib import Path
import pyrender_app as pa

def test_torus(golden, offscreen_renderer):
    scene = pa.load_scene(Path(__file__).with_name("scene.toml"))
    golden.check(offscreen_renderer.render(scene, method="phong"), "torus")
'''


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        scene = (REPO / "assets" / "demo.toml").read_text().replace("width = 640", "width = 240") \
            .replace("height = 480", "height = 180")
        (d / "scene.toml").write_text(scene)
        (d / "test_torus.py").write_text(TEST)
        run = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"]
        subprocess.run(run + ["--update-golden"], cwd=d, check=True, capture_output=True)
        (d / "scene.toml").write_text(scene.replace("intensity = 0.8", "intensity = 0.48"))
        out = subprocess.run(run, cwd=d, capture_output=True, text=True).stdout
        lines = [w for l in out.splitlines() if re.match(r"E\s", l)
                 for w in textwrap.wrap(l, 150, subsequent_indent="E           ")]
        report = d / "golden-report" / "test_torus" / "torus"
        pics = [Image.open(report / f"{n}.png").convert("RGBA") for n in ("expected", "actual", "difference")]
    font = ImageFont.load_default(size=13)
    gap, w = 8, sum(p.width for p in pics) + 4 * 8
    text_h = 18 * len(lines) + 8
    canvas = Image.new("RGBA", (max(w, 1100), text_h + max(p.height for p in pics) + 2 * 22), (255, 255, 255, 255))
    draw = ImageDraw.Draw(canvas)
    for i, line in enumerate(lines):
        draw.text((gap, 4 + 18 * i), line, fill=(160, 0, 0), font=font)
    x = gap
    for name, p in zip(("expected.png", "actual.png", "difference.png"), pics):
        draw.text((x, text_h + 4), name, fill=(0, 0, 0), font=font)
        bg = Image.new("RGBA", p.size, (46, 46, 51, 255))
        canvas.paste(Image.alpha_composite(bg, p), (x, text_h + 22))
        x += p.width + gap
    canvas.convert("RGB").save(OUT)
    print(f"wrote {OUT.relative_to(REPO)}: {np.asarray(canvas).shape[1]}x{np.asarray(canvas).shape[0]}")


if __name__ == "__main__":
    main()
