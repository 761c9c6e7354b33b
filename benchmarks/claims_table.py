"""The README table "What the paper claims, and what we measured", and docs/claims.md's table of
the timed pairs, from one claims.json.

    python benchmarks/claims_table.py OUT/claims.json              # print the README table
    python benchmarks/claims_table.py OUT/claims.json [--gpu GPU/claims.json] --write README.md --write docs/claims.md

--write replaces what lies between a file's marker lines: the README table between BEGIN and
END, the timed pairs' table between PAIRS_BEGIN and PAIRS_END (a file may hold either or both). The GPU
column says "not measured" unless --gpu names the claims.json of a run on a GPU
(one whose GL renderer is not a software rasterizer: llvmpipe's timings are
never a GPU's; such a file is refused).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from pyrender_app.claims.command import is_gpu  # noqa: E402
from pyrender_app.claims.record import NOT_MEASURED  # noqa: E402

BEGIN = "<!-- claims table: benchmarks/claims_table.py -->"
END = "<!-- end of claims table -->"
PAIRS_BEGIN = "<!-- claims pairs: benchmarks/claims_table.py -->"
PAIRS_END = "<!-- end of claims pairs -->"


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def scanline_cell(c: dict) -> str:
    """The scan-line engine's part of a claim: its timed ratios, its break-even span, or its counts."""
    m = c["measured"]
    if "counted_by" in m:
        return "counted on its loops" + ("; compiled mix beside" if m.get("compiled") else "")
    timed = {k: v for k, v in m.items() if k == "scanline" or k.startswith("scanline_")}
    if timed:
        return "; ".join(f"{k.replace('scanline_', '').replace('scanline', 'pair')}: {v['ratio']['median']:.3f}"
                         if isinstance(v, dict) else f"{k}: {v}" for k, v in timed.items())
    t = m.get("timed")
    if isinstance(t, dict):
        return f"break-even {t['break_even_px']:.1f} px"
    return "-" if t is None else str(t)


def gpu_cell(c: dict, gpu_doc: dict | None) -> str:
    """The GPU run's GL ratios for a timing claim; '-' for a claim that times nothing."""
    if "gpu" not in c["measured"]:
        return "-"
    if gpu_doc is None:
        return "not measured"
    g = next((x for x in gpu_doc["claims"] if x["id"] == c["id"]), None)
    ratios = [f"{k[3:]}: {v['ratio']['median']:.3f}" for k, v in (g or {}).get("measured", {}).items()
              if k.startswith("gl_")]
    return f"{g['verdict']}; " + "; ".join(ratios) if ratios else "not measured"


def table(doc: dict, gpu_doc: dict | None = None) -> str:
    m = doc["machine"]
    if gpu_doc is not None and not is_gpu(gpu_doc["machine"]["renderer"]):
        raise SystemExit(f"--gpu: renderer {gpu_doc['machine']['renderer']!r} is a software rasterizer, not a GPU")
    head = (f"Measured {doc['date']} by `pyrender-app claims` ({doc['seconds']:.0f} s) on {m['cpu']}, "
            f"{m['cores']} cores, {m['system']}, Python {m['python']}"
            + (f", load average {m['load_average'][0]} at the start and {m['load_average'][1]} at the end"
               if m.get("load_average") else "")
            + f"; GL engine: `{m['renderer']}` "
            f"{'' if is_gpu(m['renderer']) else '(a software rasterizer on the CPU, not a GPU)'}; "
            f"scan-line engine: {doc['engines']['scanline']}. "
            f"Regenerate: `pyrender-app claims --out out/claims && python benchmarks/claims_table.py "
            f"out/claims/claims.json --write README.md --write docs/claims.md`."
            + (f" GPU column: `{gpu_doc['machine']['renderer']}`, {gpu_doc['date']}." if gpu_doc else
               " GPU: not measured."))
    rows = ["| claim | section | verdict | measured here | scan-line engine | GPU |", "|---|---|---|---|---|---|"]
    for c in doc["claims"]:
        verdict = c["verdict"]
        cond = c["measured"].get("condition")
        if cond:
            verdict += f": {cond}"
        rows.append("| " + " | ".join(_cell(x) for x in (
            f"`{c['id']}`: {c['statement']}", c["section"], f"**{verdict}**", c["measured"].get("summary", ""),
            scanline_cell(c), gpu_cell(c, gpu_doc))) + " |")
    return "\n".join([head, ""] + rows)


def pairs_table(doc: dict) -> str:
    """Every timed scan-line pair of the run: the claim, what a and b are, the ratio, its interval,
    the rounds, the span timed and the outcome, with the run's date and machine."""
    m = doc["machine"]
    rows = [f"From the run of {doc['date']} ({m['cpu']}, {m['cores']} cores"
            + (f", load average {m['load_average'][0]}-{m['load_average'][1]}" if m.get("load_average") else "")
            + f"; {doc['engines']['scanline']}), the same claims.json as the README's table.", "",
            "| claim | pair | a | b | a / b (95% CI) | rounds | span px | outcome |", "|---|---|---|---|---|---|---|---|"]
    for c in doc["claims"]:
        for key, v in c["measured"].items():
            if not (key == "scanline" or key.startswith("scanline_")) or not isinstance(v, dict) or "ratio" not in v:
                continue
            r = v["ratio"]
            ci = r.get("ci95") or [r["min"], r["max"]]
            lo, hi = ci
            outcome = ("equal within 2%" if 0.98 <= lo and hi <= 1.02 else "faster" if hi < 1 else
                       "slower" if lo > 1 else "undecided")
            rows.append("| " + " | ".join(_cell(x) for x in (
                f"`{c['id']}`", key, v["what"]["a"], v["what"]["b"], f"{r['median']:.3f} ({lo:.3f}-{hi:.3f})",
                r["rounds"], v.get("span_px") or "-", outcome)) + " |")
    return "\n".join(rows)


def write_between_markers(path: Path, texts: dict) -> None:
    """texts: {(begin, end): text}; each replaces what lies between its markers where the file has them."""
    old = path.read_text()
    found = [(b, e) for b, e in texts if b in old and e in old]
    if not found:
        raise SystemExit(f"{path}: none of the markers {[b for b, _ in texts]}")
    for b, e in found:
        start, end = old.index(b) + len(b), old.index(e)
        old = old[:start] + "\n" + texts[b, e] + "\n" + old[end:]
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(old)
    tmp.replace(path)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("claims")
    ap.add_argument("--gpu", help="claims.json of a run on a GPU")
    ap.add_argument("--write", action="append", help="a file with marker lines (README.md, docs/claims.md); repeatable")
    a = ap.parse_args()
    doc = json.loads(Path(a.claims).read_text())
    t = table(doc, json.loads(Path(a.gpu).read_text()) if a.gpu else None)
    for path in a.write or ():
        write_between_markers(Path(path), {(BEGIN, END): t, (PAIRS_BEGIN, PAIRS_END): pairs_table(doc)})
    if not a.write:
        print(t)
