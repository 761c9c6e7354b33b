"""The README's Python example runs as written, and the command line documents every option:
a help line for each in `--help`, the README's and docs/cli.md's synopsis and docs/cli.md's
option tables as benchmarks/cli_docs.py generates them from the parser."""

from __future__ import annotations

import argparse
import re

from helpers import REPO

import pytest

from pyrender_app.cli import build_parser

README = (REPO / "README.md").read_text()
CLI_DOC = (REPO / "docs" / "cli.md").read_text()


@pytest.fixture(scope="module")
def cli_docs():
    import sys
    sys.path.insert(0, str(REPO / "benchmarks"))
    import cli_docs
    return cli_docs


def _subparsers() -> dict:
    p = build_parser()
    sub = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction))
    return {"": p, **sub.choices}


def test_the_readme_python_example_runs(capsys):
    code = re.search(r"\n## Python\n.*?```python\n(.*?)```", README, re.S).group(1)
    exec(compile(code, "README.md (## Python)", "exec"), {"__name__": "readme"})
    out = capsys.readouterr().out.splitlines()
    covered = int(re.match(r"covered pixels: (\d+) ", out[0]).group(1))
    assert covered > 1000                            # the framed pyramid fills a good part of 160x120
    assert 0.0 < float(out[1]) < 0.05                # reflection's mean FLIP: small, not zero
    assert out[2] == "Material: [material].ks: -1 is out of range [0, 1e+06]"   # the comment's line


def test_every_option_of_every_command_has_a_help_line():
    for name, parser in _subparsers().items():
        for action in parser._actions:
            assert action.help and action.help.strip(), f"{name or 'pyrender-app'}: {action.dest}"
            assert action.help != argparse.SUPPRESS, f"{name}: {action.dest}"


def test_the_readme_synopsis_lists_every_option_of_every_command():
    block = README.split("## Command line\n", 1)[1].split("```\n", 2)[1]
    listed, command = {}, None
    for line in block.splitlines():
        m = re.match(r"pyrender-app (\w+|--)", line)
        if m:
            command = "" if m.group(1) == "--" else m.group(1)   # "": the program's own options
            listed.setdefault(command, set())
        listed[command] |= set(re.findall(r"--[a-z][a-z-]*", line))
    commands = _subparsers()
    assert set(listed) == set(commands)
    for name, parser in commands.items():
        options = {o for a in parser._actions for o in a.option_strings if o.startswith("--") and o != "--help"}
        assert listed[name] == options, f"{name}: missing {options - listed[name]}, extra {listed[name] - options}"


def test_the_readme_method_table_is_measured_at_the_size_make_demo_renders():
    # the compare page `make demo` writes shows the numbers of the README's method table
    w, h = re.search(r"DEMO_SIZE := --width (\d+) --height (\d+)", (REPO / "Makefile").read_text()).groups()
    table = README.split("The demo scene (`assets/demo.toml`", 1)[1].split("| method |", 1)[0]
    assert f"at {w}x{h}" in " ".join(table.split())
    script = (REPO / "benchmarks" / "method_pictures.py").read_text()
    assert f'"--width", type=int, default={w})' in script and f'"--height", type=int, default={h})' in script


REGENERATE = "run: .venv/bin/python benchmarks/cli_docs.py --write README.md --write docs/cli.md"


def test_the_synopses_and_option_tables_are_the_parsers(cli_docs):
    synopsis = cli_docs.synopsis()
    for name, text in (("README.md", README), ("docs/cli.md", CLI_DOC)):
        assert cli_docs.between(text, cli_docs.SYNOPSIS_BEGIN, cli_docs.SYNOPSIS_END) == synopsis, \
            f"{name}'s synopsis is not the parser's: {REGENERATE}"
    assert cli_docs.between(CLI_DOC, cli_docs.OPTIONS_BEGIN, cli_docs.OPTIONS_END) == cli_docs.options(), \
        f"docs/cli.md's option tables are not the parser's: {REGENERATE}"


def test_an_option_added_to_the_parser_changes_both_documents(cli_docs):
    # what the test above compares moves with a new option, its choices and its default
    p = build_parser()
    before = cli_docs.synopsis(p), cli_docs.options(p)
    cli_docs.commands(p)["render"].add_argument("--tonemap", choices=("none", "aces"), default="aces",
                                                help="a new option")
    after = cli_docs.synopsis(p), cli_docs.options(p)
    assert "[--tonemap none|aces]" in after[0] and "[--tonemap" not in before[0]
    assert "| `--tonemap` | `none` `aces` | `aces` | a new option |" in after[1]


def test_docs_cli_names_no_option_the_parser_lacks():
    options = {o for p in _subparsers().values() for a in p._actions for o in a.option_strings}
    named = set(re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", CLI_DOC))
    assert named and named <= options, named - options
