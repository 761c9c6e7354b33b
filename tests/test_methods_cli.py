"""`pyrender-app methods`, the op counts in pyrender_app/shading/methods.py, and what the
methods' GLSL does and does not compute.

The op counts are checked against the GLSL itself: a small counter below
parses the preprocessed fragment source (the text the driver compiles) and
counts the arithmetic of surface_at_fragment + surface_diffuse +
surface_highlight (the two bases N'.L and R.V) by the rule in methods.py's
docstring, inlining each call with no common-subexpression elimination.
"""

from __future__ import annotations

import re
import subprocess

import pytest

from helpers import APP, PYTHON, REPO, run_env, scene_toml
from pyrender_app.shading import methods as M
from pyrender_app.shading.options import Options
from pyrender_app.gl.program import describe
from pyrender_app.scene.scene import parse_scene
from pyrender_app.gl.shaders import glsl_dir

METHOD_ORDER = ("phong", "gouraud", "duff", "hybrid", "reflection", "newton", "unnormalized")

_MESH = 'primitive = "icosphere"\nsubdivisions = 1'
_CAM = 'width = 32\nheight = 24\nviewer = "{viewer}"'
DIRECTIONAL = '[[lights]]\ntype = "directional"\ndirection = [0.0, -1.0, -1.0]\n'
POSITIONAL = ('[[lights]]\ntype = "point"\nposition = [1.5, 1.0, 2.0]\nattenuation = [1.0, 0.1, 0.05]\n'
              '[[lights]]\ntype = "spot"\nposition = [0.0, 1.5, 2.0]\ndirection = [0.0, -1.0, -1.2]\n'
              'attenuation = [1.0, 0.2, 0.02]\n')


def scene(lights=DIRECTIONAL, viewer="infinite", material=""):
    return parse_scene(scene_toml(_MESH, lights, material, _CAM.format(viewer=viewer)))


def strip_comments(src: str) -> str:
    return re.sub(r"//[^\n]*", "", src)


def fragment(method, sc=None, **kw) -> str:
    return strip_comments(describe(sc or scene(), Options(method, **kw)).sources()[1])


def vertex(method, sc=None, **kw) -> str:
    return strip_comments(describe(sc or scene(), Options(method, **kw)).sources()[0])


# --- the command --------------------------------------------------------------

def run_methods(cmd):
    p = subprocess.run(cmd + ["methods"], capture_output=True, text=True, env=run_env(), cwd=REPO, timeout=60)
    assert p.returncode == 0, p.stderr
    assert p.stderr == ""
    return p.stdout


def test_methods_command_lists_every_method_in_spec_order_with_equations_and_counts():
    out = run_methods(APP)
    heads = re.findall(r"^(\d+)\. ([\w-]+)", out, re.M)
    # the spec's order, then the methods only the scan-line engine runs
    assert [name for _, name in heads] == list(METHOD_ORDER) + [m.name for m in M.SCANLINE_ONLY]
    assert [int(i) for i, _ in heads] == list(range(1, 8 + len(M.SCANLINE_ONLY)))
    blocks = re.split(r"^\d+\. ", out, flags=re.M)[1:]
    for name, block in zip(METHOD_ORDER, blocks):
        m = M.get(name)
        for eq in m.equations:
            assert eq in block, (name, eq)
        o = m.ops
        assert (f"{o['adds']} adds, {o['muls']} muls, {o['divs']} divs, {o['sqrts']} sqrts") in block, name
        assert f"paper's count: {m.paper_ops or 'not given'}" in block, name
        assert f"default --vectors: {m.default_vectors}" in block, name
        assert ("(exact)" in block.splitlines()[0]) == (name in ("phong", "duff")), name
    for eq in M.VECTOR_EQUATIONS:
        assert eq in out
    # the paper gives counts for duff, hybrid and reflection (Sections 1.2, 3, 4, 4.2, 4.3)
    assert "3 adds, 1 div, 1 sqrt" in blocks[2] and "4 adds, 1 sub, 3 muls, 1 div, 1 sqrt" in blocks[2]
    assert "4 adds, 1 div" in blocks[3]
    assert "6 adds, 1 sub, 3 muls, 1 div" in blocks[4]


def test_python_dash_m_prints_the_same():
    assert run_methods([PYTHON, "-m", "pyrender_app"]) == run_methods(APP)


# --- op counting from the GLSL ---------------------------------------------------

_TYPES = ("float", "vec2", "vec3", "vec4", "int", "bool", "void", "Surface", "LightSample")
_WIDTH = {"float": 1, "int": 1, "bool": 1, "vec2": 2, "vec3": 3, "vec4": 4}
_TOKEN = re.compile(r"\s*(\d+\.\d*(?:e[-+]?\d+)?|\d+(?:e[-+]?\d+)?|\w+|[-+*/(),.\[\]])")


def parse_functions(src: str) -> dict:
    """name -> (return type, [(type, param)], body) for every top-level function."""
    out = {}
    head = re.compile(r"^\s*(?:const\s+)?(\w+)\s+(\w+)\s*\(([^)]*)\)\s*\{", re.M)
    for m in head.finditer(src):
        depth, i = 1, m.end()
        while depth:
            depth += {"{": 1, "}": -1}.get(src[i], 0)
            i += 1
        params = [tuple(p.split()[-2:]) for p in m.group(3).split(",") if p.strip()]
        out[m.group(2)] = (m.group(1), params, src[m.end():i - 1])
    return out


def parse_globals(src: str) -> dict:
    """Types of uniforms, varyings, consts, float #defines and struct members ("Surface.N")."""
    types = {}
    for m in re.finditer(r"^\s*(?:flat\s+)?(?:uniform|in|out|const|VARYING)\s+(\w+)\s+(\w+)", src, re.M):
        types[m.group(2)] = m.group(1)
    for m in re.finditer(r"^#define (\w+) [0-9.]+e[0-9+-]+$", src, re.M):   # the guard floors
        types[m.group(1)] = "float"
    for m in re.finditer(r"struct\s+(\w+)\s*\{([^}]*)\}", src):
        for t, name in re.findall(r"(\w+)\s+(\w+)\s*;", m.group(2)):
            types[f"{m.group(1)}.{name}"] = t
    return types


class OpCounter:
    """Counts adds, muls, divs, sqrts of GLSL expressions as written (methods.py's rule)."""

    FREE = {"max", "min", "clamp", "float", "abs", "pow"}    # selections, conversions, the excluded pow

    def __init__(self, src: str):
        self.functions = parse_functions(src)
        self.globals = parse_globals(src)
        self.ops = dict(adds=0, muls=0, divs=0, sqrts=0)

    # --- statements ---------------------------------------------------------
    def call(self, name, arg_values):
        """Inline a user function; arg_values: [(type, is_literal_one)]. Returns its type."""
        rtype, params, body = self.functions[name]
        scope = {p: v for (t, p), v in zip(params, arg_values)}
        for stmt in [s.strip() for s in body.split(";") if s.strip()]:
            if stmt.startswith("#"):
                continue
            if re.match(r"(if|for|while)\b", stmt):
                raise ValueError(f"{name}: control flow is not counted: {stmt!r}")
            m = re.match(r"return\s+(.*)", stmt, re.S)
            if m:
                return self.expr(m.group(1), scope)
            m = re.match(r"(\w+)\s+(\w+)\s*=\s*(.*)", stmt, re.S)
            if m and m.group(1) in _TYPES:
                scope[m.group(2)] = self.expr(m.group(3), scope)
                continue
            raise ValueError(f"{name}: cannot count {stmt!r}")
        return (rtype, False)

    # --- expressions: recursive descent, returns (type, is_literal_one) ---------
    def expr(self, text, scope):
        self.toks = [t for t in _TOKEN.findall(text)]
        self.pos, self.scope = 0, scope
        v = self._sum()
        if self.pos != len(self.toks):
            raise ValueError(f"trailing tokens in {text!r}")
        return v

    def _peek(self):
        return self.toks[self.pos] if self.pos < len(self.toks) else None

    def _take(self, expected=None):
        t = self._peek()
        if expected is not None and t != expected:
            raise ValueError(f"expected {expected!r}, got {t!r}")
        self.pos += 1
        return t

    def _width(self, a, b):
        return max(_WIDTH[a[0]], _WIDTH[b[0]]), (a[0] if _WIDTH[a[0]] >= _WIDTH[b[0]] else b[0])

    def _sum(self):
        a = self._product()
        while self._peek() in ("+", "-"):
            self._take()
            b = self._product()
            w, t = self._width(a, b)
            self.ops["adds"] += w
            a = (t, False)
        return a

    def _product(self):
        a = self._unary()
        while self._peek() in ("*", "/"):
            op = self._take()
            b = self._unary()
            w, t = self._width(a, b)
            if op == "*":
                if a[1]:                          # 1.0 * b is folded: b
                    a = b
                elif not b[1]:                    # (a * 1.0 is folded: a)
                    self.ops["muls"] += w
                    a = (t, False)
            else:
                self.ops["divs"] += w
                a = (t, False)
        return a

    def _unary(self):
        if self._peek() == "-":                   # a negation is a sign flip: free
            self._take()
        return self._postfix()

    def _postfix(self):
        v = self._primary()
        while self._peek() == ".":
            self._take()
            member = self._take()
            v = (self.globals.get(f"{v[0]}.{member}", "float" if len(member) == 1 and member in "xyzw" else None), False)
            if v[0] is None:
                raise ValueError(f"unknown member {member}")
        return v

    def _args(self):
        self._take("(")
        args = []
        if self._peek() != ")":
            while True:
                args.append(self._sum())
                if self._peek() == ",":
                    self._take()
                    continue
                break
        self._take(")")
        return args

    def _primary(self):
        t = self._take()
        if t == "(":
            v = self._sum()
            self._take(")")
            return v
        if re.match(r"\d", t):
            return ("float", float(t) == 1.0)
        if self._peek() == "(":
            args = self._args()
            toks, pos, scope = self.toks, self.pos, self.scope
            if t == "dot":
                self.ops["muls"] += _WIDTH[args[0][0]]
                self.ops["adds"] += _WIDTH[args[0][0]] - 1
                v = ("float", False)
            elif t in ("inversesqrt", "sqrt"):
                self.ops["sqrts"] += 1
                self.ops["divs"] += t == "inversesqrt"
                v = (args[0][0], False)
            elif t in ("normalize", "length"):
                raise ValueError(f"{t}() is not counted by this rule; use safe_normalize/safe_rsqrt")
            elif t in self.FREE:
                v = ("float", False) if t == "float" else (args[0][0], False)
            elif t in _WIDTH or t in ("Surface", "LightSample"):
                v = (t, False)
            elif t in self.functions:
                v = self.call(t, args)
            else:
                raise ValueError(f"unknown function {t}")
            self.toks, self.pos, self.scope = toks, pos, scope
            return v
        if t in self.scope:
            return self.scope[t]
        if t in self.globals:
            return (self.globals[t], False)
        raise ValueError(f"unknown identifier {t}")


def count_fragment_ops(method) -> dict:
    """Per-fragment arithmetic of the bases N'.L and R.V: one directional light,
    infinite viewer, phong highlight (methods.py's rule)."""
    src = fragment(method)
    c = OpCounter(src)
    if "surface_at_fragment" not in c.functions:      # gouraud: the colour comes interpolated
        return c.ops
    surf = c.call("surface_at_fragment", [])
    vec3 = ("vec3", False)
    c.call("surface_diffuse", [surf, vec3])
    c.call("surface_highlight", [surf, vec3, vec3, ("float", False)])
    return c.ops


def test_op_counter_on_known_snippets():
    src = """
uniform vec3 u;
float guard(float x, float lo) { return max(x, lo); }
float inv(float x) { return 1.0 / guard(x, 1e-30); }
float rs(float x) { return inversesqrt(guard(x, 1e-30)); }
float f(vec3 a, vec3 b, float s) {
    vec3 r = 2.0 * a * dot(a, b) - b;
    return dot(r, u) * s * inv(dot(a, a)) + rs(s);
}
"""
    c = OpCounter(src)
    c.call("f", [("vec3", False), ("vec3", False), ("float", False)])
    # 2.0*a: 3m; *dot: 3m + dot 3m2a; -b: 3a; dot(r,u): 3m2a; *s: 1m; inv: 1d + dot 3m2a; *: 1m; rs: 1s1d; +: 1a
    assert c.ops == dict(adds=2 + 3 + 2 + 2 + 1, muls=3 + 3 + 3 + 3 + 1 + 3 + 1, divs=2, sqrts=1)
    c = OpCounter(src)
    c.call("f", [("vec3", False), ("vec3", False), ("float", True)])   # s = 1.0: its multiply folds
    assert c.ops["muls"] == 16


@pytest.mark.parametrize("method", METHOD_ORDER)
def test_op_counts_match_the_glsl_as_written(method):
    assert count_fragment_ops(method) == M.get(method).ops


def test_op_counts_say_what_the_paper_says_about_square_roots():
    """No square root per fragment for hybrid, reflection (the paper's point), newton,
    unnormalized, gouraud; exactly one, shared, for phong and duff."""
    for name in METHOD_ORDER:
        assert M.get(name).ops["sqrts"] == (1 if name in ("phong", "duff") else 0), name
    # duff shares its 1/sqrt: no more divisions than phong
    assert M.get("duff").ops["divs"] == M.get("phong").ops["divs"] == 1


# --- equations as named GLSL functions ----------------------------------------------

def glsl_equation_functions() -> dict:
    """'eqNN_name' -> the comment block right above its definition, over every file in glsl/."""
    found = {}
    for path in sorted(glsl_dir().rglob("*.glsl")) + sorted(glsl_dir().glob("*.vert")) + sorted(glsl_dir().glob("*.frag")):
        lines = path.read_text().splitlines()
        for i, line in enumerate(lines):
            m = re.match(rf"\s*(?:{'|'.join(_TYPES)})\s+(eq\d\d_\w+)\s*\(", line)
            if not m:
                continue
            j, comment = i - 1, []
            while j >= 0 and lines[j].lstrip().startswith("//"):
                comment.insert(0, lines[j])
                j -= 1
            found[m.group(1)] = "\n".join(comment)
    return found


def cites(comment: str, n: int) -> bool:
    return re.search(rf"Eq\. ?{n}(?!\d)", comment) is not None


EQ_NUMBER = re.compile(r"Eq\. (\d+)")


def test_every_glsl_equation_function_cites_its_number():
    funcs = glsl_equation_functions()
    assert len(funcs) >= 13
    for name, comment in funcs.items():
        assert cites(comment, int(name[2:4])), f"{name}: comment does not cite Eq. {int(name[2:4])}"


def test_each_equation_of_each_method_is_a_named_glsl_function():
    """The equation each `equations` entry starts with is a GLSL function eqNN_...;
    any other Eq. it mentions is cited in such a function's comment."""
    funcs = glsl_equation_functions()
    entries = [e for m in M.METHODS for e in m.equations] + list(M.VECTOR_EQUATIONS)
    numbers = set()
    for entry in entries:
        nums = [int(n) for n in EQ_NUMBER.findall(entry)]
        if not entry.startswith("Eq."):
            continue
        first = nums[0]
        named = [f for f in funcs if f.startswith(f"eq{first:02d}_")]
        assert named, f"no GLSL function eq{first:02d}_* for {entry!r}"
        assert any(cites(funcs[f], first) for f in named), entry
        for n in nums[1:]:
            assert any(cites(c, n) for c in funcs.values()), f"Eq. {n} of {entry!r} is cited nowhere"
        numbers.update(nums)
    # the brief's list of the paper's equations the methods use
    assert {1, 2, 5, 9, 10, 17, 27, 28, 29, 34, 35, 36, 37, 38} <= numbers


# --- what each method's program computes -----------------------------------------------

def reachable(src: str, root: str = "main") -> dict:
    """The functions main() can reach: name -> body."""
    funcs = parse_functions(src)
    seen, todo = {}, [root]
    while todo:
        f = todo.pop()
        if f in seen or f not in funcs:
            continue
        seen[f] = funcs[f][2]
        todo += [c for c in re.findall(r"\b(\w+)\s*\(", seen[f]) if c in funcs]
    return seen


def _calls(body: str, name: str):
    """The argument text of every call name(...) in body."""
    for m in re.finditer(rf"\b{name}\s*\(", body):
        depth, i = 1, m.end()
        while depth:
            depth += {"(": 1, ")": -1}.get(body[i], 0)
            i += 1
        yield body[m.end():i - 1]


SQRT_FAMILY = ("inversesqrt", "sqrt", "normalize", "length", "safe_rsqrt", "safe_normalize",
               "eq02_normalize", "dist_rsqrt")
GUARD_WRAPPERS = ("safe_rsqrt", "safe_normalize", "dist_rsqrt")
N_OR_H = re.compile(r"\b(v_N|v_H|N|H|Nu|NN|s\.N|s\.H|s\.Nu)\b")


def normalizations(src: str) -> list:
    """Every reachable square-root call outside the guard wrappers: (function, callee, argument)."""
    out = []
    for fname, body in reachable(src).items():
        if fname in GUARD_WRAPPERS:
            continue
        for callee in SQRT_FAMILY:
            out += [(fname, callee, arg) for arg in _calls(body, callee)]
    return out


def test_each_method_program_calls_its_equation_functions():
    pos = scene(POSITIONAL, "local")
    for m in M.METHODS:
        code = {f for f in reachable(fragment(m.name))} | {f for f in reachable(vertex(m.name))}
        for entry in m.equations:
            if entry.startswith("Eq."):
                n = int(EQ_NUMBER.match(entry).group(1))
                assert any(f.startswith(f"eq{n:02d}_") for f in code), f"{m.name} never calls Eq. {n}"
    # --vectors: exact calls Eq. 35, reflect Eq. 36-38, in the fragment stage
    exact = reachable(fragment("phong", pos, vectors="exact"))
    wrap = reachable(fragment("phong", pos, vectors="reflect"))
    assert "eq35_light_vector" in exact and not any(f in exact for f in ("eq36_wrap_light", "eq37_spot_base"))
    assert {"eq36_wrap_light", "eq37_spot_base", "eq38_wrap_view"} <= set(wrap)


@pytest.mark.parametrize("method", ["hybrid", "reflection"])
@pytest.mark.parametrize("lights,viewer", [(DIRECTIONAL, "infinite"), (DIRECTIONAL, "local"), (POSITIONAL, "local")])
@pytest.mark.parametrize("vectors", [None, "exact", "reflect", "reflect-literal"])
@pytest.mark.parametrize("highlight", ["phong", "blinn"])
def test_hybrid_and_reflection_never_normalize_N_or_H(method, lights, viewer, vectors, highlight):
    src = fragment(method, scene(lights, viewer), vectors=vectors, highlight=highlight)
    bad = [c for c in normalizations(src) if N_OR_H.search(c[2])]
    assert bad == [], bad
    if highlight == "blinn":     # Blinn's H_b = normalize(L + V) is the one square root
        assert {a for _, c, a in normalizations(src) if c == "safe_normalize"} >= {"L + V"}
    elif vectors in (None, "reflect", "reflect-literal") and (method == "reflection" or vectors):
        # with wrapped L and V nothing per fragment takes a square root at all
        assert normalizations(src) == []


def test_the_normalization_check_sees_phongs_square_root():
    """Control: phong does normalize N (Eq. 2), and the check above would see it."""
    found = normalizations(fragment("phong"))
    assert sorted((f, c) for f, c, a in found if N_OR_H.search(a)) == [
        ("eq02_normalize", "safe_rsqrt"), ("surface_at_fragment", "eq02_normalize")]
    duff = normalizations(fragment("duff"))          # duff: its one shared 1/sqrt(N.N)
    assert len(duff) == 1 and duff[0][1] == "safe_rsqrt" and "v_N" in duff[0][2]


@pytest.mark.parametrize("method", ["newton", "unnormalized", "gouraud"])
def test_no_square_root_per_fragment(method):
    assert normalizations(fragment(method)) == []
    assert normalizations(fragment(method, scene(POSITIONAL, "local"), vectors="reflect")) == []


def test_hybrid_fragment_has_no_diffuse_and_reflection_no_N():
    hybrid = fragment("hybrid")
    assert not re.search(r"\bu_kd\b", hybrid)                   # diffuse comes interpolated (v_color)
    assert "#define VARYING in" in hybrid
    assert re.search(r"\bVARYING vec3 v_color\b", hybrid) and re.search(r"\bVARYING vec3 v_N\b", hybrid)
    refl = fragment("reflection")
    assert not re.search(r"\bv_N\b", refl)                      # only H = n + N (Eq. 28) arrives
    assert re.search(r"\bVARYING vec3 v_H\b", refl) and re.search(r"\bflat VARYING vec3 v_n\b", refl)
    assert "eq28_halfway" in reachable(vertex("reflection"))
