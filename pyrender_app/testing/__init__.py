"""Image-diff tests of renders (docs/testing.md): `assert_images_close`, golden files, and the
pytest plugin (testing/plugin.py: the `golden` fixture, `--update-golden`).

Names are imported on first use: pytest imports this package with the plugin in every run.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

__all__ = ["assert_images_close", "read_golden", "write_golden"]

if TYPE_CHECKING:
    from .assertion import assert_images_close
    from .png16 import read_golden, write_golden


def __getattr__(name: str):
    if name == "assert_images_close":
        from .assertion import assert_images_close as value
    elif name in ("read_golden", "write_golden"):
        from . import png16
        value = getattr(png16, name)
    else:
        raise AttributeError(f"module 'pyrender_app.testing' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list:
    return sorted(set(globals()) | set(__all__))
