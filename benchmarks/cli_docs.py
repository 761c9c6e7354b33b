"""The README's command-line synopsis and docs/cli.md's synopsis and option tables, from the
parser (pyrender_app/cli.py build_parser), so that no option is documented that the parser
lacks and none the parser has is left out (tests/test_readme_api.py holds the files equal to
this output).

    python benchmarks/cli_docs.py                                 # print the synopsis and tables
    python benchmarks/cli_docs.py --write README.md --write docs/cli.md

--write replaces what lies between a file's marker lines: the synopsis between SYNOPSIS_BEGIN
and SYNOPSIS_END, the option tables between OPTIONS_BEGIN and OPTIONS_END (a file may hold
either or both).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from pyrender_app.cli import PROG, build_parser  # noqa: E402

SYNOPSIS_BEGIN = "<!-- synopsis: benchmarks/cli_docs.py -->"
SYNOPSIS_END = "<!-- end of synopsis -->"
OPTIONS_BEGIN = "<!-- options: benchmarks/cli_docs.py -->"
OPTIONS_END = "<!-- end of options -->"
WIDTH = 110                 # the synopsis's lines, as the hand-written one was


def commands(parser: argparse.ArgumentParser) -> dict:
    """{"": the program's own parser, command: its parser} in the parser's order."""
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return {"": parser, **sub.choices}


def _documented(parser) -> list:
    """The actions a user gives: every one but --help and the subcommand slot."""
    return [a for a in parser._actions
            if not isinstance(a, (argparse._HelpAction, argparse._SubParsersAction))]


def _value(a) -> str:
    """What follows an option: its metavar, else its choices a|b, else its dest in capitals."""
    if a.metavar is not None:
        return a.metavar
    if a.choices is not None:
        return "|".join(map(str, a.choices))
    return a.dest.upper()


def _token(a) -> str:
    if not a.option_strings:                                     # a positional
        return _value(a)
    name = max(a.option_strings, key=len)
    text = name if a.nargs == 0 else f"{name} {_value(a)}"
    return text if a.required else f"[{text}]"


def synopsis(parser: argparse.ArgumentParser | None = None) -> str:
    """One entry a command: its positionals and options in the parser's order, wrapped under it."""
    found = commands(parser or build_parser())
    pad = max(map(len, found)) + 1
    lines = []
    for name, p in found.items():
        if not name:
            continue
        head = f"{PROG} {name:<{pad}}"
        line = head
        for token in (_token(a) for a in _documented(p)):      # a token is never split
            if len(line) + 1 + len(token) > WIDTH and line.strip() != head.strip():
                lines.append(line)
                line = " " * len(head)
            line += ("" if line.endswith(" ") else " ") + token
        lines.append(line.rstrip())
    lines += [f"{PROG} {_token(a).strip('[]')}" for a in _documented(found[""])]
    return "```\n" + "\n".join(lines) + "\n```"


def _default(a) -> str:
    if a.required:
        return "required"
    if a.nargs == 0:
        return "off" if a.default is False else "-"
    return "-" if a.default is None else f"`{a.default}`"


def _cell(text) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def options(parser: argparse.ArgumentParser | None = None) -> str:
    """A table a command: every option and positional, its values, default and help line."""
    out = []
    for name, p in commands(parser or build_parser()).items():
        actions = _documented(p)
        if not actions:
            continue
        out += [f"**`{PROG}{' ' + name if name else ''}`**", "",
                "| argument | values | default | what |", "|---|---|---|---|"]
        for a in actions:
            arg = ", ".join(a.option_strings) or _value(a)
            values = "" if a.nargs == 0 or not a.option_strings else \
                ("`" + "` `".join(map(str, a.choices)) + "`" if a.choices is not None else f"`{_value(a)}`")
            default = "-" if isinstance(a, argparse._VersionAction) else _default(a)
            out.append(f"| `{arg}` | {_cell(values)} | {default} | {_cell(a.help)} |")
        out.append("")
    return "\n".join(out).rstrip("\n")


def between(text: str, begin: str, end: str) -> str:
    """What lies between a file's marker lines (without the newlines next to them)."""
    if begin not in text or end not in text:
        raise SystemExit(f"the file has no {begin} ... {end} lines")
    return text.split(begin + "\n", 1)[1].split("\n" + end, 1)[0]


def replaced(text: str, begin: str, end: str, body: str) -> str:
    head, rest = text.split(begin + "\n", 1)
    return head + begin + "\n" + body + "\n" + end + rest.split("\n" + end, 1)[1]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--write", action="append", default=[], help="a file to update between its markers")
    args = ap.parse_args(argv)
    parts = ((SYNOPSIS_BEGIN, SYNOPSIS_END, synopsis()), (OPTIONS_BEGIN, OPTIONS_END, options()))
    if not args.write:
        print(parts[0][2] + "\n\n" + parts[1][2])
    for name in args.write:
        path = Path(name)
        text = path.read_text()
        found = [(b, e, body) for b, e, body in parts if b in text]
        if not found:
            raise SystemExit(f"{name}: none of the marker lines {SYNOPSIS_BEGIN!r}, {OPTIONS_BEGIN!r}")
        for b, e, body in found:
            text = replaced(text, b, e, body)
        path.write_text(text)
        print(f"wrote {name}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
