"""Numbers that count the arithmetic done with them.

A span inner loop (kernels.py) is a plain function of scalars: numba compiles
it, and the same code object runs again in Python on `Counted` numbers, so the
per-pixel counts are those of the code that is timed. Comparisons (the
guards' max() and the N'.L > 0 gate) are selections, not arithmetic, and are
not counted (as the paper leaves them out).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass
class Ops:
    adds: int = 0
    subs: int = 0
    muls: int = 0
    divs: int = 0
    sqrts: int = 0

    def per_pixel(self, pixels: int) -> dict:
        return {k: v / pixels for k, v in self.__dict__.items()}


@dataclass
class Counted:
    """A float that records the arithmetic done with it in `ops`."""
    v: float
    ops: Ops = field(repr=False, compare=False, default_factory=Ops)

    def _wrap(self, v, kind):
        setattr(self.ops, kind, getattr(self.ops, kind) + 1)
        return Counted(v, self.ops)

    @staticmethod
    def _val(o):
        return o.v if isinstance(o, Counted) else o

    def __add__(self, o):
        return self._wrap(self.v + self._val(o), "adds")

    __radd__ = __add__

    def __sub__(self, o):
        return self._wrap(self.v - self._val(o), "subs")

    def __rsub__(self, o):
        return self._wrap(self._val(o) - self.v, "subs")

    def __mul__(self, o):
        return self._wrap(self.v * self._val(o), "muls")

    __rmul__ = __mul__

    def __truediv__(self, o):
        return self._wrap(self.v / self._val(o), "divs")

    def __rtruediv__(self, o):
        return self._wrap(self._val(o) / self.v, "divs")

    def _cmp(self, o):
        return self.v, self._val(o)

    def __lt__(self, o):
        a, b = self._cmp(o)
        return a < b

    def __le__(self, o):
        a, b = self._cmp(o)
        return a <= b

    def __gt__(self, o):
        a, b = self._cmp(o)
        return a > b

    def __ge__(self, o):
        a, b = self._cmp(o)
        return a >= b

    def __float__(self):
        return float(self.v)


def csqrt(x: Counted) -> Counted:
    return x._wrap(math.sqrt(x.v), "sqrts")

