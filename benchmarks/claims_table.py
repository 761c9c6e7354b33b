"""The README table "What the paper claims, and what we measured", from a claims.json.

    python benchmarks/claims_table.py OUT/claims.json              # print the table
    python benchmarks/claims_table.py OUT/claims.json --write README.md

--write replaces what lies between the two marker lines in that file. The GPU
column says "not measured" unless claims.json came from a GPU run: llvmpipe's
timings are never a GPU's.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

BEGIN = "<!-- claims table: benchmarks/claims_table.py -->"
END = "<!-- end of claims table -->"
NOT_MEASURED = "not yet measured"


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def scanline_cell(c: dict) -> str:
    m = c["measured"]
    s = m.get("scanline", m.get("timed"))
    if "counted_by" in m:
        by = m["counted_by"]
        todo = [k for k, v in by.items() if v == NOT_MEASURED]
        return f"counts: {len(by) - len(todo)} of {len(by)} loops counted" + ("" if not todo else "; rest not yet measured")
    if s is None:
        return "-"
    if isinstance(s, dict):
        r = s.get("ratio")
        return f"{r['median']:.3f} ({s['engine']})" if r else f"{s.get('break_even_px', '?')} px ({s['engine']})"
    return str(s)


def gpu_cell(c: dict, doc: dict) -> str:
    gpu = doc.get("engines", {}).get("gpu", "not measured")
    timing = any(k in c["measured"] for k in ("gpu", "scanline", "timed"))
    return "-" if not timing else (gpu if gpu != "not measured" else "not measured")


def table(doc: dict) -> str:
    m = doc["machine"]
    head = (f"Measured {doc['date']} by `pyrender-app claims` ({doc['seconds']:.0f} s) on {m['cpu']}, "
            f"{m['cores']} cores, {m['system']}, Python {m['python']}; GL engine: `{m['renderer']}` "
            f"(Mesa's software rasterizer on the CPU, not a GPU); scan-line engine: {doc['engines']['scanline']}. "
            f"Regenerate: `pyrender-app claims --out out/claims && python benchmarks/claims_table.py "
            f"out/claims/claims.json --write README.md`.")
    rows = ["| claim | section | verdict | measured here | scan-line engine | GPU |", "|---|---|---|---|---|---|"]
    for c in doc["claims"]:
        verdict = c["verdict"]
        cond = c["measured"].get("condition")
        if cond:
            verdict += f": {cond}"
        rows.append("| " + " | ".join(_cell(x) for x in (
            f"`{c['id']}`: {c['statement']}", c["section"], f"**{verdict}**", c["measured"].get("summary", ""),
            scanline_cell(c), gpu_cell(c, doc))) + " |")
    return "\n".join([head, ""] + rows)


def write_between_markers(path: Path, text: str) -> None:
    old = path.read_text()
    if BEGIN not in old or END not in old:
        raise SystemExit(f"{path}: no {BEGIN} ... {END} markers")
    start, end = old.index(BEGIN) + len(BEGIN), old.index(END)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(old[:start] + "\n" + text + "\n" + old[end:])
    tmp.replace(path)


if __name__ == "__main__":
    if len(sys.argv) not in (2, 4) or (len(sys.argv) == 4 and sys.argv[2] != "--write"):
        raise SystemExit(__doc__)
    doc = json.loads(Path(sys.argv[1]).read_text())
    t = table(doc)
    if len(sys.argv) == 4:
        write_between_markers(Path(sys.argv[3]), t)
    else:
        print(t)
