"""What the user picks besides the scene: the method and how it shades."""

from __future__ import annotations

from dataclasses import dataclass

from . import methods as M
from .errors import InputError


PRECISIONS = ("float32", "float64")
DEFAULT_ENGINE = M.ENGINES[0]       # gl: the GLSL programs; scanline: the paper's CPU inner loops
DEFAULT_PRECISION = PRECISIONS[0]  # the scan-line recurrences' state; the GL shades in float32


@dataclass(frozen=True)
class Options:
    method: str = M.REFERENCE
    vectors: str | None = None      # None: the method's default
    highlight: str = M.DEFAULT_HIGHLIGHT
    guards: bool = True             # False: UNGUARDED formulas (stress demonstration only)
    uber: bool = False              # True: every feature compiled in, switched by uniforms
    engine: str = DEFAULT_ENGINE    # "gl" or the CPU scan-line engine (methods.SCANLINE)
    precision: str = DEFAULT_PRECISION  # the scan-line engine's state; GL is float32

    @property
    def record(self) -> M.Method:
        return M.get(self.method)

    def resolved_vectors(self) -> str:
        return self.vectors or self.record.default_vectors

    def validate(self) -> "Options":
        M.get(self.method)
        if self.engine not in M.ENGINES:
            raise InputError("--engine", f"unknown engine {self.engine!r} (expected {', '.join(M.ENGINES)})")
        M.require_engine(self.method, self.engine)
        if self.precision not in PRECISIONS:
            raise InputError("--precision", f"unknown precision {self.precision!r} (expected float32, float64)")
        if self.precision != PRECISIONS[0] and self.engine != M.SCANLINE:
            raise InputError("--precision", f"{self.precision} needs --engine {M.SCANLINE} "
                             "(the GL engine shades in float32)")
        if self.vectors is not None and self.vectors not in M.VECTOR_MODES:
            raise InputError("--vectors", f"unknown mode {self.vectors!r} (expected {', '.join(M.VECTOR_MODES)})")
        if self.highlight not in M.HIGHLIGHTS:
            raise InputError("--highlight", f"unknown highlight {self.highlight!r} (expected phong, blinn)")
        return self
