"""The method registry: everything the other layers ask about a shading method.

One record per method: its summary and equations, which stage lights which
terms, what the fragment stage needs interpolated, its GLSL chunk, its
float64 surface (pyrender_app/surfaces.py), its operation counts, the
paper's scan-line recurrences (pyrender_app/scanline.py), the engines that
run it and its default --vectors. No other module switches on a method's
name: features are derived from the record (pyrender_app/program.py), the
float64 twin lights the record's surface (pyrender_app/reference.py).
Adding a method: its record here, its GLSL chunk (glsl/methods/), its
float64 surface function, and a test.

`ops`: the arithmetic our fragment shader evaluates per fragment for one
directional light, an infinite viewer and the phong highlight (R.V), counted
by this rule:

- from the varyings and uniforms to the two bases N'.L and R.V, as the GLSL
  in glsl/ is written, after inlining and with no common-subexpression
  elimination: a value the source computes twice counts twice (phong forms
  N'.L for the diffuse and again inside Eq. 9). A driver's compiler may
  share them. Reflection shares 2(H.n)/(H.H) between Eq. 27 and 29 in the
  source itself, as the paper does (Section 4.3).
- a vec3 dot product is 3 multiplies and 2 adds; vec3 +- vec3 is 3 adds;
  vec3 * scalar is 3 multiplies; a subtraction counts as an add;
  inversesqrt is 1 square root and 1 division (the paper's 1/sqrt(q));
  1.0/x is 1 division; a multiply by the literal 1.0 is folded away.
- not counted (the paper leaves out the same, Section 1): pow and its
  exponent, the material multiplies (kd C, ks C_s, the light's radiance), the
  sum over lights and the ambient term; nor the branch-free guards (max,
  clamp, the N'.L > 0 gate: selections, not arithmetic).

Gouraud's fragment only passes the interpolated colour on: 0. `paper_ops` is
the paper's count for its scan-line recurrences (inner loop per pixel, the
interpolation included and the dot products folded into the recurrences),
where it gives one: a GPU's rasterizer interpolates varyings in hardware, so
the two count different things and both are shown.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping

from . import surfaces as S
from .errors import InputError

TERMS = ("diffuse", "specular")
NEEDS = ("N", "H", "face_normal", "vertex_lighting")


@dataclass(frozen=True)
class Recurrence:
    """One of the paper's scan-line inner loops: run(N1, N2, L, n) -> (values, ops per pixel)."""
    label: str
    run: Callable


@dataclass(frozen=True)
class Method:
    name: str
    summary: str
    equations: tuple
    exact: bool                     # equals float64 Phong up to float32 rounding
    ops: dict                       # adds, muls, divs, sqrts per fragment per light
    paper_ops: str | None
    default_vectors: str = "exact"
    vertex_terms: tuple = ()        # lit at each vertex (N_i, exact L_i and V_i), then interpolated
    fragment_terms: tuple = TERMS   # lit per fragment by `surface`
    needs: frozenset = frozenset({"N"})   # interpolated inputs of the fragment stage (NEEDS)
    glsl: str | None = None         # the fragment chunk (glsl/methods/) defining surface_at_fragment()
    surface: Callable | None = None  # float64 twin: (N, H, n, blinn, probe) -> surface (surfaces.py)
    recurrences: tuple = ()         # the paper's scan-line inner loops (Recurrence)
    engines: tuple = ("gl",)        # engines that can run it
    extra: Mapping = field(default_factory=dict)   # an engine's own fields, by engine name

    def __post_init__(self):
        """A record that contradicts itself fails at import, not in a layer that asks it."""
        ok = (set(self.vertex_terms) | set(self.fragment_terms) <= set(TERMS)
              and set(self.needs) <= set(NEEDS)
              and ("vertex_lighting" in self.needs) == bool(self.vertex_terms)
              and bool(self.fragment_terms) == (self.surface is not None)
              # a GL method with a fragment stage names its chunk; a scan-line-only one need not
              and ("gl" not in self.engines or bool(self.fragment_terms) == (self.glsl is not None)))
        if not ok:
            raise ValueError(f"method record {self.name!r} is inconsistent")

    @property
    def stage(self) -> str:
        """Where ambient and diffuse are lit: "vertex" (Gouraud-style) or "fragment"."""
        return "vertex" if "diffuse" in self.vertex_terms else "fragment"


def _scanline(fn: str, *fixed):
    """A recurrence of pyrender_app/scanline.py, imported when run: (N1, N2, L, n, *fixed after N2)."""
    def run(N1, N2, L, n):
        from . import scanline
        return getattr(scanline, fn)(N1, N2, *fixed, L, n)
    return run


METHODS = (
    Method("phong", "N' = N/|N|, exact L and V: the reference",
           ("Eq. 2 N' = N/sqrt(N.N)", "Eq. 9 R = 2N'(N'.L) - L"), True,
           {"adds": 11, "muls": 21, "divs": 1, "sqrts": 1}, None,
           glsl="methods/phong.glsl", surface=S.phong_surface),
    Method("gouraud", "Eq. 1 at each vertex with N_i, L_i, V_i; colours interpolated",
           ("Eq. 1 I = Kd N.L + Ks (R.V)^n at each vertex", "Eq. 9 R at each vertex"), False,
           {"adds": 0, "muls": 0, "divs": 0, "sqrts": 0},
           "1 add per pixel (an interpolated intensity, Section 3)",
           vertex_terms=TERMS, fragment_terms=(), needs=frozenset({"vertex_lighting"})),
    Method("duff", "diff = (N.L)/sqrt(N.N); R.V by Eq. 34, one 1/sqrt shared",
           ("Eq. 5 diff = p/sqrt(q), p = N.L, q = N.N",
            "Eq. 34 R.V = (2 N.V s)(p s) - L.V, s = 1/sqrt(q) shared with Eq. 5"), True,
           {"adds": 11, "muls": 20, "divs": 1, "sqrts": 1},
           "diffuse (Eq. 5-8): 3 adds, 1 div, 1 sqrt; with the Eq. 34 highlight (Section 4.2): "
           "4 adds, 1 sub, 3 muls, 1 div, 1 sqrt",
           glsl="methods/duff.glsl", surface=S.duff_surface,
           recurrences=(Recurrence("Eq. 3-8 (diffuse)", _scanline("duff_diffuse")),
                        Recurrence("+ Eq. 34 (highlight)", _scanline("duff_with_highlight")))),
    Method("hybrid", "Gouraud ambient+diffuse; highlight per fragment from the unnormalized N, no sqrt",
           ("Eq. 1 ambient + diffuse at the vertices, interpolated",
            "Eq. 10 (Prop. 2.1) R.V = 2(N.L)(N.V)/(N.N) - L.V for N of any length; "
            "Eq. 17 is its V = [0,0,-1] case"), False,
           {"adds": 9, "muls": 15, "divs": 1, "sqrts": 0},
           "specular (Eq. 23-26): 4 adds, 1 div; diffuse: 1 add (an interpolated intensity)",
           vertex_terms=("diffuse",), fragment_terms=("specular",), needs=frozenset({"N", "vertex_lighting"}),
           glsl="methods/hybrid.glsl", surface=S.hybrid_surface,
           recurrences=(Recurrence("Eq. 18-26 (highlight)", _scanline("hybrid_highlight")),)),
    Method("reflection", "N' = 2H(H.n)/(H.H) - n, H = n + N interpolated; diff by Eq. 29",
           ("Eq. 28 H = n + N, interpolated as a varying", "Eq. 27 N' = 2H(H.n)/(H.H) - n",
            "Eq. 29 N'.L = 2(H.L)(H.n)/(H.H) - n.L (sharing 2(H.n)/(H.H) with Eq. 27)",
            "Eq. 34 R.V from N' with s = 1"),
           False, {"adds": 17, "muls": 26, "divs": 1, "sqrts": 0},
           "diffuse (Eq. 30-32): 4 adds, 1 div; with the Eq. 34 highlight (Section 4.3): "
           "6 adds, 1 sub, 3 muls, 1 div",
           default_vectors="reflect", needs=frozenset({"H", "face_normal"}),
           glsl="methods/reflection.glsl", surface=S.reflection_surface,
           recurrences=(Recurrence("Eq. 28-32 (diffuse)", _scanline("reflection_diffuse", (0.0, 0.0, 1.0))),)),
    Method("newton", "N' = N(3 - N.N)/2, one Newton step for 1/sqrt from 1",
           ("not in the paper: N' = N(3 - N.N)/2, one Newton step", "Eq. 9 R = 2N'(N'.L) - L"), False,
           {"adds": 12, "muls": 22, "divs": 0, "sqrts": 0}, None,
           glsl="methods/newton.glsl", surface=S.newton_surface),
    Method("unnormalized", "N used as it is: the error floor of doing nothing",
           ("not in the paper: N' = N, no normalization", "Eq. 9 R = 2N'(N'.L) - L"), False,
           {"adds": 9, "muls": 15, "divs": 0, "sqrts": 0}, None,
           glsl="methods/unnormalized.glsl", surface=S.unnormalized_surface),
)

# Light and view vectors (--vectors), shared by every method that interpolates them.
VECTOR_EQUATIONS = (
    "Eq. 35 L = (F - P)/|F - P| (exact)",
    "Eq. 36 L' = 2H(H.S)/(H.H) - S, H = S + L (reflect; a point light wraps about normalize(F - c))",
    "Eq. 37 S.L' = 2(H.S)^2/(H.H) - 1 (reflect: the spot factor's base)",
    "Eq. 38 V' = 2H(H.v)/(H.H) - v, H = v + V (reflect: local viewer)",
)
HIGHLIGHT_EQUATIONS = "--highlight blinn: N'.H_b, H_b = normalize(L + V) (Section 4.2; Eq. 29 for reflection, 4.3)"

BY_NAME = {m.name: m for m in METHODS}
NAMES = tuple(m.name for m in METHODS)
VECTOR_MODES = ("exact", "reflect", "reflect-literal")
# The exact method: the baseline of every error and of bench's relative_to_phong.
REFERENCE = METHODS[0].name
# The records the paper's claims compare, by name once (pyrender_app/claims/ asks for these).
PHONG, GOURAUD, DUFF, HYBRID, REFLECTION = (BY_NAME[n] for n in ("phong", "gouraud", "duff", "hybrid", "reflection"))
HIGHLIGHTS = ("phong", "blinn")   # --highlight: (R.V)^n or (N'.H_b)^n
DEFAULT_HIGHLIGHT = HIGHLIGHTS[0]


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


def _measured(run) -> str:
    """Operations per pixel, counted while the recurrence runs along an 8-pixel span."""
    _, ops = run((0.0, 0.6, 0.8), (0.6, 0.0, 0.8), (0.0, 0.0, 1.0), 8)
    return ", ".join(f"{ops[k]:g} {k}" for k in ("adds", "subs", "muls", "divs", "sqrts") if ops[k])


def describe() -> str:
    """What `pyrender-app methods` prints: each method in registry order, then the vector equations."""
    lines = ["per-fragment counts: one directional light, infinite viewer, phong highlight, "
             "as our GLSL is written (rule: pyrender_app/methods.py)"]
    for i, m in enumerate(METHODS, 1):
        o = m.ops
        lines.append(f"{i}. {m.name}{'  (exact)' if m.exact else ''}: {m.summary}")
        lines.append(f"     equations: {'; '.join(m.equations)}")
        lines.append(f"     per fragment (our GLSL): {o['adds']} adds, {o['muls']} muls, "
                     f"{o['divs']} divs, {o['sqrts']} sqrts")
        lines.append(f"     paper's count: {m.paper_ops or 'not given'}")
        for rec in m.recurrences:
            lines.append(f"     paper's recurrence {rec.label}, run in float64 (scanline.py): "
                         f"{_measured(rec.run)} per pixel")
        lines.append(f"     default --vectors: {m.default_vectors}")
    lines.append("light and view vectors (--vectors exact|reflect|reflect-literal): " + "; ".join(VECTOR_EQUATIONS))
    lines.append(HIGHLIGHT_EQUATIONS)
    return "\n".join(lines)
