"""The compiled instruction mix of a span loop: what LLVM makes of its pixel loop.

The span loop (scanline/kernels.py) is compiled afresh with the engine's flags for
float32 state, and its optimized LLVM IR read: the blocks that form the pixel
loop (those on a cycle of the control-flow graph) are counted for fadd, fsub,
fmul, fdiv and square roots, per pixel: divided by the stores per iteration
over the loop's outputs per pixel (so an unrolled loop counts the same).
Comparisons and selects (the guards and the gate) are counted apart.
"""

from __future__ import annotations

import re

import numpy as np

from ..scanline import kernels as K
from . import point_loops as PL

KINDS = ("fadd", "fsub", "fmul", "fdiv", "sqrt", "select")
_BLOCK = re.compile(r"^([\w.\-]+):")
_DEFINE = re.compile(r"^define .*@\"?([^\"(]+)\"?\(")


def _functions(ir: str) -> dict:
    out, name, body = {}, None, []
    for line in ir.splitlines():
        m = _DEFINE.match(line)
        if m:
            name, body = m.group(1), []
        elif line.startswith("}") and name:
            out[name] = body
            name = None
        elif name:
            body.append(line)
    return out


def _loop_blocks(body: list) -> dict:
    """{label: lines} of the blocks that lie on a cycle."""
    blocks, label = {}, "entry"
    for line in body:
        m = _BLOCK.match(line)
        if m:
            label = m.group(1)
            blocks[label] = []
        else:
            blocks.setdefault(label, []).append(line)
    succ = {b: set(re.findall(r"label %([\w.\-]+)", " ".join(ls))) for b, ls in blocks.items()}

    def reaches(a, target):
        seen, todo = set(), [a]
        while todo:
            x = todo.pop()
            for y in succ.get(x, ()):
                if y == target:
                    return True
                if y not in seen:
                    seen.add(y)
                    todo.append(y)
        return False

    return {b: ls for b, ls in blocks.items() if reaches(b, b)}


def ir_of(span: str, dtype=np.float32, st=None) -> str:
    """Optimized LLVM IR of `span` (a paper loop of kernels.py or an experiment loop of
    point_loops.py), compiled afresh for state of `dtype`; st: its state (None: the paper
    loop's own setup on opcount.span_inputs)."""
    f = K.jit(getattr(K, span, None) or getattr(PL, span), cache=False)
    from .opcount import paper_state
    n = 64
    st = np.asarray(paper_state(span, n) if st is None else st, dtype)
    f(n, st, np.asarray(K.CONSTANTS, dtype), np.zeros(n, dtype), np.zeros(n, dtype))
    return f.inspect_llvm(f.signatures[0])


def per_pixel(span: str, outputs: int, dtype=np.float32, st=None) -> dict:
    """{fadd, fsub, fmul, fdiv, sqrt, select, fcmp} per pixel of the compiled pixel loop."""
    ir = ir_of(span, dtype, st)
    t = "float" if dtype == np.float32 else "double"
    main = [body for name, body in _functions(ir).items() if span in name and "cpython" not in name
            and "cfunc" not in name]
    if len(main) != 1:
        raise RuntimeError(f"{span}: expected one compiled function, found {len(main)}")
    lines = [ln for ls in _loop_blocks(main[0]).values() for ln in ls]
    text = "\n".join(lines)
    stores = len(re.findall(rf"store {t} ", text))
    if stores == 0 or stores % outputs:
        raise RuntimeError(f"{span}: {stores} stores in the pixel loop for {outputs} outputs per pixel")
    unroll = stores // outputs
    count = {k: len(re.findall(rf"= {k} {t} ", text)) for k in ("fadd", "fsub", "fmul", "fdiv")}
    count["sqrt"] = len(re.findall(r"call [^\n]*(@sqrtf?\(|@llvm\.sqrt\.f(32|64))", text))
    count["select"] = len(re.findall(rf"= select i1 [^,]+, {t} ", text))
    count["fcmp"] = len(re.findall(r"= fcmp ", text))
    return {k: v / unroll for k, v in count.items()}


def fresh(f, compiled=None):
    """f (a compiled function of the engine) compiled afresh with the engine's flags, with every
    compiled function it calls compiled afresh too, so that their LLVM IR can be read (numba
    keeps none for cached code); compiled collects {name: fresh dispatcher}."""
    import types

    import numba

    compiled = {} if compiled is None else compiled
    py = getattr(f, "py_func", f)
    if py.__name__ not in compiled:
        g = dict(py.__globals__)
        for name in py.__code__.co_names:
            if hasattr(g.get(name), "py_func"):
                g[name] = fresh(g[name], compiled)
        compiled[py.__name__] = numba.njit(**dict(K.FLAGS, cache=False))(
            types.FunctionType(py.__code__, g, py.__name__, py.__defaults__, py.__closure__))
    return compiled[py.__name__]
