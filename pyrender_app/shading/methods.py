"""The method registry: everything the other layers ask about a shading method.

One record per method: its summary and equations, which stage lights which
terms, what the fragment stage needs interpolated, its GLSL chunk, its
float64 surface (pyrender_app/shading/surfaces.py), its operation counts, the
scan-line engine's constant-L loops (LOOPS, the one table of the paper's counts), the engines that
run it (`extra["scanline"]`: the scan-line engine's inner loop) and its default --vectors. No other module switches on a method's
name: features are derived from the record (pyrender_app/gl/program.py), the
float64 twin lights the record's surface (pyrender_app/shading/reference.py).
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
from ..errors import InputError

TERMS = ("diffuse", "specular")
NEEDS = ("N", "H", "face_normal", "vertex_lighting")


def _ops(adds=0, subs=0, muls=0, divs=0, sqrts=0) -> dict:
    return {"adds": adds, "subs": subs, "muls": muls, "divs": divs, "sqrts": sqrts}


@dataclass(frozen=True)
class PaperLoop:
    """One of the scan-line engine's constant-L span loops (one light, an infinite viewer), by
    the names of its two functions in pyrender_app/scanline/kernels.py: `setup` forms the
    recurrence's start values from the span's first pixel, `span` runs its pixels. `section`
    writes it, `paper` is its per-pixel count as the paper states it (None: it states none),
    `unstated` the operations the loop does beyond that count. `highlight`: the base it forms
    beside N'.L (None: the diffuse value alone; "phong" R.V; "blinn" N'.H_b). `h_slot`: the
    span's N attribute holds H = n + N (Eq. 28), as reflection's loops read it. `pieces`: its
    recurrence drifts in float32 whatever the span's length, so the engine always sets it up
    afresh every few pixels, by the shiniest material (scanline/engine.equal_angle_restart)."""
    section: str
    what: str
    setup: str
    span: str
    paper: dict | None
    unstated: dict = field(default_factory=dict)
    highlight: str | None = None
    h_slot: bool = False
    pieces: bool = False

    @property
    def outputs(self) -> int:
        """Values the loop writes per pixel: N'.L, and the highlight's base when it has one."""
        return 1 if self.highlight is None else 2


def _loop(section, what, setup, span, paper=None, unstated=None, highlight=None, h_slot=False, pieces=False):
    return PaperLoop(section, what, setup, span, paper, unstated or {}, highlight, h_slot, pieces)


# The one table of the engine's paper loops, keyed by loop id, in the engine's dispatch order:
# the scan-line engine resolves each entry's functions by name (kernels.SPANS) and numbers its
# dispatch branches by this order (raster.run_paper_loop, generated from it); the method records
# below, `claims`, `methods`, the operation counter and the tests read the same entries. Adding a
# loop: one entry here and its two functions in kernels.py.
LOOPS = {
    "duff-diffuse": _loop("1.2", "Duff's N.L/|N| (Eq. 3-8)", "duff_setup", "duff_diffuse_span",
                          _ops(adds=3, divs=1, sqrts=1)),
    "duff-eq34": _loop("4.2", "Duff + R.V by Eq. 34: the paper's Phong (Fig. 2)", "duff_rv_setup", "duff_eq34_span",
                       _ops(adds=4, subs=1, muls=3, divs=1, sqrts=1), highlight="phong"),
    "duff-eq33": _loop("4.2", "Duff + R.V by Eq. 33", "duff_rv_setup", "duff_eq33_span",
                       _ops(adds=4, subs=1, muls=1, divs=2, sqrts=1), highlight="phong"),
    "duff-blinn": _loop("4.2", "Duff + Blinn's N.H, 1/sqrt(q) shared", "duff_blinn_setup", "duff_blinn_span",
                        _ops(adds=4, muls=2, divs=1, sqrts=1), highlight="blinn"),
    "duff-eq17": _loop("4.2", "Duff + the hybrid's fast R.V (Eq. 17)", "duff_eq17_setup", "duff_eq17_span",
                       _ops(adds=5, divs=2, sqrts=1), highlight="phong"),
    "hybrid-diffuse": _loop("3", "hybrid's Gouraud diffuse: an interpolated intensity", "hybrid_diffuse_setup",
                            "hybrid_diffuse_span", _ops(adds=1)),
    "hybrid": _loop("3", "hybrid: Gouraud diffuse (1 add) + R.V without a square root (Eq. 23-26)",
                    "hybrid_setup", "hybrid_span", _ops(adds=5, divs=1),
                    _ops(adds=1), highlight="phong"),    # the N.L > 0 gate's recurrence
    "hybrid-blinn": _loop("3, 4.2", "hybrid with (N.H)^2/(N.N), the exponent halved", "hybrid_blinn_setup",
                          "hybrid_blinn_span", highlight="blinn"),
    "reflection-diffuse": _loop("4", "reflection's N'.L (Eq. 30-32)", "reflection_setup", "reflection_diffuse_span",
                                _ops(adds=4, divs=1), h_slot=True),
    "reflection-eq34": _loop("4.3", "reflection + R.V by Eq. 34", "reflection_rv_setup", "reflection_eq34_span",
                             _ops(adds=6, subs=1, muls=3, divs=1), highlight="phong", h_slot=True),
    "reflection-blinn": _loop("4.3", "reflection + N.H by Eq. 29", "reflection_blinn_setup", "reflection_blinn_span",
                              _ops(adds=6, muls=2, divs=1), highlight="blinn", h_slot=True),
    "reflection-eq17": _loop("4.3", "reflection + the hybrid's fast R.V", "reflection_eq17_setup",
                             "reflection_eq17_span", _ops(adds=8, divs=2), highlight="phong", h_slot=True),
    "phong-vector": _loop("1.1", "N advanced as a vector, normalized per pixel (Eq. 2), R.V by Eq. 9",
                          "phong_vector_setup", "phong_vector_span", highlight="phong"),
    "equal-angle-diffuse": _loop("-", "equal-angle normals: N'.L", "equal_angle_setup", "equal_angle_diffuse_span",
                                 pieces=True),
    "equal-angle-eq34": _loop("-", "equal-angle normals: N'.L and R.V", "equal_angle_setup", "equal_angle_span",
                              highlight="phong", pieces=True),
    "equal-angle-blinn": _loop("-", "equal-angle normals: N'.L and N'.H", "equal_angle_setup",
                               "equal_angle_blinn_span", highlight="blinn", pieces=True),
    "taylor-diffuse": _loop("-", "Taylor series: N'.L", "taylor_setup", "taylor_diffuse_span"),
    "taylor-blinn": _loop("-", "Taylor series: N'.L and N'.H", "taylor_setup", "taylor_span", highlight="blinn"),
}
OPS = ("adds", "subs", "muls", "divs", "sqrts")


@dataclass(frozen=True)
class ScanlineLoop:
    """How the scan-line engine (pyrender_app/scanline/) runs a method, by the names
    of pyrender_app/scanline/kernels.py (so this module imports none of it).

    `loops`: the paper's scalar recurrences by highlight (LOOPS ids), used when L
    and V are constant (directional lights, infinite viewer or ks = 0);
    `surface`: the vector loop's N', used otherwise (F - P and E - P interpolated,
    Sections 5-6) and for a highlight without a loop. A method with only one of
    them refuses the other case. `gouraud`: the vertex colours interpolated."""
    loops: Mapping                  # "diffuse" (ks = 0) | "phong" | "blinn" -> a LOOPS id
    surface: str | None             # vector loop's N' id, e.g. "DUFF"
    modify: str = "MODIFY_NONE"     # span ends: as interpolated, normalized (F = 1) or wrapped (Fig. 3)
    prev_light: bool = False        # reflect vectors wrap the previous pixel's L' (Section 5.1)
    half_blinn_exponent: bool = False   # --highlight blinn halves n, as the GL hybrid does
    highlight: str | None = None    # a loop that computes one highlight only, whatever --highlight says
    gouraud: bool = False

    def __post_init__(self):
        """Each highlight key names a LOOPS entry that computes that highlight (fails at import)."""
        for key, lid in self.loops.items():
            if lid not in LOOPS or LOOPS[lid].highlight != (None if key == "diffuse" else key):
                raise ValueError(f"scan-line loop {lid!r} under {key!r}: no LOOPS entry with that highlight")


SCANLINE = "scanline"   # the engine name records key their `extra` by
ENGINES = ("gl", SCANLINE)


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
    engines: tuple = ENGINES        # engines that can run it
    extra: Mapping = field(default_factory=dict)   # an engine's own fields, by engine name

    def __post_init__(self):
        """A record that contradicts itself fails at import, not in a layer that asks it."""
        ok = (set(self.vertex_terms) | set(self.fragment_terms) <= set(TERMS)
              and set(self.needs) <= set(NEEDS)
              and ("vertex_lighting" in self.needs) == bool(self.vertex_terms)
              and bool(self.fragment_terms) == (self.surface is not None)
              # a GL method with a fragment stage names its chunk; a scan-line-only one need not
              and ("gl" not in self.engines or bool(self.fragment_terms) == (self.glsl is not None))
              and set(self.engines) <= set(ENGINES)
              and ((SCANLINE in self.engines) == isinstance(self.extra.get(SCANLINE), ScanlineLoop)))
        if not ok:
            raise ValueError(f"method record {self.name!r} is inconsistent")

    @property
    def scanline(self) -> ScanlineLoop:
        return self.extra[SCANLINE]

    @property
    def stage(self) -> str:
        """Where ambient and diffuse are lit: "vertex" (Gouraud-style) or "fragment"."""
        return "vertex" if "diffuse" in self.vertex_terms else "fragment"


DUFF_LOOPS = {"diffuse": "duff-diffuse", "phong": "duff-eq34", "blinn": "duff-blinn"}
HYBRID_LOOPS = {"diffuse": "hybrid-diffuse", "phong": "hybrid", "blinn": "hybrid-blinn"}
REFLECTION_LOOPS = {"diffuse": "reflection-diffuse", "phong": "reflection-eq34", "blinn": "reflection-blinn"}


METHODS = (
    Method("phong", "N' = N/|N|, exact L and V: the reference",
           ("Eq. 2 N' = N/sqrt(N.N)", "Eq. 9 R = 2N'(N'.L) - L"), True,
           {"adds": 11, "muls": 21, "divs": 1, "sqrts": 1}, None,
           glsl="methods/phong.glsl", surface=S.phong_surface,
           extra={SCANLINE: ScanlineLoop({"phong": "phong-vector"}, "PHONG")}),
    Method("gouraud", "Eq. 1 at each vertex with N_i, L_i, V_i; colours interpolated",
           ("Eq. 1 I = Kd N.L + Ks (R.V)^n at each vertex", "Eq. 9 R at each vertex"), False,
           {"adds": 0, "muls": 0, "divs": 0, "sqrts": 0},
           "1 add per pixel (an interpolated intensity, Section 3)",
           vertex_terms=TERMS, fragment_terms=(), needs=frozenset({"vertex_lighting"}),
           extra={SCANLINE: ScanlineLoop({}, None, gouraud=True)}),
    Method("duff", "diff = (N.L)/sqrt(N.N); R.V by Eq. 34, one 1/sqrt shared",
           ("Eq. 5 diff = p/sqrt(q), p = N.L, q = N.N",
            "Eq. 34 R.V = (2 N.V s)(p s) - L.V, s = 1/sqrt(q) shared with Eq. 5"), True,
           {"adds": 11, "muls": 20, "divs": 1, "sqrts": 1},
           "diffuse (Eq. 5-8): 3 adds, 1 div, 1 sqrt; with the Eq. 34 highlight (Section 4.2): "
           "4 adds, 1 sub, 3 muls, 1 div, 1 sqrt",
           glsl="methods/duff.glsl", surface=S.duff_surface,
           extra={SCANLINE: ScanlineLoop(DUFF_LOOPS, "DUFF")}),
    Method("hybrid", "Gouraud ambient+diffuse; highlight per fragment from the unnormalized N, no sqrt",
           ("Eq. 1 ambient + diffuse at the vertices, interpolated",
            "Eq. 10 (Prop. 2.1) R.V = 2(N.L)(N.V)/(N.N) - L.V for N of any length; "
            "Eq. 17 is its V = [0,0,-1] case"), False,
           {"adds": 9, "muls": 15, "divs": 1, "sqrts": 0},
           "specular (Eq. 23-26): 4 adds, 1 div; diffuse: 1 add (an interpolated intensity)",
           vertex_terms=("diffuse",), fragment_terms=("specular",), needs=frozenset({"N", "vertex_lighting"}),
           glsl="methods/hybrid.glsl", surface=S.hybrid_surface,
           extra={SCANLINE: ScanlineLoop(HYBRID_LOOPS, "HYBRID", half_blinn_exponent=True)}),
    Method("reflection", "N' = 2H(H.n)/(H.H) - n, H = n + N interpolated; diff by Eq. 29",
           ("Eq. 28 H = n + N, interpolated as a varying", "Eq. 27 N' = 2H(H.n)/(H.H) - n",
            "Eq. 29 N'.L = 2(H.L)(H.n)/(H.H) - n.L (sharing 2(H.n)/(H.H) with Eq. 27)",
            "Eq. 34 R.V from N' with s = 1"),
           False, {"adds": 17, "muls": 26, "divs": 1, "sqrts": 0},
           "diffuse (Eq. 30-32): 4 adds, 1 div; with the Eq. 34 highlight (Section 4.3): "
           "6 adds, 1 sub, 3 muls, 1 div",
           default_vectors="reflect", needs=frozenset({"H", "face_normal"}),
           glsl="methods/reflection.glsl", surface=S.reflection_surface,
           extra={SCANLINE: ScanlineLoop(REFLECTION_LOOPS, "REFLECTION")}),
    Method("newton", "N' = N(3 - N.N)/2, one Newton step for 1/sqrt from 1",
           ("not in the paper: N' = N(3 - N.N)/2, one Newton step", "Eq. 9 R = 2N'(N'.L) - L"), False,
           {"adds": 12, "muls": 22, "divs": 0, "sqrts": 0}, None,
           glsl="methods/newton.glsl", surface=S.newton_surface,
           extra={SCANLINE: ScanlineLoop({}, "NEWTON")}),
    Method("unnormalized", "N used as it is: the error floor of doing nothing",
           ("not in the paper: N' = N, no normalization", "Eq. 9 R = 2N'(N'.L) - L"), False,
           {"adds": 9, "muls": 15, "divs": 0, "sqrts": 0}, None,
           glsl="methods/unnormalized.glsl", surface=S.unnormalized_surface,
           extra={SCANLINE: ScanlineLoop({}, "UNNORMALIZED")}),
)


def _scanline_only(name, summary, equations, loop, surface, paper_ops=None, exact=False, default_vectors="exact",
                   vertex_diffuse=False):
    """A method only a scan-line loop can run (the GL engine refuses it): its error is
    measured against phong, `surface` is the float64 formula it equals or approximates."""
    return Method(name, summary, equations, exact, {}, paper_ops, default_vectors=default_vectors,
                  vertex_terms=("diffuse",) if vertex_diffuse else (),
                  fragment_terms=("specular",) if vertex_diffuse else TERMS,
                  needs=frozenset({"N", "vertex_lighting"}) if vertex_diffuse else frozenset({"N"}),
                  surface=surface, engines=(SCANLINE,), extra={SCANLINE: loop})


SCANLINE_ONLY = (
    _scanline_only("reflection-prev",
                   "reflection shading wrapping the previous pixel's N' instead of the face normal: "
                   "H = N'(previous pixel) + N, no face normal needed (first pixel: N/|N|)",
                   ("Section 4.1 H = N'_{n-1} + N_n", "Eq. 27 N' = 2H(H.N'_{n-1})/(H.H) - N'_{n-1}"),
                   ScanlineLoop({}, "REFLECTION_PREV"), S.phong_surface,
                   default_vectors="reflect"),
    _scanline_only("reflection-prevl",
                   "reflection shading whose point and spot L' wrap the previous pixel's L' instead "
                   "of S: H = L'(previous pixel) + L (first pixel: (F - P)/|F - P|); spot base S.L'",
                   ("Section 5.1 H = L'_{n-1} + L_n", "Eq. 36 with L'_{n-1} for S"),
                   ScanlineLoop({}, "REFLECTION", prev_light=True), S.reflection_surface,
                   default_vectors="reflect"),
    _scanline_only("reflection-edges",
                   "reflection shading with the edge normals wrapped too: each span runs between "
                   "unit normals 2H(H.n)/(H.H) - n at its ends (Fig. 3)",
                   ("Fig. 3", "Eq. 27 at the span ends", "Eq. 28-32 along the span"),
                   ScanlineLoop(REFLECTION_LOOPS, "REFLECTION", modify="MODIFY_WRAP"),
                   S.reflection_surface, default_vectors="reflect"),
    _scanline_only("hybrid-f1", "hybrid with normalized edge normals, so q0 = F = 1 (Section 3)",
                   ("Section 3 'we could set F = 1'", "Eq. 18-26"),
                   ScanlineLoop(HYBRID_LOOPS, "HYBRID", modify="MODIFY_NORMALIZE",
                                half_blinn_exponent=True), S.hybrid_surface, vertex_diffuse=True),
    _scanline_only("duff-eq33", "Duff's diffuse with R.V = r p/q - L.V: a second division instead of "
                   "Eq. 34's multiplications", ("Eq. 3-8", "Eq. 33"),
                   ScanlineLoop({"diffuse": "duff-diffuse", "phong": "duff-eq33"}, None, highlight="phong"), S.duff_surface,
                   "4 adds, 1 sub, 1 mul, 2 divs, 1 sqrt (Section 4.2)", exact=True),
    _scanline_only("duff-eq17", "Duff's diffuse with R.V by Eq. 17's fast form u/q "
                   "(Section 4.2: 5 adds, 2 divs, 1 sqrt)", ("Eq. 3-8", "Eq. 17 via Eq. 22-26"),
                   ScanlineLoop({"diffuse": "duff-diffuse", "phong": "duff-eq17"}, None, highlight="phong"), S.duff_surface,
                   "5 adds, 2 divs, 1 sqrt (Section 4.2)", exact=True),
    _scanline_only("reflection-fastrv", "reflection diffuse with R.V by Eq. 18-26 on N = H - n "
                   "(Section 4.3: 8 adds, 2 divs)", ("Eq. 30-32", "Eq. 18-26"),
                   ScanlineLoop({"diffuse": "reflection-diffuse", "phong": "reflection-eq17"}, None, highlight="phong"), S.reflection_surface,
                   "8 adds, 2 divs (Section 4.3)"),
    _scanline_only("equal-angle",
                   "Barrera, Hast, Bengtsson 2004: unit normals at equal angles between the span's "
                   "normalized ends, dot products by the Chebyshev recurrence x' = 2cos(t) x - x_prev",
                   ("N(i+1) = 2 cos(t) N(i) - N(i-1)",),
                   ScanlineLoop({"diffuse": "equal-angle-diffuse", "phong": "equal-angle-eq34", "blinn": "equal-angle-blinn"}, None), S.phong_surface),
    _scanline_only("taylor",
                   "Bishop and Weimer 1986: N'.L and N'.H_b by their second-order Taylor series "
                   "(about the span's centre), 2 adds each; highlight Blinn's",
                   ("N'.L ~ f(c) + f'(c) t + f''(c) t^2/2",),
                   ScanlineLoop({"diffuse": "taylor-diffuse", "blinn": "taylor-blinn"}, None, highlight="blinn"), S.phong_surface),
)

# Light and view vectors (--vectors), shared by every method that interpolates them.
VECTOR_EQUATIONS = (
    "Eq. 35 L = (F - P)/|F - P| (exact)",
    "Eq. 36 L' = 2H(H.S)/(H.H) - S, H = S + L (reflect; a point light wraps about normalize(F - c))",
    "Eq. 37 S.L' = 2(H.S)^2/(H.H) - 1 (reflect: the spot factor's base)",
    "Eq. 38 V' = 2H(H.v)/(H.H) - v, H = v + V (reflect: local viewer)",
)
HIGHLIGHT_EQUATIONS = "--highlight blinn: N'.H_b, H_b = normalize(L + V) (Section 4.2; Eq. 29 for reflection, 4.3)"

# METHODS and NAMES: the methods both engines run (the GL commands' default list);
# ALL and ALL_NAMES add the scan-line-only ones.
ALL = METHODS + SCANLINE_ONLY
BY_NAME = {m.name: m for m in ALL}
NAMES = tuple(m.name for m in METHODS)
ALL_NAMES = tuple(m.name for m in ALL)
VECTOR_MODES = ("exact", "reflect", "reflect-literal")
# The exact method: the baseline of every error and of bench's relative_to_phong.
REFERENCE = METHODS[0].name
# The records the paper's claims compare, by name once (pyrender_app/claims/ asks for these).
PHONG, GOURAUD, DUFF, HYBRID, REFLECTION = (BY_NAME[n] for n in ("phong", "gouraud", "duff", "hybrid", "reflection"))
DUFF_EQ33, DUFF_EQ17, REFLECTION_FASTRV = (BY_NAME[n] for n in ("duff-eq33", "duff-eq17", "reflection-fastrv"))
HIGHLIGHTS = ("phong", "blinn")   # --highlight: (R.V)^n or (N'.H_b)^n
DEFAULT_HIGHLIGHT = HIGHLIGHTS[0]


def get(name: str, where: str = "--method") -> Method:
    try:
        return BY_NAME[name]
    except KeyError:
        raise InputError(where, f"unknown method {name!r} (expected one of {', '.join(ALL_NAMES)})") from None


def engine_names(engine: str) -> tuple:
    """The methods an engine runs, in registry order."""
    return tuple(m.name for m in ALL if engine in m.engines)


def require_engine(name: str, engine: str, where: str = "--method") -> Method:
    """The record, or a one-line error naming the option and the engine it needs."""
    m = get(name, where)
    if engine not in m.engines:
        raise InputError(where, f"{name} runs on the {' or '.join(m.engines)} engine only "
                         f"(--engine {m.engines[0]}), not on {engine}")
    return m


def parse_list(text: str | None, where: str = "--methods", engine: str = "gl") -> tuple:
    if text is None:
        return engine_names(engine)
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    if not names:
        raise InputError(where, "empty method list")
    for n in names:
        get(n, where)
    return names
