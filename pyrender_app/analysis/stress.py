"""`pyrender-app stress --out DIR`: every hard case x every method.

For each case (pyrender_app/analysis/hardcases.py), method and vector mode it renders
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

import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import hardcases as HC
from ..shading import methods as M
from ..shading import reference as R
from ..constants import FLOAT64_TINY, TINY
from ..shading.options import Options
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
                      "no floors or clamps; the lighting formula's max(., 0) kept): a demonstration of what the guards "
                      "prevent, not the product. Only guarded rows decide the exit status.")


# --- float64 audit: which guard would fire -----------------------------------

class _Audit(R.NoProbe):
    """The reference's probe: per-guard counts over samples; per-pixel ill-conditioning mask."""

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
        rel = float(np.min(x / np.maximum(scale2, FLOAT64_TINY))) if x.size else None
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
            e0["fired"] += int(self._pixels(base < TINY).sum())

    def gate(self, NL):
        self.ill |= self._pixels(np.abs(NL) < GATE_ILL)

    def fired(self):
        return sorted(k for k, v in self.stats.items() if v["fired"])

    def near(self):
        return sorted(k for k, v in self.stats.items() if v["near"] and not v["fired"])


def audit(scene, options: Options, tri, bary) -> _Audit:
    """Evaluate in float64 what each guard of `options`' program sees at the covered pixels:
    the float64 twin's own formulas (pyrender_app/shading/reference.py), this audit its probe."""
    a = _Audit(int((tri >= 0).sum()))
    R.shade(scene, options, tri, bary, probe=a)
    return a


# --- the sweep ---------------------------------------------------------------

def row_options(case, method):
    """Guarded Options for every vector mode / highlight worth rendering for this case."""
    vecs = case.vectors if M.get(method).fragment_terms else ("exact",)   # vertex-only: no vector interpolated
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
    from ..gl.renderer import Renderer

    scene = case.scene(folder)
    r = Renderer(ctx, programs)
    try:
        tri, bary = r.gbuffer(scene)
        covered = tri >= 0
        info = {"name": case.name, "why": case.why, "width": scene.camera.width,
                "height": scene.camera.height, "covered_pixels": int(covered.sum()),
                "triangles": int(len(scene.mesh.faces)), "bounded": case.bounded,
                "vectors": list(case.vectors), "highlights": list(case.highlights),
                "lights": [l.type for l in scene.lights], "viewer": scene.camera.viewer,
                "shininess": scene.material.shininess, "ks": scene.material.ks}
        phong = {hl: clamped_rgb(R.shade(scene, Options(M.REFERENCE, "exact", hl), tri, bary))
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
                    img = r.render(scene, o)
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
    from ..gl.shaders import ProgramCache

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
