"""GLSL chunks from glsl/, joined by #include, specialized by #defines.

Like three.js's ShaderChunk: small named chunks, defines derived from the
scene, programs cached by those defines. Unlike it, the #if/#ifdef lines are
resolved here, in Python, so the source handed to the driver holds only the
code the scene calls for (and tests can read it).
"""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

from ..constants import GLSL_DEFINES

GLSL_VERSION = "#version 330 core"


def glsl_dir() -> Path:
    """glsl/ beside the package in a checkout, or the installed copy."""
    here = Path(__file__).resolve().parent
    for cand in (here.parent / "glsl", here / "glsl"):
        if (cand / "main.frag").is_file():
            return cand
    from importlib.resources import files
    return Path(str(files("pyrender_app.glsl")))


@lru_cache(maxsize=None)
def _read(name: str) -> str:
    return (glsl_dir() / name).read_text()


_DIRECTIVE = re.compile(r"^\s*#\s*(\w+)\s*(.*?)\s*$")
_TOKEN = re.compile(r"\s*(defined\s*\(\s*\w+\s*\)|defined\s+\w+|\d+|\w+|&&|\|\||==|!=|>=|<=|[()!<>])")


def _eval(expr: str, macros: dict, depth: int = 0) -> int:
    """Evaluate a #if expression: integers, macros, defined(), ! && || == != < > <= >=."""
    if depth > 16:
        raise ValueError(f"macro recursion in #if {expr}")
    out, pos = [], 0
    expr = expr.split("//")[0].strip()
    while pos < len(expr):
        m = _TOKEN.match(expr, pos)
        if not m:
            raise ValueError(f"cannot parse #if {expr!r}")
        tok, pos = m.group(1), m.end()
        if tok.startswith("defined"):
            name = re.sub(r"defined|\(|\)|\s", "", tok)
            out.append(str(int(name in macros)))
        elif tok.isdigit():
            out.append(tok)
        elif re.fullmatch(r"\w+", tok):
            v = macros.get(tok, "0")
            out.append(f"({_eval(str(v), macros, depth + 1) if v != '' else 1})")
        else:
            out.append({"&&": " and ", "||": " or ", "!": " not "}.get(tok, tok))
    return int(bool(eval("".join(out) or "0", {"__builtins__": {}}, {})))  # noqa: S307 - tokens checked above


def preprocess(name: str, defines: dict, chunks: dict | None = None) -> str:
    """Resolve #include (once per file), #if/#ifdef/#ifndef/#elif/#else/#endif.

    `#include NAME` (unquoted) includes the file chunks[NAME]: how a program
    description picks its method's chunk. The constants of GLSL_DEFINES and
    `defines` head the source as #defines. #define lines in active code are
    kept for the GLSL compiler and also recorded, so later #if lines can test them.
    """
    chunks = chunks or {}
    macros = {k: str(v) for k, v in {**GLSL_DEFINES, **defines}.items()}
    seen: set[str] = set()
    out: list[str] = []

    def emit(fname: str):
        if fname in seen:
            return
        seen.add(fname)
        stack = []  # (active, taken, parent_active)
        for lineno, line in enumerate(_read(fname).splitlines(), 1):
            m = _DIRECTIVE.match(line)
            active = all(s[0] for s in stack)
            if m:
                d, arg = m.group(1), m.group(2)
                if d in ("if", "ifdef", "ifndef"):
                    if not active:
                        stack.append((False, True))
                        continue
                    if d == "if":
                        v = _eval(arg, macros)
                    else:
                        v = (arg.split()[0] in macros) == (d == "ifdef")
                    stack.append((bool(v), bool(v)))
                    continue
                if d in ("elif", "else", "endif"):
                    if not stack:
                        raise ValueError(f"{fname}:{lineno}: #{d} without #if")
                    was_active, taken = stack.pop()
                    parent = all(s[0] for s in stack)
                    if d == "endif":
                        continue
                    if taken or not parent:
                        stack.append((False, True))
                    else:
                        v = True if d == "else" else bool(_eval(arg, macros))
                        stack.append((v, v))
                    continue
                if not active:
                    continue
                if d == "include":
                    target = arg.split("//")[0].strip()
                    if not target.startswith('"'):
                        if target not in chunks:
                            raise ValueError(f"{fname}:{lineno}: #include {target}: no chunk given")
                        target = chunks[target]
                    emit(target.strip('"'))
                    continue
                if d == "define":
                    parts = arg.split(None, 1)
                    macros[parts[0]] = parts[1].split("//")[0].strip() if len(parts) > 1 else ""
                out.append(line)
                continue
            if active:
                out.append(line)
        if stack:
            raise ValueError(f"{fname}: unterminated #if")

    emit(name)
    header = ([GLSL_VERSION] + [f"#define {k} {v}" for k, v in GLSL_DEFINES.items()]
              + [f"#define {k} {v}" for k, v in sorted(defines.items())])
    # drop blank-line runs left by removed blocks
    body = re.sub(r"\n{3,}", "\n\n", "\n".join(out))
    return "\n".join(header) + "\n" + body + "\n"


def sources(defines: dict, vertex: str = "main.vert", fragment: str = "main.frag",
            chunks: dict | None = None) -> tuple:
    return preprocess(vertex, defines, chunks), preprocess(fragment, defines, chunks)


def program_key(defines: dict, vertex: str, fragment: str, chunks: dict | None = None) -> tuple:
    """What a program's sources depend on: the cache key."""
    return (vertex, fragment, tuple(sorted(defines.items())), tuple(sorted((chunks or {}).items())))


class ProgramCache:
    """moderngl programs keyed by their sources' inputs (one cache per context).

    objects: the GLObjects that owns the programs (a Renderer's, so its release frees
    them); None: the cache owns them itself, freed by `release`."""

    def __init__(self, ctx, objects=None):
        from .objects import GLObjects

        self.ctx = ctx
        self.objects = objects if objects is not None else GLObjects(ctx)
        self._programs = {}
        self.uniforms_from = {}   # program glo -> the description whose uniforms it holds (renderer.py)

    def get(self, defines: dict, vertex: str = "main.vert", fragment: str = "main.frag",
            chunks: dict | None = None):
        key = program_key(defines, vertex, fragment, chunks)
        prog = self._programs.get(key)
        if prog is None:
            vs, fs = sources(defines, vertex, fragment, chunks)
            prog = self.objects.make("program", vertex_shader=vs, fragment_shader=fs)
            self._programs[key] = prog
        return prog

    def release(self) -> None:
        """Free every program (the owner's other objects too, when the cache owns its GLObjects)."""
        self.objects.free(*self._programs.values())
        self._programs = {}
        self.uniforms_from = {}   # a freed program's glo may name the next one

    def __len__(self):
        return len(self._programs)
