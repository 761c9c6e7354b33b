"""The shading methods of SPEC 4: names, equations and per-fragment costs.

`ops` counts the arithmetic our GLSL writes per fragment and per light for a
directional light, an infinite viewer and the Phong highlight, excluding the
pow, the material multiplies and the sum over lights (the paper excludes the
same, Section 1). A dot product counts 3 multiplies and 2 adds; inversesqrt
counts 1 square root and 1 division. `paper_ops` is the paper's count for its
scan-line recurrence (inner loop per pixel), where it gives one: a GPU's
rasterizer interpolates varyings in hardware, so the two are not the same
thing and both are shown.
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import InputError


@dataclass(frozen=True)
class Method:
    name: str
    summary: str
    equations: tuple
    exact: bool           # equals float64 Phong up to float32 rounding
    ops: dict             # adds, muls, divs, sqrts per fragment per light
    paper_ops: str | None
    default_vectors: str = "exact"


METHODS = (
    Method("phong", "N' = N/|N|, exact L and V: the reference",
           ("Eq. 2 normalize", "Eq. 9 R = 2N'(N'.L) - L"), True,
           {"adds": 9, "muls": 16, "divs": 1, "sqrts": 1}, None),
    Method("gouraud", "SPEC 3 at each vertex with N_i, L_i, V_i; colours interpolated",
           ("Eq. 1 at the vertices", "Eq. 9 at the vertices"), False,
           {"adds": 0, "muls": 0, "divs": 0, "sqrts": 0},
           "1 add per pixel (interpolated intensity)"),
    Method("duff", "diff = (N.L)/sqrt(N.N); R.V by Eq. 34, one 1/sqrt shared",
           ("Eq. 5 diffuse p/sqrt(q)", "Eq. 34 I_s = L_z - r s p s"), True,
           {"adds": 9, "muls": 16, "divs": 1, "sqrts": 1},
           "diffuse: 3 adds, 1 div, 1 sqrt (Eq. 5-8); with Eq. 34 highlight: 4 adds, 1 sub, 3 muls, 1 div, 1 sqrt"),
    Method("hybrid", "Gouraud ambient+diffuse; highlight per fragment from the unnormalized N, no sqrt",
           ("Prop. 2.1 / Eq. 10 R = 2N(N.L)/(N.N) - L", "Eq. 17 R.V (V = [0,0,-1] case)"), False,
           {"adds": 9, "muls": 14, "divs": 1, "sqrts": 0},
           "highlight: 4 adds, 1 div (Eq. 23-26); diffuse: 1 add"),
    Method("reflection", "N' = 2H(H.n)/(H.H) - n, H = n + N interpolated; diff by Eq. 29",
           ("Eq. 28 H = n + N as a varying", "Eq. 27 N' wrap", "Eq. 29 N'.L", "Eq. 34 highlight with s = 1"),
           False, {"adds": 17, "muls": 28, "divs": 1, "sqrts": 0},
           "diffuse: 4 adds, 1 div (Eq. 30-32); with Eq. 34 highlight: 6 adds, 1 sub, 3 muls, 1 div",
           default_vectors="reflect"),
    Method("newton", "N' = N(3 - N.N)/2, one Newton step for 1/sqrt from 1",
           ("anchor: Newton step (not in the paper)", "Eq. 9 R"), False,
           {"adds": 10, "muls": 17, "divs": 0, "sqrts": 0}, None),
    Method("unnormalized", "N used as it is: the error floor of doing nothing",
           ("anchor: no normalization", "Eq. 9 R"), False,
           {"adds": 7, "muls": 10, "divs": 0, "sqrts": 0}, None),
)

BY_NAME = {m.name: m for m in METHODS}
NAMES = tuple(m.name for m in METHODS)
VECTOR_MODES = ("exact", "reflect", "reflect-literal")
HIGHLIGHTS = ("phong", "blinn")


def get(name: str, where: str = "--method") -> Method:
    try:
        return BY_NAME[name]
    except KeyError:
        raise InputError(where, f"unknown method {name!r} (expected one of {', '.join(NAMES)})") from None


def parse_list(text: str | None, where: str = "--methods") -> tuple:
    if text is None:
        return NAMES
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    if not names:
        raise InputError(where, "empty method list")
    for n in names:
        get(n, where)
    return names


def describe() -> str:
    """What `pyrender-app methods` prints."""
    lines = []
    for i, m in enumerate(METHODS, 1):
        o = m.ops
        lines.append(f"{i}. {m.name}{'  (exact)' if m.exact else ''}: {m.summary}")
        lines.append(f"     equations: {'; '.join(m.equations)}")
        lines.append(f"     per fragment, per light (our GLSL): {o['adds']} adds, {o['muls']} muls, "
                     f"{o['divs']} divs, {o['sqrts']} sqrts")
        lines.append(f"     paper's count: {m.paper_ops or 'not given'}")
        lines.append(f"     default --vectors: {m.default_vectors}")
    return "\n".join(lines)
