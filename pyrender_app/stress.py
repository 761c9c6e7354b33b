"""`pyrender-app stress --out DIR`: every hard case x every method (issue 5).

For each case (pyrender_app/hardcases.py), method and vector mode it renders
the guarded program (the product) and the UNGUARDED one (the paper's
formulas as written: a demonstration) and records, per row:

- nonfinite_pixels: pixels with a NaN or Inf channel in the GPU output;
- max_abs_error_vs_phong: clamped RGB over covered pixels against the
  float64 evaluation of phong (exact vectors, the row's highlight);
- max_abs_error_vs_own / _conditioned: against the float64 twin of the row's
  own formula, over all covered pixels / over the pixels not within 1e-3 of a
  singularity (see `audit`);
- guards_fired / guards_near: which guards the float64 evaluation of the
  same formula trips (a guarded quantity below its floor, a pow base above 1
  or 0^0), and which it comes within float32 rounding of (the GPU may trip them).

Writes DIR/stress.json, DIR/stress.html and DIR/img/*.png. Exit status 1 when a
guarded row has a NaN or Inf pixel, else 0: unguarded rows never change it.
"""

from __future__ import annotations

import html
import json
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import hardcases as HC
from . import methods as M
from . import reference as R
from .atomic import check_out_dir, staged_folder, write_bytes, write_text
from .features import Options
from .metrics import clamped_rgb, nan_pixels

# A squared length x of a vector whose operands have size s is "near" its
# floor when x < (NEAR s)^2: |v| within ~16 float32 ulps of 0, where the GPU's
# rounding may make it exactly 0. "Ill-conditioned" when x < (ILL s)^2: the
# float32 result may point anywhere a float64 one does not.
NEAR = 1e-6
ILL = 1e-3
GATE_ILL = 1e-5           # |N'.L| below this: float32 and float64 may gate the highlight differently
POW_NEAR = 1.0 - 1e-6     # a pow base above this may round above 1 on the GPU
POW_ILL = 1e-2            # d(b^n)/db * 1e-6 above this: a float32 rounding of b moves b^n by > 1e-2

GUARDS = {
    # name: (GLSL guard, what it protects)
    "N.N": ("safe_rsqrt / safe_inv, TINY2", "Eq. 2 (phong), Eq. 5/34 (duff), Eq. 10 (hybrid)"),
    "H.H (Eq. 27/29)": ("safe_inv, TINY2", "reflection shading's normal wrap, H = n + N"),
    "|F-P|^2 (Eq. 35)": ("safe_rsqrt, TINY2", "exact L of a point or spot light"),
    "|E-P|^2": ("safe_normalize, TINY2", "exact V of a local viewer"),
    "H.H (Eq. 36/37)": ("safe_inv, TINY2", "reflect-mode L and spot factor, H = S + L"),
    "H.H (Eq. 38)": ("safe_inv, TINY2", "reflect-mode V, H = v + V"),
    "|F-c|^2 (k)": ("dist_rsqrt, TINY_DIST2", "per-triangle scale k = 1/|F - c| and the point light's wrap axis"),
    "|E-c|^2 (k)": ("dist_rsqrt, TINY_DIST2", "per-triangle scale 1/|E - c| of a local V"),
    "|L+V|^2 (Blinn)": ("safe_normalize, TINY2", "Blinn's half vector normalize(L + V)"),
    "attenuation": ("atten_inv, ATTEN_FLOOR", "1/(c0 + c1 d + c2 d^2)"),
    "pow base > 1": ("pow01 clamp to 1", "(R.V)^n, (N'.H)^n, (S.L)^n"),
    "pow 0^0": ("pow01 floor TINY", "a spot with exponent 0 outside its cone"),
}

DEMONSTRATION_NOTE = ("Rows with guarded = false run the UNGUARDED program (the paper's formulas as written, "
                      "no floors or clamps; SPEC 3's max(., 0) kept): a demonstration of what the guards "
                      "prevent, not the product. Only guarded rows decide the exit status.")


# --- float64 audit: which guard would fire -----------------------------------

class _Audit:
    """Per-guard counts over samples; per-pixel ill-conditioning mask."""

    def __init__(self, n_pixels: int):
        self.stats = {}
        self.ill = np.zeros(n_pixels, bool)

    def _entry(self, name):
        return self.stats.setdefault(name, {"fired": 0, "near": 0, "min": None})

    @staticmethod
    def _pixels(mask):
        return mask.any(axis=-1) if mask.ndim == 2 else mask   # corner samples (K, 3) -> pixel

    def squared(self, name, x, floor, scale2, where=None):
        """A squared length x guarded by max(x, floor); `where`: samples where it matters."""
        x = np.asarray(x, np.float64)
        scale2 = np.broadcast_to(np.asarray(scale2, np.float64), x.shape)
        e = self._entry(name)
        fired = x < floor
        near = ~fired & (x < NEAR * NEAR * scale2)
        e["fired"] += int(self._pixels(fired).sum())
        e["near"] += int(self._pixels(near).sum())
        rel = float(np.min(x / np.maximum(scale2, 1e-300))) if x.size else None
        if rel is not None:
            e["min"] = rel if e["min"] is None else min(e["min"], rel)
        ill = x < ILL * ILL * scale2
        self.ill |= self._pixels(ill if where is None else ill & where)

    def floor(self, name, x, floor):
        e = self._entry(name)
        e["fired"] += int(self._pixels(np.asarray(x) < floor).sum())

    def pow_base(self, base, exponent, where=None):
        base = np.asarray(base, np.float64)
        n = np.asarray(exponent, np.float64)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            slope = n * np.clip(base, 0.0, 1.0) ** np.maximum(n - 1.0, 0.0)
        ill = slope * 1e-6 > POW_ILL
        self.ill |= self._pixels(ill if where is None else ill & where)
        e = self._entry("pow base > 1")
        e["fired"] += int(self._pixels(base > 1.0).sum())
        e["near"] += int(self._pixels((base <= 1.0) & (base > POW_NEAR)).sum())
        if np.any(np.asarray(exponent) == 0):
            e0 = self._entry("pow 0^0")
            e0["fired"] += int(self._pixels(base < R.TINY).sum())

    def gate(self, NL):
        self.ill |= self._pixels(np.abs(NL) < GATE_ILL)

    def fired(self):
        return sorted(k for k, v in self.stats.items() if v["fired"])

    def near(self):
        return sorted(k for k, v in self.stats.items() if v["near"] and not v["fired"])


def _norm(v):
    return np.sqrt(R.dot(v, v))


def _audit_stage(a: _Audit, scene, surface, P, centroid, vectors, blinn, diffuse, specular):
    """Guard quantities of one stage (fragment: P (K, 3); vertex: P (K, 3, 3))."""
    eye = np.asarray(scene.camera.position, np.float64)
    v = R.cam_math.view_direction(scene.camera)
    if scene.camera.viewer == "local" and specular:
        EP = -P
        if vectors == "exact":
            a.squared("|E-P|^2", R.dot(EP, EP), R.TINY2, R.dot(P, P))
        else:
            k = np.ones(P.shape[:-1])
            if vectors == "reflect":
                cc = np.broadcast_to(centroid, P.shape) if centroid.ndim == P.ndim else centroid
                a.squared("|E-c|^2 (k)", R.dot(cc, cc), R.TINY_DIST2, R.dot(cc, cc))
                k = 1.0 / np.sqrt(np.maximum(R.dot(cc, cc), R.TINY_DIST2))
            H = v + k[..., None] * EP
            a.squared("H.H (Eq. 38)", R.dot(H, H), R.TINY2, (1.0 + k * _norm(EP)) ** 2)
    V = R.view_vectors(scene, P, vectors, centroid) if specular else None
    samples = R.light_samples(scene, P, vectors, centroid)
    m = scene.material
    for light, (L, _) in zip(scene.lights, samples):
        if light.type != "directional":
            F = np.subtract(light.position, eye)
            FP = F - P
            scale_fp = (_norm(F) + _norm(P)) ** 2
            k = np.ones(P.shape[:-1])
            if vectors == "exact":
                a.squared("|F-P|^2 (Eq. 35)", R.dot(FP, FP), R.TINY2, scale_fp)
            else:
                cc = np.broadcast_to(centroid, P.shape) if centroid.ndim == P.ndim else centroid
                Fc = F - cc
                scale_fc = (_norm(F) + _norm(cc)) ** 2
                if vectors == "reflect" or light.type == "point":
                    a.squared("|F-c|^2 (k)", R.dot(Fc, Fc), R.TINY_DIST2, scale_fc)
                if vectors == "reflect":
                    k = 1.0 / np.sqrt(np.maximum(R.dot(Fc, Fc), R.TINY_DIST2))
                axis = (Fc / np.sqrt(np.maximum(R.dot(Fc, Fc), R.TINY_DIST2))[..., None]
                        if light.type == "point" else light.toward_light)
                H = axis + k[..., None] * FP
                a.squared("H.H (Eq. 36/37)", R.dot(H, H), R.TINY2, (1.0 + k * _norm(FP)) ** 2)
            if light.type == "spot":
                if vectors == "exact":
                    base = R.dot(light.toward_light, L)
                else:
                    base = R.eq37_spot_base(H, light.toward_light)
                a.pow_base(base, light.exponent)
            if light.attenuation is not None:
                c0, c1, c2 = light.attenuation
                d = R.dot(k[..., None] * FP, L) / k
                a.floor("attenuation", c0 + d * (c1 + d * c2), R.ATTEN_FLOOR)
        NL = surface.diffuse(L)
        a.gate(NL)
        if specular and m.ks > 0:
            lit = NL > 0   # the highlight's gate: elsewhere its value is multiplied by 0
            if blinn:
                LV = L + V
                a.squared("|L+V|^2 (Blinn)", R.dot(LV, LV), R.TINY2, 4.0, where=lit)
            a.pow_base(surface.highlight(L, V, NL), m.shininess * surface_scale(surface), where=lit)


def surface_scale(surface):
    return getattr(surface, "exponent_scale", 1.0)


def audit(scene, options: Options, tri, bary) -> _Audit:
    """Evaluate in float64 what each guard of `options`' program sees at the covered pixels."""
    method, vectors, blinn = options.method, options.resolved_vectors(), options.highlight == "blinn"
    mesh = scene.mesh
    eye = np.asarray(scene.camera.position, np.float64)
    covered = tri >= 0
    t, b = tri[covered], bary[covered]
    corners = mesh.faces[t]
    Pc = mesh.positions[corners] - eye
    Nc = mesh.normals[corners]
    P = np.einsum("ki,kij->kj", b, Pc)
    N = np.einsum("ki,kij->kj", b, Nc)
    centroid = Pc.mean(axis=1)
    a = _Audit(len(t))
    specular = scene.material.ks > 0
    if method in ("gouraud", "hybrid"):   # vertex stage: exact vectors at each corner, unit N_i
        _audit_stage(a, scene, R.UnitNormal(Nc, blinn), Pc, np.broadcast_to(centroid[:, None], Pc.shape),
                     "exact", blinn, diffuse=True, specular=specular and method == "gouraud")
    if method == "gouraud":
        return a
    n = mesh.face_normals()[t]
    H = n + N
    if method in ("phong", "duff", "hybrid"):
        a.squared("N.N", R.dot(N, N), R.TINY2, 1.0)
    if method == "reflection":
        a.squared("H.H (Eq. 27/29)", R.dot(H, H), R.TINY2, 4.0)
    surface = R.fragment_surface(method, N, H, n, blinn)
    _audit_stage(a, scene, surface, P, centroid, vectors, blinn,
                 diffuse=method != "hybrid", specular=specular)
    return a


# --- the sweep ---------------------------------------------------------------

def row_options(case, method):
    """Guarded Options for every vector mode / highlight worth rendering for this case."""
    vecs = case.vectors if method != "gouraud" else ("exact",)   # gouraud interpolates no vector
    for vec in vecs:
        for hl in case.highlights:
            yield Options(method, vec, hl)


def _max_err(ref_rgb, img, mask):
    """Largest clamped-RGB difference over mask, NaN/Inf pixels left out (they are counted apart)."""
    finite = np.isfinite(img).all(axis=-1)
    m = mask & finite
    if not m.any():
        return None
    return float(np.abs(clamped_rgb(img) - ref_rgb)[m].max())


def picture(img) -> np.ndarray:
    """RGBA8 of a GPU image, NaN/Inf pixels in magenta so the report shows them."""
    out = np.zeros(img.shape[:2] + (4,), np.uint8)
    out[..., :3] = np.rint(clamped_rgb(img) * 255)
    out[..., 3] = np.where(np.nan_to_num(img[..., 3]) > 0.5, 255, 0)
    bad = ~np.isfinite(img).all(axis=-1)
    out[bad] = (255, 0, 255, 255)
    return out


@dataclass
class CaseResult:
    info: dict
    rows: list
    images: dict       # file name -> RGBA8 picture


def run_case(ctx, case, methods, programs=None, folder=None, keep_images=True) -> CaseResult:
    from .renderer import Renderer

    scene = case.scene(folder)
    r = Renderer(ctx, scene, programs)
    try:
        tri, bary = r.gbuffer()
        covered = tri >= 0
        info = {"name": case.name, "why": case.why, "width": scene.camera.width,
                "height": scene.camera.height, "covered_pixels": int(covered.sum()),
                "triangles": int(len(scene.mesh.faces)), "bounded": case.bounded,
                "vectors": list(case.vectors), "highlights": list(case.highlights),
                "lights": [l.type for l in scene.lights], "viewer": scene.camera.viewer,
                "shininess": scene.material.shininess, "ks": scene.material.ks}
        phong = {hl: clamped_rgb(R.shade(scene, Options("phong", "exact", hl), tri, bary))
                 for hl in case.highlights}
        rows, images = [], {}
        for method in methods:
            for opt in row_options(case, method):
                own = clamped_rgb(R.shade(scene, opt, tri, bary))
                a = audit(scene, opt, tri, bary)
                ill = np.zeros(tri.shape, bool)
                ill[covered] = a.ill
                for guarded in (True, False):
                    o = Options(opt.method, opt.vectors, opt.highlight, guards=guarded)
                    img = r.render(o)
                    if guarded:
                        guarded_rgb = clamped_rgb(img)
                    tag = "" if guarded else "-unguarded"
                    name = f"{case.name}-{method}-{opt.resolved_vectors()}-{opt.highlight}{tag}.png"
                    if keep_images:
                        images[name] = picture(img)
                    rows.append({
                        "case": case.name, "method": method, "vectors": opt.resolved_vectors(),
                        "highlight": opt.highlight, "guarded": guarded, "demonstration": not guarded,
                        "nonfinite_pixels": nan_pixels(img), "covered_pixels": int(covered.sum()),
                        "max_abs_error_vs_phong": _max_err(phong[opt.highlight], img, covered),
                        "max_abs_error_vs_own": _max_err(own, img, covered),
                        "max_abs_error_vs_own_conditioned": _max_err(own, img, covered & ~ill),
                        "ill_conditioned_pixels": int((covered & ill).sum()),
                        # what removing the guards changes (0 for the guarded row itself)
                        "max_abs_diff_vs_guarded": _max_err(guarded_rgb, img, covered),
                        "guards_fired": a.fired(), "guards_near": a.near(),
                        "image": f"img/{name}",
                    })
        return CaseResult(info, rows, images)
    finally:
        r.release()


def summarize(rows) -> dict:
    def part(rs):
        bad = [r for r in rs if r["nonfinite_pixels"]]
        return {"rows": len(rs), "rows_with_nonfinite": len(bad),
                "nonfinite_pixels": sum(r["nonfinite_pixels"] for r in rs),
                "where_nonfinite": [f"{r['case']}/{r['method']}/{r['vectors']}/{r['highlight']}: "
                                    f"{r['nonfinite_pixels']}" for r in bad]}
    product = [r for r in rows if r["guarded"]]
    demo = [r for r in rows if not r["guarded"]]
    p = part(product)
    cond = [r["max_abs_error_vs_own_conditioned"] for r in product
            if r["max_abs_error_vs_own_conditioned"] is not None]
    p["max_abs_error_vs_own_conditioned"] = max(cond) if cond else None
    fired = {}
    for r in product:
        for g in r["guards_fired"]:
            fired.setdefault(g, set()).add(r["case"])
    return {"product": p, "demonstration": part(demo),
            "guards_fired_in_cases": {g: sorted(c) for g, c in sorted(fired.items())}}


def sweep(ctx, methods=M.NAMES, cases=None, keep_images=True, progress=None):
    from .shaders import ProgramCache

    cases = HC.CASES if cases is None else cases

    programs = ProgramCache(ctx)
    results = []
    with tempfile.TemporaryDirectory(prefix="pyrender-stress-") as d:
        for case in cases:
            folder = Path(d) / case.name
            folder.mkdir()
            results.append(run_case(ctx, case, methods, programs, folder, keep_images))
            if progress:
                progress(case.name)
    return results


# --- report ------------------------------------------------------------------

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


def build_report(results, methods, renderer: str) -> dict:
    rows = [r for res in results for r in res.rows]
    summary = summarize(rows)
    status = 1 if summary["product"]["rows_with_nonfinite"] else 0
    return {
        "renderer": renderer, "methods": list(methods),
        "cases": [res.info for res in results],
        "guards": {g: {"glsl": a, "protects": b} for g, (a, b) in GUARDS.items()},
        "note": DEMONSTRATION_NOTE,
        "exit_rule": "1 if any guarded row has a NaN or Inf pixel, else 0; unguarded rows never change it",
        "exit_status": status,
        "summary": summary,
        "rows": rows,
    }


def _json_default(o):
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.floating,)):
        return float(o)
    raise TypeError(type(o).__name__)


def run_stress(args) -> int:
    from .images import png_bytes
    from .platforms import create_context, renderer_string

    methods = M.parse_list(getattr(args, "methods", None))
    out = check_out_dir(args.out)
    ctx = create_context()
    t0 = time.perf_counter()
    results = _with_progress(ctx, methods)
    report = build_report(results, methods, renderer_string(ctx))
    report["seconds"] = round(time.perf_counter() - t0, 2)
    with staged_folder(out, ["img", "stress.json", "stress.html"]) as stage:   # old set or new, never a mix
        img_dir = stage / "img"
        img_dir.mkdir()
        for res in results:
            for name, pic in res.images.items():
                write_bytes(img_dir / name, png_bytes(pic))
        write_text(stage / "stress.json", json.dumps(report, indent=1, default=_json_default) + "\n")
        write_text(stage / "stress.html", stress_html(report))
    _print_summary(report, out)
    return report["exit_status"]


def _with_progress(ctx, methods):
    try:
        from rich.progress import Progress
    except ImportError:  # rich is a dependency; stay usable without it
        return sweep(ctx, methods)
    from rich.console import Console

    console = Console(stderr=True)
    with Progress(console=console, transient=True, disable=not console.is_terminal) as p:
        task = p.add_task("hard cases", total=len(HC.CASES))
        return sweep(ctx, methods, progress=lambda name: p.update(task, advance=1, description=name))


def _print_summary(report, out: Path):
    s = report["summary"]
    lines = [
        f"stress: {len(report['cases'])} hard cases x {len(report['methods'])} methods, "
        f"{s['product']['rows']} guarded rows in {report['seconds']} s on {report['renderer']}",
        f"  guarded (product):        {s['product']['rows_with_nonfinite']} rows with NaN/Inf "
        f"({s['product']['nonfinite_pixels']} pixels); max error vs own float64 formula away from "
        f"singularities {_fmt(s['product']['max_abs_error_vs_own_conditioned'])}",
        f"  unguarded (demonstration): {s['demonstration']['rows_with_nonfinite']} of "
        f"{s['demonstration']['rows']} rows with NaN/Inf ({s['demonstration']['nonfinite_pixels']} pixels)",
    ]
    for w in s["demonstration"]["where_nonfinite"]:
        lines.append(f"    unguarded NaN/Inf: {w}")
    for w in s["product"]["where_nonfinite"]:
        lines.append(f"    GUARDED NaN/Inf: {w}")
    lines.append(f"wrote {out / 'stress.json'} and {out / 'stress.html'}")
    print("\n".join(lines), file=sys.stdout)
