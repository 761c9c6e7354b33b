"""The HTML pages: compare's index.html and stress's stress.html, one place."""

from __future__ import annotations

import html

from ..shading import methods as M
from .images import BACKGROUND_CSS
from .report import ROUNDING_CAPTION
from ..analysis.stress import DEMONSTRATION_NOTE, GUARDS


def _fmt(x):
    return "–" if x is None else f"{x:.3g}"


def stress_html(report: dict) -> str:
    s = report["summary"]
    e = html.escape
    out = ["<!doctype html><meta charset='utf-8'><title>pyrender_app stress</title>",
           "<style>body{font:14px sans-serif;margin:1.5em}table{border-collapse:collapse;margin:.5em 0 1.5em}"
           "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}td.l,th.l{text-align:left}"
           "img{image-rendering:pixelated;width:96px}.bad{background:#fcc}.demo{color:#777}</style>",
           "<h1>Hard cases: stress</h1>",
           f"<p>Renderer: {e(report['renderer'])}. {len(report['cases'])} cases, methods "
           f"{e(', '.join(report['methods']))}. Exit status {report['exit_status']}.</p>",
           f"<p><b>Product (guarded)</b>: {s['product']['rows']} rows, {s['product']['rows_with_nonfinite']} "
           f"with a NaN/Inf pixel ({s['product']['nonfinite_pixels']} pixels); largest error against the "
           f"row's own float64 formula away from singularities: "
           f"{_fmt(s['product']['max_abs_error_vs_own_conditioned'])}.<br>"
           f"<b>Demonstration (unguarded)</b>: {s['demonstration']['rows']} rows, "
           f"{s['demonstration']['rows_with_nonfinite']} with a NaN/Inf pixel "
           f"({s['demonstration']['nonfinite_pixels']} pixels).</p>",
           f"<p class='demo'>{e(DEMONSTRATION_NOTE)} NaN/Inf pixels are drawn magenta. Errors are the "
           "largest |difference| of clamped RGB over covered, finite pixels.</p>",
           "<h2>Guards</h2><table><tr><th class='l'>name</th><th class='l'>GLSL</th>"
           "<th class='l'>protects</th><th class='l'>fired (float64) in cases</th></tr>"]
    for g, (glsl, what) in GUARDS.items():
        cases = ", ".join(s["guards_fired_in_cases"].get(g, [])) or "–"
        out.append(f"<tr><td class='l'>{e(g)}</td><td class='l'>{e(glsl)}</td><td class='l'>{e(what)}</td>"
                   f"<td class='l'>{e(cases)}</td></tr>")
    out.append("</table>")
    by_case = {}
    for r in report["rows"]:
        by_case.setdefault(r["case"], []).append(r)
    for c in report["cases"]:
        rows = by_case.get(c["name"], [])
        out.append(f"<h2 id='{e(c['name'])}'>{e(c['name'])}</h2><p>{e(c['why'])} "
                   f"({c['width']}x{c['height']}, {c['covered_pixels']} covered pixels"
                   f"{'' if c['bounded'] else ', no bound claimed against phong'})</p>")
        out.append("<table><tr><th class='l'>method</th><th class='l'>vectors</th><th class='l'>highlight</th>"
                   "<th>guarded</th><th>NaN/Inf</th><th>err vs phong</th><th>err vs own</th>"
                   "<th>own, conditioned</th><th>unguarded</th><th>NaN/Inf</th><th>err vs phong</th>"
                   "<th class='l'>guards fired</th><th class='l'>near</th></tr>")
        for g, u in zip(rows[0::2], rows[1::2]):
            cls = " class='bad'" if g["nonfinite_pixels"] else ""
            ucls = " class='bad'" if u["nonfinite_pixels"] else ""
            out.append(
                f"<tr><td class='l'>{e(g['method'])}</td><td class='l'>{e(g['vectors'])}</td>"
                f"<td class='l'>{e(g['highlight'])}</td><td><img src='{e(g['image'])}'></td>"
                f"<td{cls}>{g['nonfinite_pixels']}</td><td>{_fmt(g['max_abs_error_vs_phong'])}</td>"
                f"<td>{_fmt(g['max_abs_error_vs_own'])}</td><td>{_fmt(g['max_abs_error_vs_own_conditioned'])}</td>"
                f"<td><img src='{e(u['image'])}'></td><td{ucls}>{u['nonfinite_pixels']}</td>"
                f"<td>{_fmt(u['max_abs_error_vs_phong'])}</td>"
                f"<td class='l'>{e(', '.join(g['guards_fired']) or '–')}</td>"
                f"<td class='l'>{e(', '.join(g['guards_near']) or '–')}</td></tr>")
        out.append("</table>")
    return "\n".join(out) + "\n"


def _rounding_note(f: dict) -> str:
    return f": <b>{ROUNDING_CAPTION}</b>" if f.get("diff_caption") == ROUNDING_CAPTION else ""


def index_html(report: dict, files: dict, vectors: str | None, highlight: str) -> str:
    """The page: metrics table, then each method's picture, difference and FLIP map."""
    e = html.escape
    scanline = report["engine"] == M.SCANLINE
    rows = []
    for name, m in report["methods"].items():
        exact = "exact" if M.get(name).exact else "approximation"
        extra = ""
        if scanline:
            pc = m["perspective_correct"]
            extra = (f"<td>{m['coverage_mismatch_pixels']}</td><td>{pc['max_abs_error']:.3g}</td>"
                     f"<td>{pc['coverage_mismatch_pixels']}</td>")
        rows.append(
            f"<tr><td>{e(name)}</td><td>{exact}</td><td>{m['max_abs_error']:.3g}</td>"
            f"<td>{m['rmse']:.3g}</td><td>{m['flip_mean']:.4f}</td><td>{m['nan_pixels']}</td>"
            f"<td>{m['covered_pixels']}</td>{extra}</tr>")
    extra_heads = ("<th>coverage mismatch</th><th>max abs error vs perspective-correct</th>"
                   "<th>pixels only one covers</th>") if scanline else ""
    scanline_note = ("<p>The scan-line engine interpolates linearly in screen space, as the paper's "
                     "loops do, so its reference is the same float64 formula on the engine's own "
                     "pixels with screen-space barycentrics: an exact method differs by float32 "
                     "rounding only. The last columns compare it with the perspective-correct "
                     "reference of the GL engine over the pixels both cover, and count the "
                     "silhouette pixels only one of them covers.</p>") if scanline else ""
    figures = []
    for name in report["methods"]:
        f = files[name]
        figures.append(
            f"<h3>{e(name)}</h3><div class=row>"
            f"<figure><img src='{e(f['image'])}'><figcaption>render</figcaption></figure>"
            f"<figure><img src='{e(f['diff'])}'><figcaption>|render - reference| (max over RGB), "
            f"scale 0..{f['diff_top']:g}{_rounding_note(f)}</figcaption></figure>"
            f"<figure><img src='{e(f['flip'])}'><figcaption>FLIP error (0..1)</figcaption></figure></div>")
    return f"""<!doctype html>
<html><head><meta charset="utf-8"><title>compare: {e(report['scene'])}</title>
<style>
body {{ font-family: sans-serif; margin: 1.5em; max-width: 100%; }}
table {{ border-collapse: collapse; }} td, th {{ border: 1px solid #999; padding: 3px 8px; text-align: right; }}
td:first-child, td:nth-child(2) {{ text-align: left; }}
.row {{ display: flex; gap: 10px; flex-wrap: wrap; }} figure {{ margin: 0; }}
img {{ max-width: min(420px, 100%); height: auto; border: 1px solid #ccc;
       background: {BACKGROUND_CSS}; }}
figure {{ max-width: 100%; }} figcaption {{ max-width: 420px; }}
</style></head><body>
<h1>{e(report['scene'])}: every method against float64 Phong</h1>
<p>{report['width']}x{report['height']}; engine {e(report['engine'])}, precision
{e(report['precision'])}; reference sampling: {e(report['reference_sampling'])};
--vectors {e(vectors or 'method default')},
--highlight {e(highlight)}. Errors are over covered pixels of RGB clamped to [0, 1], against the
float64 evaluation of exact Phong (<code>pyrender_app/shading/reference.py</code>). FLIP is LDR-FLIP
(flip-evaluator), mean over covered pixels. Difference maps are magnified: full brightness is the
value printed at the right end of each colour strip. Uncovered pixels are transparent in the PNGs and
shown on dark grey ({BACKGROUND_CSS}) here, in grid.png and in the viewer.</p>
{scanline_note}
<table><tr><th>method</th><th>kind</th><th>max abs error</th><th>RMSE</th><th>FLIP mean</th>
<th>NaN pixels</th><th>covered pixels</th>{extra_heads}</tr>
{chr(10).join(rows)}
</table>
<h2>Reference</h2><figure><img src='{e(files['reference'])}'><figcaption>float64 Phong</figcaption></figure>
<h2>Grid</h2><img src='{e(files['grid'])}' style='max-width: 100%'>
<h2>Methods</h2>
{chr(10).join(figures)}
<p>Data: <a href='report.json'>report.json</a></p>
</body></html>
"""
