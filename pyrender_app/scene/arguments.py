"""The Python API's front door: every bad argument becomes one InputError naming the call.

`api(name, **types)` wraps a public function, method or class constructor:
arguments that do not bind (an unknown or missing keyword), a value of the
wrong type (types: keyword -> a class, None, or a tuple of these) and the
command line's own option checks (InputError
"--method: ...") all raise InputError "NAME: keyword: what is wrong", the
line the command line prints for the same value. Checks of values stay where
the values are read (validate.py, options.py, the classes' __post_init__).
"""

from __future__ import annotations

import functools
import inspect

from ..errors import InputError
from .validate import show


def _show(v) -> str:
    return "None" if v is None else show(v)


def _classes(spec) -> tuple:
    """A type spec as (classes, words): None is type(None). Classes, never names looked up on the
    package face: this layer must not import the layers above it."""
    specs = spec if isinstance(spec, tuple) else (spec,)
    classes = tuple(type(None) if s is None else s for s in specs)
    words = " or ".join("None" if s is None else f"a {s.__name__}" for s in specs)
    return classes, words


def keyword(where: str) -> str:
    """An option as its keyword: "--method" is method, "--width/--height" width/height."""
    return "/".join(p[2:] if p.startswith("--") else p for p in where.split("/"))


def api(name: str, **types):
    """Decorator: bad arguments of the call `name` raise InputError naming it and the keyword."""
    def wrap(f):
        sig = inspect.signature(f)
        takes = ", ".join(p for p in sig.parameters if p != "self")

        @functools.wraps(f)
        def call(*args, **kwargs):
            try:
                bound = sig.bind(*args, **kwargs)
            except TypeError as e:
                what = str(e).replace(f"{f.__name__}() ", "").replace("__init__() ", "")
                raise InputError(name, f"{what} (it takes {takes})") from None
            for key, spec in types.items():
                if key in bound.arguments:
                    classes, words = _classes(spec)
                    if not isinstance(bound.arguments[key], classes):
                        raise InputError(name, f"{key}: expected {words}, got {_show(bound.arguments[key])}")
            try:
                return f(*args, **kwargs)
            except InputError as e:
                if not e.where.startswith("--"):
                    raise
                raise InputError(name, f"{keyword(e.where)}: {e.what}") from None
        return call
    return wrap


def api_class(cls):
    """Class decorator (after @dataclass): its constructor's bad keywords raise InputError."""
    cls.__init__ = api(cls.__name__)(cls.__init__)
    return cls
