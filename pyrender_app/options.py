"""What the user picks besides the scene: the method and how it shades."""

from __future__ import annotations

from dataclasses import dataclass

from . import methods as M
from .errors import InputError


@dataclass(frozen=True)
class Options:
    method: str = M.REFERENCE
    vectors: str | None = None      # None: the method's default
    highlight: str = M.DEFAULT_HIGHLIGHT
    guards: bool = True             # False: UNGUARDED formulas (stress demonstration only)
    uber: bool = False              # True: every feature compiled in, switched by uniforms

    @property
    def record(self) -> M.Method:
        return M.get(self.method)

    def resolved_vectors(self) -> str:
        return self.vectors or self.record.default_vectors

    def validate(self) -> "Options":
        M.get(self.method)
        if self.vectors is not None and self.vectors not in M.VECTOR_MODES:
            raise InputError("--vectors", f"unknown mode {self.vectors!r} (expected {', '.join(M.VECTOR_MODES)})")
        if self.highlight not in M.HIGHLIGHTS:
            raise InputError("--highlight", f"unknown highlight {self.highlight!r} (expected phong, blinn)")
        return self
