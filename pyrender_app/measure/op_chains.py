"""One operation's cost, for the claims' Section 4.2 trade: float32 latency (a dependent
chain) and throughput (8 independent chains), compiled by kernels.jit (looptime.time_operations).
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


def sqrt_streams(n, x, a):
    x0 = x
    x1 = x + a
    x2 = x1 + a
    x3 = x2 + a
    x4 = x3 + a
    x5 = x4 + a
    x6 = x5 + a
    x7 = x6 + a
    for i in range(n):
        x0 = sqrt(x0)
        x1 = sqrt(x1)
        x2 = sqrt(x2)
        x3 = sqrt(x3)
        x4 = sqrt(x4)
        x5 = sqrt(x5)
        x6 = sqrt(x6)
        x7 = sqrt(x7)
    return x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7


def mul_streams(n, x, a):
    x0 = x
    x1 = x + a
    x2 = x1 + a
    x3 = x2 + a
    x4 = x3 + a
    x5 = x4 + a
    x6 = x5 + a
    x7 = x6 + a
    for i in range(n):
        x0 = x0 * a
        x1 = x1 * a
        x2 = x2 * a
        x3 = x3 * a
        x4 = x4 * a
        x5 = x5 * a
        x6 = x6 * a
        x7 = x7 * a
    return x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7


def div_streams(n, x, a):
    x0 = x
    x1 = x + a
    x2 = x1 + a
    x3 = x2 + a
    x4 = x3 + a
    x5 = x4 + a
    x6 = x5 + a
    x7 = x6 + a
    for i in range(n):
        x0 = x0 / a
        x1 = x1 / a
        x2 = x2 / a
        x3 = x3 / a
        x4 = x4 / a
        x5 = x5 / a
        x6 = x6 / a
        x7 = x7 / a
    return x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7
