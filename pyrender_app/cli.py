"""`pyrender-app` (and `python -m pyrender_app`): parses the command line and
dispatches to pyrender_app/commands/ (docs/scene-format.md: outputs).

Exit status: 0 ok, 1 a check failed (stress found NaN/Inf), 2 bad input,
3 no usable OpenGL. Bad input is one line on stderr, never a traceback, and
no output file is created or truncated.
"""

from __future__ import annotations

import argparse
import sys

from .shading import methods as M
from .errors import InputError, NoOpenGLError
from .analysis.advise import METRICS as ADVISE_METRICS
from .constants import BENCH_REPEATS, MAX_COUNT, MAX_REPEATS, MAX_SIZE
from .shading.options import DEFAULT_ENGINE, DEFAULT_PRECISION, PRECISIONS
from .pipes import quiet_when_closed

PROG = "pyrender-app"


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, status 2 (argparse prints usage otherwise)
        # main() prints "pyrender-app: error: "; name only the subcommand, if any
        raise InputError(self.prog.removeprefix(PROG).strip() or "command line", message)

    def parse_args(self, args=None, namespace=None):
        ns, extra = self.parse_known_args(args, namespace)
        if extra:
            cmd = getattr(ns, "command", None) or ""
            raise InputError(cmd or "command line", f"unrecognized arguments: {' '.join(extra)} "
                                                     f"(see {PROG} {cmd} --help)".replace("  ", " "))
        return ns


def _size(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if not 1 <= v <= MAX_SIZE:
        raise argparse.ArgumentTypeError(f"{v} is out of range [1, {MAX_SIZE}]")
    return v


def _positive(text: str, most: int = MAX_COUNT) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {v}")
    if v > most:
        raise argparse.ArgumentTypeError(f"at most {most}, got {v}")
    return v


def _budget(text: str) -> float:
    import math
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(v) or v < 0:
        raise argparse.ArgumentTypeError(f"expected a finite number >= 0, got {text!r}")
    return v


def _repeats(text: str) -> int:
    return _positive(text, MAX_REPEATS)


def _color(text: str) -> tuple:
    try:
        c = tuple(float(x) for x in text.split(","))
    except ValueError:
        c = ()
    if len(c) != 3 or not all(0.0 <= x <= 1.0 for x in c):
        raise argparse.ArgumentTypeError(f"expected R,G,B: 3 numbers in [0, 1], got {text!r}")
    return c


SCENE_HELP = "scene file (TOML; docs/scene-format.md), or a mesh file (OBJ, PLY, GLB, ...) in a default scene"
VECTORS_HELP = ("light/view vectors: exact (default; reflection: reflect), reflect "
                "(Eq. 36-38, scaled per triangle) or reflect-literal (the paper's unscaled F - P)")
HIGHLIGHT_HELP = "phong: (R.V)^n (default); blinn: (N'.H_b)^n"
WIDTH_HELP = "image width in pixels, overriding [camera] width"
HEIGHT_HELP = "image height in pixels, overriding [camera] height"


def _engine_options(p):
    p.add_argument("--engine", choices=M.ENGINES, default=DEFAULT_ENGINE,
                   help=f"gl: the GLSL renderer (default); {M.SCANLINE}: the paper's CPU scan-line "
                        "inner loops (numba), attributes linear in screen space")
    p.add_argument("--precision", choices=PRECISIONS, default=DEFAULT_PRECISION,
                   help=f"the scan-line engine's recurrence state: float32 (default) or float64; "
                        f"only with --engine {M.SCANLINE} (GL shades in float32)")


def _shading_options(p, method_default=M.REFERENCE, scanline_only=True):
    """scanline_only=False: the methods both engines run (the viewer's keys 1-7)."""
    also = (f"; with --engine {M.SCANLINE} also {', '.join(m.name for m in M.SCANLINE_ONLY)}"
            if scanline_only else ", on either engine")
    p.add_argument("--method", default=method_default, choices=M.ALL_NAMES if scanline_only else M.NAMES,
                   metavar="M", help=f"one of {', '.join(M.NAMES)}{also} (default {method_default})")
    p.add_argument("--vectors", choices=M.VECTOR_MODES, default=None, help=VECTORS_HELP)
    p.add_argument("--highlight", choices=M.HIGHLIGHTS, default=M.DEFAULT_HIGHLIGHT, help=HIGHLIGHT_HELP)


def _many_methods_options(p):
    """What compare and bench share: the scene, the methods and how they shade."""
    p.add_argument("scene", metavar="SCENE", help=SCENE_HELP)
    p.add_argument("--methods", metavar="a,b,...", help="comma-separated method names (default: all the engine runs; "
                                     "see `pyrender-app methods`)")
    p.add_argument("--vectors", choices=M.VECTOR_MODES, default=None, help=VECTORS_HELP)
    p.add_argument("--highlight", choices=M.HIGHLIGHTS, default=M.DEFAULT_HIGHLIGHT, help=HIGHLIGHT_HELP)
    p.add_argument("--width", metavar="W", type=_size, help=WIDTH_HELP)
    p.add_argument("--height", metavar="H", type=_size, help=HEIGHT_HELP)
    p.add_argument("--out", metavar="DIR", required=True, help="output folder (created if missing)")
    _engine_options(p)


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog=PROG, description="Shading without normalization (Hast, Barrera, Bengtsson 2001), "
                                       "rendered headless and measured against float64.")
    p.add_argument("--version", action="version", version=f"{PROG} {_version()}",
                   help="print the version (the package's) and exit")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="COMMAND",
                           help="one of the commands below; `pyrender-app COMMAND --help` lists its options")

    r = sub.add_parser("render", help="render one method to PNG and/or raw float32")
    r.add_argument("scene", metavar="SCENE", help=SCENE_HELP)
    _shading_options(r)
    _engine_options(r)
    r.add_argument("--width", metavar="W", type=_size, help=WIDTH_HELP)
    r.add_argument("--height", metavar="H", type=_size, help=HEIGHT_HELP)
    r.add_argument("--output", metavar="FILE.png", help="PNG file (default: SCENE-METHOD.png here, unless --raw is given)")
    r.add_argument("--raw", metavar="FILE.npy", help="float32 .npy, shape (height, width, 4)")
    r.add_argument("--depth", metavar="FILE.npy", help="float32 .npy, shape (height, width): eye-space distance along the "
                                   "view axis, inf where uncovered")
    r.add_argument("--linear", action="store_true",
                   help="store the PNG's RGB linear, as the raw values clamped (default: sRGB-encoded, "
                        "as image viewers expect)")
    r.add_argument("--srgb", action="store_true", help="the default, kept for older scripts")
    r.add_argument("--ids", metavar="FILE.npy", help="int32 .npy, shape (height, width): the index of the object seen at each "
                                 "pixel in the scene's objects, -1 where uncovered")
    r.add_argument("--background", type=_color, metavar="R,G,B",
                   help="fill uncovered pixels with this linear colour, each in [0, 1], and make the PNG "
                        "opaque (default: transparent)")

    c = sub.add_parser("compare", help="every method against float64 phong: report.json, pictures, index.html")
    _many_methods_options(c)

    b = sub.add_parser("bench", help="time each method side by side: bench.json and an error-vs-time plot")
    _many_methods_options(b)
    b.add_argument("--repeats", metavar="N", type=_repeats, default=BENCH_REPEATS,
                   help=f"timed rounds (default {BENCH_REPEATS}, at most {MAX_REPEATS})")
    b.add_argument("--frames", metavar="N", type=_positive, default=None,
                   help="draws per timed sample (default: enough for ~100 ms)")
    b.add_argument("--no-specialization", action="store_true",
                   help="skip the specialized-vs-uber program measurement")
    b.add_argument("--layers", metavar="N", type=_positive, default=None,
                   help="times the mesh is drawn per frame (depth test <=, so every layer is shaded; "
                        "default: 1, or enough for ~1 ms where a frame is faster, as on a GPU)")

    a = sub.add_parser("advise", help="the fastest method within an error budget on this scene and machine: "
                                      "advise.json and advise.png")
    a.add_argument("scene", metavar="SCENE", help=SCENE_HELP)
    a.add_argument("--max-error", type=_budget, required=True, metavar="E",
                   help="the largest error allowed, in the metric's units (>= 0)")
    a.add_argument("--metric", choices=ADVISE_METRICS, default=ADVISE_METRICS[0],
                   help="the error bounded, as compare reports it against float64 phong (default max_abs_error)")
    a.add_argument("--vectors", choices=M.VECTOR_MODES, default=None, help=VECTORS_HELP)
    a.add_argument("--highlight", choices=M.HIGHLIGHTS, default=M.DEFAULT_HIGHLIGHT, help=HIGHLIGHT_HELP)
    a.add_argument("--width", metavar="W", type=_size, help=WIDTH_HELP)
    a.add_argument("--height", metavar="H", type=_size, help=HEIGHT_HELP)
    a.add_argument("--out", metavar="DIR", required=True, help="output folder (created if missing): advise.json and advise.png")
    a.add_argument("--repeats", metavar="N", type=_repeats, default=BENCH_REPEATS,
                   help=f"timed rounds, as bench's (default {BENCH_REPEATS}, at most {MAX_REPEATS})")
    a.add_argument("--frames", metavar="N", type=_positive, default=None,
                   help="frames per timed sample (default: bench's, enough for ~100 ms on GL)")
    _engine_options(a)

    s = sub.add_parser("stress", help="every hard case x every method: NaN/Inf and error table")
    s.add_argument("--out", metavar="DIR", required=True, help="output folder (created if missing): stress.json and its page")
    s.add_argument("--methods", metavar="a,b,...", help="comma-separated method names (default: all)")

    v = sub.add_parser("view", help="interactive window (keys: h)")
    v.add_argument("scene", metavar="SCENE", help=SCENE_HELP)
    _shading_options(v, scanline_only=False)
    _engine_options(v)
    v.add_argument("--width", metavar="W", type=_size, help="window width in pixels (default: the scene camera's)")
    v.add_argument("--height", metavar="H", type=_size, help="window height in pixels (default: the scene camera's)")
    v.add_argument("--frames", metavar="N", type=_positive, help="draw N frames, then exit")
    v.add_argument("--screenshot", metavar="FILE.png", help="with --frames: save what the window shows (PNG)")
    v.add_argument("--keys", metavar="KEYS", help="mode keys to press before the first frame, e.g. 5ds "
                                  "(method 5, difference heat map, split): for scripted captures")

    sub.add_parser("methods", help="list the methods with their equations and operation counts")

    ba = sub.add_parser("batch", help="many renders from a jobs file (JSON Lines) on worker processes or a "
                                      "dask cluster: DIR/NAME.png|.depth.npy|.ids.npy and DIR/manifest.jsonl")
    ba.add_argument("jobs", metavar="JOBS.jsonl",
                    help="one job a line: {\"name\", \"scene\", \"method\", \"camera\", \"width\", \"height\", "
                         "\"outputs\", ...} (docs/batch.md); scene paths relative to this file")
    ba.add_argument("--out", metavar="DIR", required=True, help="output folder (created if missing); a rerun skips the jobs "
                                                 "its manifest.jsonl says are done")
    ba.add_argument("--workers", metavar="N", type=_positive, default=None,
                    help="worker processes, each with one renderer (default: the CPUs)")
    ba.add_argument("--executor", choices=("local", "dask"), default="local",
                    help="local: a process pool here (default); dask: a dask.distributed cluster "
                         "(pip install 'pyrender-app[cluster]')")
    ba.add_argument("--address", metavar="ADDR", help="with --executor dask: an existing scheduler (tcp://HOST:PORT); "
                                      "default: a local cluster of --workers processes")

    cl = sub.add_parser("claims", help="measure the paper's claims: claims.json and claims.html")
    cl.add_argument("--out", metavar="DIR", required=True, help="output folder: claims.json and claims.html")
    cl.add_argument("--repeats", metavar="N", type=_repeats, default=31,
                    help=f"timed rounds per timing (default 31, at most {MAX_REPEATS})")
    return p


def _version() -> str:
    from . import version
    return version()


def _command(name: str):
    """The command's run(args), imported only when it runs (view needs a display, bench matplotlib)."""
    from importlib import import_module
    return import_module(f".commands.{name}", __package__).run


def main(argv=None) -> int:
    from .atomic import flush_stdout, install_signal_handlers, interrupt_status, os_error_line, silence_stdout

    install_signal_handlers()   # SIGTERM/SIGHUP clean up as Ctrl-C does
    try:
        args = build_parser().parse_args(argv)
        with quiet_when_closed():  # `| head`: the command still finishes, with its own status
            status = _command(args.command)(args)
        flush_stdout()
        return status
    except OSError as e:   # full disk, name too long, no permission: one line naming the path
        if e.filename is None:   # outputs name their files: this came from a print
            silence_stdout()
        print(f"{PROG}: error: {os_error_line(e)}", file=sys.stderr)
        return 2
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return e.exit_status
    except NoOpenGLError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return e.exit_status
    except KeyboardInterrupt as e:
        return interrupt_status(e)


if __name__ == "__main__":
    raise SystemExit(main())
