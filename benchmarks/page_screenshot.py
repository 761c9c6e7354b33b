"""Regenerate docs/images/compare-page.png: the top of compare's index.html for the
demo, as headless Chromium shows it in a 1024-pixel-wide window.

    .venv/bin/python benchmarks/page_screenshot.py      # needs Debian's chromium
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from pyrender_app import cli  # noqa: E402

WIDTH, HEIGHT = 1024, 1300


def main() -> int:
    chromium = shutil.which("chromium")
    if chromium is None:
        print("needs chromium: apt-get install chromium", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "compare"
        os.chdir(REPO)  # the page's title names the scene as given
        if cli.main(["compare", "assets/demo.toml", "--out", str(out)]) != 0:
            return 1
        shot = REPO / "docs" / "images" / "compare-page.png"
        subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                        f"--window-size={WIDTH},{HEIGHT}", f"--screenshot={shot}",
                        (out / "index.html").as_uri()], check=True, capture_output=True, timeout=120)
    print(f"wrote {shot.relative_to(REPO)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
