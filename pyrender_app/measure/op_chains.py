"""One operation's cost, for the claims' Section 4.2 trade: float32 latency (a dependent
chain) and throughput (8 independent chains), compiled by kernels.jit (looptime.time_operations).

The three throughput loops share their chains' start and their sum (before and after the timed
steps, alike for each, inlined by kernels.jit: the machine code is what it was written out); each
writes its 8 operations a step out, the one thing that differs between them.
"""

from __future__ import annotations

import math

sqrt = math.sqrt


def mul_chain(n, x, a):
    for i in range(n):
        x = x * a
    return x


def div_chain(n, x, a):
    for i in range(n):
        x = x / a
    return x


def sqrt_chain(n, x, a):
    for i in range(n):
        x = sqrt(x)
    return x * a


def _streams(x, a):
    """The 8 chains' start values, x + j a: distinct, so no two chains fold into one."""
    x1 = x + a
    x2 = x1 + a
    x3 = x2 + a
    x4 = x3 + a
    x5 = x4 + a
    x6 = x5 + a
    return x, x1, x2, x3, x4, x5, x6, x6 + a


def _total(x0, x1, x2, x3, x4, x5, x6, x7):
    """Every chain's end used, so none is dropped as dead code."""
    return x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7


_streams.inline = _total.inline = True   # kernels.jit inlines them in numba's IR


def sqrt_streams(n, x, a):
    x0, x1, x2, x3, x4, x5, x6, x7 = _streams(x, a)
    for i in range(n):
        x0 = sqrt(x0)
        x1 = sqrt(x1)
        x2 = sqrt(x2)
        x3 = sqrt(x3)
        x4 = sqrt(x4)
        x5 = sqrt(x5)
        x6 = sqrt(x6)
        x7 = sqrt(x7)
    return _total(x0, x1, x2, x3, x4, x5, x6, x7)


def mul_streams(n, x, a):
    x0, x1, x2, x3, x4, x5, x6, x7 = _streams(x, a)
    for i in range(n):
        x0 = x0 * a
        x1 = x1 * a
        x2 = x2 * a
        x3 = x3 * a
        x4 = x4 * a
        x5 = x5 * a
        x6 = x6 * a
        x7 = x7 * a
    return _total(x0, x1, x2, x3, x4, x5, x6, x7)


def div_streams(n, x, a):
    x0, x1, x2, x3, x4, x5, x6, x7 = _streams(x, a)
    for i in range(n):
        x0 = x0 / a
        x1 = x1 / a
        x2 = x2 / a
        x3 = x3 / a
        x4 = x4 / a
        x5 = x5 / a
        x6 = x6 / a
        x7 = x7 / a
    return _total(x0, x1, x2, x3, x4, x5, x6, x7)
