"""What the user picks besides the scene: the method and how it shades."""

from __future__ import annotations

from dataclasses import dataclass

from . import methods as M
from ..errors import InputError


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

    def validate(self, api: str | None = None) -> "Options":
        """Self, or InputError naming the option: the command line's flag (`--method: ...`),
        or with api the function and its keyword (`OffscreenRenderer.render: method ...`)."""
        def unknown(key, value, choices, noun=None):
            if api is not None:
                return InputError(api, f"{key} {value!r} is unknown ({', '.join(choices)})")
            return InputError(f"--{key}", f"unknown {noun or key} {value!r} (expected {', '.join(choices)})")

        if api is not None and not (isinstance(self.method, str) and self.method in M.BY_NAME):
            raise unknown("method", self.method, M.ALL_NAMES)
        M.get(self.method)
        if self.engine not in M.ENGINES:
            raise unknown("engine", self.engine, M.ENGINES)
        if api is not None and self.engine not in self.record.engines:
            raise InputError(api, f"method {self.method!r} runs on the {' or '.join(self.record.engines)} engine "
                                  f"only (engine={self.record.engines[0]!r}), not on {self.engine}")
        M.require_engine(self.method, self.engine)
        if self.precision not in PRECISIONS:
            raise unknown("precision", self.precision, PRECISIONS)
        if self.precision != PRECISIONS[0] and self.engine != M.SCANLINE:
            if api is not None:
                raise InputError(api, f"precision {self.precision!r} needs engine={M.SCANLINE!r} "
                                      "(the GL engine shades in float32)")
            raise InputError("--precision", f"{self.precision} needs --engine {M.SCANLINE} "
                             "(the GL engine shades in float32)")
        if self.vectors is not None and self.vectors not in M.VECTOR_MODES:
            raise unknown("vectors", self.vectors, M.VECTOR_MODES, "mode")
        if self.highlight not in M.HIGHLIGHTS:
            raise unknown("highlight", self.highlight, M.HIGHLIGHTS)
        return self
