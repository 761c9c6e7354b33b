"""Image-diff tests of renders (docs/testing.md): `assert_images_close`, golden files, and the
pytest plugin (testing/plugin.py: the `golden` fixture, `--update-golden`).

Names are imported on first use: pytest imports this package with the plugin in every run.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

_API = {"assert_images_close": "assertion", "read_golden": "png16", "write_golden": "png16"}
__all__ = sorted(_API)

if TYPE_CHECKING:
    from .assertion import assert_images_close
    from .png16 import read_golden, write_golden


def __getattr__(name: str):
    module = _API.get(name)
    if module is None:
        raise AttributeError(f"module 'pyrender_app.testing' has no attribute {name!r}")
    from importlib import import_module

    value = getattr(import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list:
    return sorted(set(globals()) | set(_API))
