"""`pyrender-app methods`: the registry (pyrender_app/shading/methods.py), printed with each
scan-line loop's operations counted on the engine's own code."""

from __future__ import annotations

from ..measure.opcount import span_ops
from ..shading import methods as M


def run(args) -> int:
    print(listing())
    return 0


def _fmt(ops: dict) -> str:
    return ", ".join(f"{ops[k]:g} {k}" for k in M.OPS if ops.get(k)) or "0"


def listing() -> str:
    """What `pyrender-app methods` prints: each method in registry order, then the vector equations."""
    lines = ["per-fragment counts: one directional light, infinite viewer, phong highlight, "
             "as our GLSL is written (rule: pyrender_app/shading/methods.py)"]
    for i, m in enumerate(M.ALL, 1):
        o = m.ops
        lines.append(f"{i}. {m.name}{'  (exact)' if m.exact else ''}: {m.summary}")
        lines.append(f"     engines: {', '.join(m.engines)}; scan-line vector loop: {m.scanline.surface or 'none'}")
        lines.append(f"     equations: {'; '.join(m.equations)}")
        if o:
            lines.append(f"     per fragment (our GLSL): {o['adds']} adds, {o['muls']} muls, "
                         f"{o['divs']} divs, {o['sqrts']} sqrts")
        lines.append(f"     paper's count: {m.paper_ops or 'not given'}")
        for key, loop in m.scanline.loops.items():
            p = M.LOOPS[loop]
            lines.append(f"     scan-line loop ({key}): {loop}, {p.what}: counted {_fmt(span_ops(p.span))} per pixel"
                         + (f"; paper {_fmt(p.paper)}" if p.paper else ""))
        lines.append(f"     default --vectors: {m.default_vectors}")
    lines.append("light and view vectors (--vectors exact|reflect|reflect-literal): " + "; ".join(M.VECTOR_EQUATIONS))
    lines.append(M.HIGHLIGHT_EQUATIONS)
    return "\n".join(lines)
