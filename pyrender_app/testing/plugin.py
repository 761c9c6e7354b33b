"""The pytest plugin (entry point pytest11, loaded wherever the package is installed): the
`golden` and `offscreen_renderer` fixtures and `--update-golden` (docs/testing.md).

pytest loads this module in every run of every project in the environment, so it
imports nothing heavy at load: numpy, GL and the comparison come with the first check.
"""

from __future__ import annotations

import os
import shlex
from pathlib import Path

import pytest

from ..constants import GOLDEN_SHIFT

GOLDEN_DIR = "golden"          # beside each test file, unless the ini option golden_dir names one
REPORT_DIR = "golden-report"   # under the rootdir: a failure's expected / actual / difference pictures
_STATE = pytest.StashKey()
_WORKER_KEY = "pyrender_app_golden"   # what an xdist worker hands the controller


class _State:
    """This process's record of the run: which test writes each golden, which were written."""

    def __init__(self):
        self.writers = {}   # golden path -> the node id of the one test that may write it
        self.written = []   # (path, "written" | "replaced")
        self.unchanged = 0
        self.clashes = []   # (path, node id, node id) seen only when xdist's workers report

    def claim(self, path: str, nodeid: str) -> str | None:
        """The other test that claimed `path`, else None (and it is now nodeid's)."""
        other = self.writers.setdefault(path, nodeid)
        return None if other == nodeid else other


def pytest_addoption(parser):
    group = parser.getgroup("golden", "golden pictures (pyrender_app.testing, docs/testing.md)")
    group.addoption("--update-golden", action="store_true", default=False,
                    help="write the golden pictures that are missing or no longer match, instead of failing")
    group.addoption("--golden-report-dir", default=None, metavar="DIR",
                    help=f"where a failed check leaves its pictures (default: {REPORT_DIR}/ under the rootdir, "
                         f"or the ini option golden_report_dir)")
    parser.addini("golden_dir", f"folder of the golden pictures, relative to the ini file (default: {GOLDEN_DIR}/ "
                                f"beside each test file)", default="")
    parser.addini("golden_report_dir", f"where a failed check leaves its pictures, relative to the ini file "
                                       f"(default: {REPORT_DIR}/ under the rootdir)", default="")


def pytest_configure(config):
    config.stash[_STATE] = _State()


def _base(config) -> Path:
    return Path(config.inipath).parent if config.inipath else Path(config.rootpath)


def _report_root(config) -> Path:
    opt = config.getoption("golden_report_dir")
    if opt:
        return Path(config.invocation_params.dir, opt)
    ini = config.getini("golden_report_dir")
    return _base(config) / ini if ini else Path(config.rootpath) / REPORT_DIR


def _name(name) -> str:
    """A golden's file name: one plain name, no folder (".png" added unless given)."""
    __tracebackhide__ = True
    from ..errors import InputError

    bad = not isinstance(name, str) or not name or name in (".", "..") or "\0" in name or \
        any(s in name for s in ("/", "\\", os.sep, os.altsep or "/"))
    if bad:
        raise InputError("golden.check", f"name: expected a file name without a folder, got {name!r}")
    return name if name.endswith(".png") else name + ".png"


class Golden:
    """The `golden` fixture: golden.check(rgba, name, max_abs=None, rmse=None, flip=None)."""

    def __init__(self, request):
        self._request = request
        self._config = request.config
        self._names = set()
        ini = self._config.getini("golden_dir")
        self.folder = _base(self._config) / ini if ini else Path(request.path).parent / GOLDEN_DIR
        rel = Path(os.path.relpath(request.path, self._config.rootpath)).with_suffix("")
        self._root = _report_root(self._config)
        self._report = self._root / rel

    def path(self, name: str) -> Path:
        """The golden file that check(rgba, name) compares with."""
        return self.folder / _name(name)

    def check(self, rgba, name: str, *, max_abs=None, rmse=None, flip=None, shift: int = GOLDEN_SHIFT,
              update: bool = True) -> None:
        """Compare `rgba` (float (H, W, 4) as render returns) with the golden picture `name`, over
        the pixels either covers, a pixel matched within `shift` pixels; no tolerance given:
        max_abs 2e-3 (docs/testing.md). Under --update-golden, a missing golden or one that no
        longer matches is written instead. update=False: a check that never writes its golden
        (another check, or another source such as a float64 reference, writes it)."""
        __tracebackhide__ = True
        from ..errors import InputError
        from . import assertion as A
        from .png16 import quantize, read_golden, to_float, write_golden

        where = "golden.check"
        file = _name(name)
        # at the golden's 16 bits, so that a render equal to the one written passes even max_abs=0
        actual = to_float(quantize(A.image(where, "rgba", rgba)))
        bounds, shift = A.tolerances(where, max_abs, rmse, flip), A.shift_pixels(where, shift)
        if not isinstance(update, bool):
            raise InputError(where, f"update: expected True or False, got {update!r}")
        path, report = self.folder / file, self._report / file[:-4]
        state, nodeid = self._config.stash[_STATE], self._request.node.nodeid
        if file in self._names:
            raise InputError(where, f"{file}: checked twice in this test: give each check its own name")
        self._names.add(file)
        if update:
            other = state.claim(str(path), nodeid)
            if other is not None:
                raise InputError(where, f"{file}: {self._shown(path)} is already the golden of {other}: two tests "
                                        f"writing one golden overwrite each other; give each its own name")
        updating = update and self._config.getoption("update_golden")
        expected = None
        if path.exists():
            try:
                expected = read_golden(path)
            except InputError as e:
                if not updating:   # (updating: it is replaced)
                    raise InputError(where, f"{self._shown(path)}: {e.what}") from None
        if updating:
            if expected is not None and expected.shape == actual.shape and \
                    not A.measure(actual, expected, bounds, shift).failed:
                state.unchanged += 1
                return
            self.folder.mkdir(parents=True, exist_ok=True)
            write_golden(path, actual)
            state.written.append((str(path), "written" if expected is None else "replaced"))
            A.remove_pictures(report, self._root)
            return
        if expected is None:
            A.write_actual(report, actual)
            how = (f"`pytest --update-golden {shlex.quote(nodeid)}` writes it from this render" if update else
                   "this check does not write it (update=False): the check or source that writes it has not run")
            raise AssertionError(f"golden picture {self._shown(path)} does not exist: {how} "
                                 f"(the render is {self._shown(report / 'actual.png')})")
        A.same_size(where, actual, expected, f"golden picture {self._shown(path)}")
        A.check(actual, expected, bounds, shift, report, label=f"{file}: ", shown=self._shown(report))
        A.remove_pictures(report, self._root)

    def _shown(self, path: Path) -> str:
        try:
            return os.path.relpath(path, self._config.invocation_params.dir)
        except ValueError:   # another drive
            return str(path)


@pytest.fixture
def golden(request) -> Golden:
    """Compare renders with golden pictures: golden.check(rgba, name, max_abs=, rmse=, flip=)."""
    return Golden(request)


@pytest.fixture(scope="session")
def offscreen_renderer():
    """One pa.OffscreenRenderer (one GL context) for the whole test run, released at its end."""
    from ..offscreen import OffscreenRenderer

    r = OffscreenRenderer()
    yield r
    r.release()


# --- the end of the run: what was written; under xdist, clashes between workers --------------

def pytest_sessionfinish(session):
    state = session.config.stash.get(_STATE, None)
    if state is None:
        return
    if hasattr(session.config, "workeroutput"):   # an xdist worker: the controller reports
        session.config.workeroutput[_WORKER_KEY] = {"writers": state.writers, "written": state.written,
                                                    "unchanged": state.unchanged}
        return
    if state.clashes:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


@pytest.hookimpl(optionalhook=True)
def pytest_testnodedown(node, error):
    """xdist: a worker's record joins this process's, and two workers' tests writing one golden clash."""
    got = getattr(node, "workeroutput", {}).get(_WORKER_KEY)
    if not got:
        return
    state = node.config.stash[_STATE]
    for path, nodeid in got["writers"].items():
        other = state.claim(path, nodeid)
        if other is not None:
            state.clashes.append((path, other, nodeid))
    state.written += [tuple(w) for w in got["written"]]
    state.unchanged += got["unchanged"]


def pytest_terminal_summary(terminalreporter, config):
    state = config.stash.get(_STATE, None)
    if state is None or hasattr(config, "workeroutput"):
        return
    tr = terminalreporter
    for path, a, b in state.clashes:
        tr.write_line(f"golden: {os.path.relpath(path, config.invocation_params.dir)} is the golden of two tests, "
                      f"{a} and {b}: they overwrite each other; give each its own name (the run fails)",
                      red=True, bold=True)
    if state.written or state.unchanged:
        tr.write_sep("-", "golden pictures")
        for path, how in sorted(state.written):
            tr.write_line(f"{how} {os.path.relpath(path, config.invocation_params.dir)}")
        tr.write_line(f"{len(state.written)} written or replaced, {state.unchanged} unchanged (within their "
                      f"tolerances)")
