"""Typed readers of one table's keys, shared by the scene file and the Python API.

A TOML table and the keyword arguments of its class (Material, Camera, the
lights, Mesh) are checked by the same reader, so both fail with the same line:
`scene.toml: [material].ks: -1 is out of range [0, 1e+06]` from the file,
`Material: [material].ks: ...` from Python. Ranges come from constants.py.
"""

from __future__ import annotations

import contextlib
import contextvars
import math

import numpy as np

from ..constants import MIN_DIRECTION_LENGTH
from ..errors import InputError

# (file, table) that a class's keyword check names: the loader sets the scene
# file and "[lights][2]"; a class built from Python names itself.
_LABEL: contextvars.ContextVar = contextvars.ContextVar("label", default=None)


@contextlib.contextmanager
def labelled(file: str, where: str):
    """Keyword checks inside this block name `file` and the table `where`."""
    token = _LABEL.set((file, where))
    try:
        yield
    finally:
        _LABEL.reset(token)


def reader_for(obj, where: str, values: dict) -> "Reader":
    """A reader over a class's keyword values, named by the loader's label or the class."""
    file, table = _LABEL.get() or (type(obj).__name__, where)
    return Reader(file, {k: plain(v) for k, v in values.items()}, table)


def plain(v):
    """Python values as TOML gives them: tuples and arrays to lists, numpy scalars to Python's."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, tuple):
        return [plain(x) for x in v]
    return v


def show_object(v) -> str:
    """A value for a message: a foreign object by its type (its repr may run to pages), else show()."""
    if type(v).__module__.split(".")[0] not in ("builtins", "numpy", __name__.split(".")[0]):
        return f"a {type(v).__module__.split('.')[0]}.{type(v).__name__}"
    return show(v)


# --- typed readers: each names the key on failure ---------------------------

class Reader:
    def __init__(self, file: str, table: dict, where: str):
        self.file, self.table, self.where = file, table, where
        self.used: set[str] = set()

    def fail(self, key: str, what: str):
        raise InputError(self.file, f"{self.where}.{key}: {what}" if key else f"{self.where}: {what}")

    def has(self, key: str) -> bool:
        return key in self.table

    def raw(self, key, default=None):
        self.used.add(key)
        return self.table.get(key, default)

    def number(self, key, default, lo=-math.inf, hi=math.inf, lo_open=False, hi_open=False):
        v = self.raw(key, default)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            self.fail(key, f"expected a number, got {show(v)}")
        f = as_float(v)
        if isinstance(v, int) and not math.isfinite(f):
            self.fail(key, f"{show(v)} is out of range")
        v = f
        if not math.isfinite(v):
            self.fail(key, f"must be finite, got {v}")
        if v < lo or v > hi or (lo_open and v == lo) or (hi_open and v == hi):
            self.fail(key, f"{v:g} is out of range {show_range(lo, hi, lo_open, hi_open)}")
        return v

    def integer(self, key, default, lo, hi):
        v = self.raw(key, default)
        if isinstance(v, bool) or not isinstance(v, int):
            self.fail(key, f"expected an integer, got {show(v)}")
        if v < lo or v > hi:
            self.fail(key, f"{v} is out of range [{lo}, {hi}]")
        return v

    def vector(self, key, default, n=3, lo=-math.inf, nonzero=False, hi=math.inf, bound=math.inf):
        """n numbers, each >= lo and <= hi, |each| <= bound (bound: a coordinate)."""
        v = self.raw(key, default)
        if (not isinstance(v, list) or len(v) != n
                or any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in v)):
            self.fail(key, f"expected {n} numbers, got {show(v)}")
        if any(isinstance(x, int) and not math.isfinite(as_float(x)) for x in v):
            self.fail(key, f"{show(v)} is out of range")
        v = tuple(as_float(x) for x in v)
        if not all(math.isfinite(x) for x in v):
            self.fail(key, f"must be finite, got {show(list(v))}")
        if any(x < lo for x in v):
            self.fail(key, f"every component must be >= {lo:g}, got {show(list(v))}")
        if any(x > hi for x in v):
            self.fail(key, f"every component must be <= {hi:g}, got {show(list(v))}")
        if any(abs(x) > bound for x in v):
            self.fail(key, f"{show(list(v))} is out of range: coordinates must lie within "
                           f"[-{bound:g}, {bound:g}] (float32 precision)")
        # the norm of a vector this short underflows in float64: it has no direction
        if nonzero and not float(np.linalg.norm(v)) >= MIN_DIRECTION_LENGTH:
            self.fail(key, "must not be the zero vector" if not any(v) else
                      f"{show(list(v))} is too short to have a direction (length < {MIN_DIRECTION_LENGTH:g})")
        return v

    def matrix(self, key, n=4, bound=math.inf):
        """n x n numbers as n rows (the TOML array of arrays, a nested list or numpy array),
        each finite and |each| <= bound: a tuple of row tuples."""
        v = self.raw(key)
        if (not isinstance(v, list) or len(v) != n or any(not isinstance(row, list) or len(row) != n for row in v)
                or any(isinstance(x, bool) or not isinstance(x, (int, float)) for row in v for x in row)):
            self.fail(key, f"expected {n} rows of {n} numbers, got {show(v)}")
        m = tuple(tuple(as_float(x) for x in row) for row in v)
        if not all(math.isfinite(x) for row in m for x in row):
            self.fail(key, "every entry must be finite")
        if any(abs(x) > bound for row in m for x in row):
            self.fail(key, f"entries must lie within [-{bound:g}, {bound:g}] (float32 precision)")
        return m

    def choice(self, key, default, options):
        v = self.raw(key, default)
        if v not in options:
            self.fail(key, f"expected one of {', '.join(options)}, got {show(v)}")
        return v

    def boolean(self, key, default):
        v = self.raw(key, default)
        if not isinstance(v, bool):
            self.fail(key, f"expected true or false, got {show(v)}")
        return v

    def string(self, key):
        v = self.raw(key)
        if not isinstance(v, str) or not v:
            self.fail(key, f"expected a non-empty string, got {show(v)}")
        return v

    def finish(self, allowed):
        for key in self.table:
            if key not in allowed:
                self.fail(key_name(key), "unknown key")


def as_float(x) -> float:
    """float(x), with TOML's unbounded integers beyond float range as inf (then: must be finite)."""
    try:
        return float(x)
    except OverflowError:
        return math.inf if x > 0 else -math.inf


def key_name(k) -> str:
    """A key as it can be printed on one line: bare if it is a TOML bare key, else quoted."""
    k = str(k)
    return k if k and all(c.isascii() and (c.isalnum() or c in "_-") for c in k) else repr(k)


def show(v) -> str:
    if v is None:
        return "nothing (the key is missing)"
    s = repr(v)
    return s if len(s) < 40 else s[:37] + "..."


def show_range(lo, hi, lo_open, hi_open) -> str:
    return f"{'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"


