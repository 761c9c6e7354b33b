"""compare's index.html in headless Chromium: every image loads, nothing overflows.

Chromium loads a copy of the page with a probe script appended (the page itself
carries no script); on the load event the probe writes what it measured into
the DOM, which --dump-dom prints. Window widths: 1024 (a laptop) and 800.
Needs Debian's `chromium` (tests/optional.py: skips elsewhere, fails under CI=true).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess

import pytest

from helpers import REPO
from optional import CHROMIUM, require
from pyrender_app import cli

PROBE = """<script>
window.addEventListener('load', () => {
  const root = document.documentElement, width = root.clientWidth;
  const wide = [...document.querySelectorAll('body *')]
    .filter(el => el.getBoundingClientRect().right > width + 0.5).map(el => el.outerHTML.slice(0, 80));
  const out = document.createElement('pre');
  out.id = 'probe';
  out.textContent = JSON.stringify({width, scrollWidth: root.scrollWidth, wide,
    images: [...document.images].map(i => ({src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0}))});
  document.body.appendChild(out);
});
</script>"""


def chromium_args(width: int, height: int) -> list[str]:
    return [shutil.which("chromium"), "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
            "--allow-file-access-from-files", f"--window-size={width},{height}"]


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    require(CHROMIUM)
    out = tmp_path_factory.mktemp("page") / "cmp"
    assert cli.main(["compare", str(REPO / "assets" / "demo.toml"), "--width", "320", "--height", "240",
                     "--out", str(out)]) == 0
    return out


@pytest.mark.parametrize("width", [1024, 800])
def test_compare_page_loads_every_image_and_fits_the_window(page, width):
    html = (page / "index.html").read_text()
    probe = page / f"probe-{width}.html"
    probe.write_text(html.replace("</body>", PROBE + "</body>"))
    p = subprocess.run(chromium_args(width, 768) + ["--dump-dom", probe.as_uri()],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    m = re.search(r'<pre id="probe">(.*?)</pre>', p.stdout, re.S)
    assert m, p.stdout[-2000:]
    got = json.loads(m.group(1).replace("&quot;", '"').replace("&lt;", "<").replace("&gt;", ">")
                     .replace("&amp;", "&"))
    srcs = re.findall(r"<img src='([^']+)'", html)
    assert len(srcs) == 2 + 3 * 7  # reference, grid, and each method's render, difference and FLIP
    assert [i["src"] for i in got["images"]] == srcs
    assert [i["src"] for i in got["images"] if not i["ok"]] == []
    assert got["scrollWidth"] <= got["width"] and got["wide"] == [], got
