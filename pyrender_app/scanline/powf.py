"""x^y in float32 as glibc's powf computes it on an FMA machine, inline instead of a call.

The highlight's power is the largest part of a float32 frame where it is a libm call per
pixel (docs/benchmarks.md, scan-line frames): the call, and the registers saved around it,
keep the loop scalar. glibc (2.28 on) computes powf by Arm's optimized-routines algorithm,
in float64: log2 x from a 16-entry table and a degree-5 polynomial, times y, then 2^(y log2 x)
from a 32-entry table and a degree-3 polynomial, rounded to float32 once. `powf` below is
that fast path operation for operation, with fma exactly where glibc's __powf_fma (the
variant glibc picks on an FMA CPU) has one, and the tables' and coefficients' bits as that
libm holds them, so its result is the libm's to the bit for every positive normal x, finite
y != 0 and |y log2 x| < 126 (its special cases: zero, subnormal, negative x, overflow and
underflow, are not ported; the caller keeps the libm call for them).

`matches_platform` checks that against this process's libm (a libm with another algorithm
or rounding, or a CPU without FMA, gives other bits), and the engine uses the inline form
only where it does (engine.py: the material table's M_POWF). The algorithm and its
constants: Copyright (c) 2017-2018, Arm Limited, MIT licence
(https://github.com/ARM-software/optimized-routines, math/powf.c, powf_log2_data.c,
exp2f_data.c).
"""

from __future__ import annotations

import math

from .cache import configure

configure()                              # before numba reads its configuration
import numba  # noqa: E402
import numpy as np  # noqa: E402
from llvmlite import ir  # noqa: E402
from numba import types  # noqa: E402
from numba.core import cgutils  # noqa: E402
from numba.core.extending import intrinsic  # noqa: E402

from . import kernels as K  # noqa: E402

jit = numba.njit(**K.FLAGS)

# log2: (1/c, log2 c) per subinterval of [0x1.69555p-1, 0x1.69555p0], then the polynomial A
LOG2_INVC = np.array([float.fromhex(h) for h in (
    "0x1.661ec79f8f3bep+0", "0x1.571ed4aaf883dp+0", "0x1.49539f0f010bp+0", "0x1.3c995b0b80385p+0",
    "0x1.30d190c8864a5p+0", "0x1.25e227b0b8eap+0", "0x1.1bb4a4a1a343fp+0", "0x1.12358f08ae5bap+0",
    "0x1.0953f419900a7p+0", "0x1p+0", "0x1.e608cfd9a47acp-1", "0x1.ca4b31f026aap-1",
    "0x1.b2036576afce6p-1", "0x1.9c2d163a1aa2dp-1", "0x1.886e6037841edp-1", "0x1.767dcf5534862p-1")])
LOG2_LOGC = np.array([float.fromhex(h) for h in (
    "-0x1.efec65b963019p-2", "-0x1.b0b6832d4fca4p-2", "-0x1.7418b0a1fb77bp-2", "-0x1.39de91a6dcf7bp-2",
    "-0x1.01d9bf3f2b631p-2", "-0x1.97c1d1b3b7afp-3", "-0x1.2f9e393af3c9fp-3", "-0x1.960cbbf788d5cp-4",
    "-0x1.a6f9db6475fcep-5", "0x0p+0", "0x1.338ca9f24f53dp-4", "0x1.476a9543891bap-3",
    "0x1.e840b4ac4e4d2p-3", "0x1.40645f0c6651cp-2", "0x1.88e9c2c1b9ff8p-2", "0x1.ce0a44eb17bccp-2")])
A0, A1, A2, A3, A4 = (float.fromhex(h) for h in (
    "0x1.27616c9496e0bp-2", "-0x1.71969a075c67ap-2", "0x1.ec70a6ca7baddp-2", "-0x1.7154748bef6c8p-1",
    "0x1.71547652ab82bp+0"))
# exp2: 2^(j/32) as bits with j/32's exponent bits taken off, the shift that rounds to 1/32, C
EXP2_T = np.array([int(h, 16) for h in (
    "3ff0000000000000", "3fefd9b0d3158574", "3fefb5586cf9890f", "3fef9301d0125b51", "3fef72b83c7d517b",
    "3fef54873168b9aa", "3fef387a6e756238", "3fef1e9df51fdee1", "3fef06fe0a31b715", "3feef1a7373aa9cb",
    "3feedea64c123422", "3feece086061892d", "3feebfdad5362a27", "3feeb42b569d4f82", "3feeab07dd485429",
    "3feea47eb03a5585", "3feea09e667f3bcd", "3fee9f75e8ec5f74", "3feea11473eb0187", "3feea589994cce13",
    "3feeace5422aa0db", "3feeb737b0cdc5e5", "3feec49182a3f090", "3feed503b23e255d", "3feee89f995ad3ad",
    "3feeff76f2fb5e47", "3fef199bdd85529c", "3fef3720dcef9069", "3fef5818dcfba487", "3fef7c97337b9b5f",
    "3fefa4afa2a490da", "3fefd0765b6e4540")], np.uint64)
SHIFT = float.fromhex("0x1.8p+47")       # 0x1.8p52 / 32
C0, C1, C2 = (float.fromhex(h) for h in ("0x1.c6af84b912394p-5", "0x1.ebfce50fac4f3p-3", "0x1.62e42ff0c52d6p-1"))
OFF = 0x3f330000
YLOGX_LIMIT = 0x80bf                     # asuint64(126.0) >> 47: beyond it glibc's over/underflow path


@intrinsic
def _fma(typingctx, a, b, c):
    """a b + c rounded once (llvm.fma.f64): glibc's contracted a * b + c."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        d = ir.DoubleType()
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(d, [d, d, d]), "llvm.fma.f64")
        return builder.call(fn, args)
    return sig, codegen


def _bitcast(src, dst, ir_dst):
    """An intrinsic reinterpreting a src's bits as dst (asuint / asfloat in glibc's source)."""
    @intrinsic
    def cast(typingctx, x):
        def codegen(context, builder, signature, args):
            return builder.bitcast(args[0], ir_dst)
        return dst(src), codegen
    return cast


_f32_bits = _bitcast(types.float32, types.uint32, ir.IntType(32))
_f32_from_bits = _bitcast(types.uint32, types.float32, ir.FloatType())
_f64_bits = _bitcast(types.float64, types.uint64, ir.IntType(64))
_f64_from_bits = _bitcast(types.uint64, types.float64, ir.DoubleType())


@jit
def powf(x, y):
    """x^y (float32) by glibc's fast path; valid where in_fast_path(x, y) (else not libm's)."""
    ix = _f32_bits(np.float32(x))
    tmp = np.uint32(ix - np.uint32(OFF))
    i = (tmp >> np.uint32(19)) & np.uint32(15)
    top = tmp & np.uint32(0xff800000)
    iz = np.uint32(ix - top)
    k = np.int32(top) >> np.int32(23)                     # arithmetic: the exponent, signed
    z = np.float64(_f32_from_bits(iz))
    r = _fma(z, LOG2_INVC[i], -1.0)
    y0 = np.float64(k) + LOG2_LOGC[i]
    yy = _fma(r, A0, A1)
    p = _fma(r, A2, A3)
    r2 = r * r
    q = _fma(r, A4, y0)
    r4 = r2 * r2
    q = _fma(r2, p, q)
    logx = _fma(yy, r4, q)
    ylogx = np.float64(np.float32(y)) * logx
    kd = ylogx + SHIFT
    ki = _f64_bits(kd)
    kd = kd - SHIFT
    rr = ylogx - kd
    t = EXP2_T[ki & np.uint64(31)] + (ki << np.uint64(47))
    s = _f64_from_bits(t)
    zz = _fma(rr, C0, C1)
    rr2 = rr * rr
    e = _fma(rr, C2, 1.0)
    e = _fma(zz, rr2, e)
    return np.float32(e * s)


@jit
def in_fast_path(x, y):
    """Whether glibc's powf takes the path powf ports for (x, y): x positive normal finite,
    y finite and not 0, |y log2 x| < 126."""
    ix = _f32_bits(np.float32(x))
    iy = _f32_bits(np.float32(y))
    if np.uint32(ix - np.uint32(0x00800000)) >= np.uint32(0x7f800000 - 0x00800000):
        return False
    if np.uint32(np.uint32(2) * iy - np.uint32(1)) >= np.uint32(2 * 0x7f800000 - 1):
        return False
    lg = np.float64(np.float32(y)) * np.log2(np.float64(np.float32(x)))
    return abs(lg) < 125.0                                # a margin below the 126 of YLOGX_LIMIT


@jit
def _compare(xs, ys):
    """How many of the pairs (in powf's fast path) powf gives other bits than libm's powf for."""
    bad = 0
    for j in range(len(xs)):
        x = xs[j]
        y = ys[j]
        if in_fast_path(x, y) and _f32_bits(powf(x, y)) != _f32_bits(math.pow(np.float32(x), np.float32(y))):
            bad += 1
    return bad


_MATCHES = None


def matches_platform() -> bool:
    """Whether powf gives this process's libm powf bit for bit on a sample of its fast path
    (bases over the whole normal range and near 1, exponents from 0.01 to 1e4); once per process."""
    global _MATCHES
    if _MATCHES is None:
        rng = np.random.default_rng(20011)
        xs = np.concatenate([rng.uniform(0.0, 1.0, 4096), 2.0 ** rng.uniform(-126, 0, 4096),
                             1.0 - rng.uniform(0, 1e-3, 1024)]).astype(np.float32)
        ys = (10.0 ** rng.uniform(-2, 4, len(xs))).astype(np.float32)
        _MATCHES = _compare(xs, ys) == 0
    return _MATCHES
