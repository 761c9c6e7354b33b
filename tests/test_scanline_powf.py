"""The raster's inline powf (scanline/powf.py) against this process's libm powf, and the
frame's bits with and without it, and a frame drawn over an earlier one's buffers.

powf ports glibc's powf operation for operation, so on a glibc FMA machine (this project's
CI and benchmark machine) it must give libm's bits for every base of a binade, exhaustively;
elsewhere the engine keeps the libm call (matches_platform is False) and the frame test
still holds: a frame is the same bits whichever of the two computes its powers."""

from __future__ import annotations

import dataclasses
import math
import platform
from pathlib import Path

import numba
import numpy as np
import pytest

from pyrender_app.scanline import engine as E
from pyrender_app.scanline import powf as P
from pyrender_app.scanline import raster as R
from pyrender_app.scene.scene import load_scene
from pyrender_app.shading.options import Options

ROOT = Path(__file__).resolve().parent.parent


@numba.njit(cache=False)
def _mismatches(lo, hi, y):
    """Bases with float32 bits lo .. hi - 1 in powf's path where powf and libm differ."""
    bad = 0
    for ix in range(lo, hi):
        x = P._f32_from_bits(np.uint32(ix))
        if P.in_fast_path(x, y) and P._f32_bits(P.powf(x, y)) != P._f32_bits(math.pow(x, np.float32(y))):
            bad += 1
    return bad


def _glibc_fma() -> bool:
    flags = Path("/proc/cpuinfo").read_text() if Path("/proc/cpuinfo").exists() else ""
    return platform.libc_ver()[0] == "glibc" and platform.machine() == "x86_64" and " fma " in flags


def test_the_port_is_in_use_where_it_ports_the_libm():
    """On glibc with an FMA CPU the self-check must pass: a port that drifted from glibc would
    silently fall back to the call, and the speed-up with it."""
    assert P.matches_platform() or not _glibc_fma()


@pytest.mark.parametrize("y", [40.0, 20.0, 0.05, 128.0, 1.0, 3.7])
def test_powf_is_libm_bit_for_bit_over_a_binade(y):
    """Every float32 base in [0.5, 1] (2^23 + 1 of them): the highlight's bases above the cut."""
    if not P.matches_platform():
        assert not E.inline_pow(np.float32, np.array([y]), np.array([0.5])).any()
        return
    assert _mismatches(0x3F000000, 0x3F800001, np.float32(y)) == 0


def test_powf_is_libm_bit_for_bit_below_one_at_a_small_exponent():
    """Every normal float32 base below 1 in steps of 2^10 ulps at n = 0.3 (a spot light's)."""
    if not P.matches_platform():
        return
    bases = np.arange(0x00800000, 0x3F800001, 1024, dtype=np.int64).astype(np.uint32).view(np.float32)
    ys = np.full(len(bases), 0.3, np.float32)
    assert P._compare(bases, ys) == 0


def test_inline_pow_only_where_every_base_is_in_the_ported_path():
    n = np.array([40.0, 0.05, 0.0, 40.0])
    cut = np.where(n > 0, 1e-12 ** (1.0 / np.maximum(n, 1e-300)), 0.0)
    cut[3] = 1e-5                                  # a lower cut than POW_FLOOR's: 40 log2 1e-5 = -664
    got = E.inline_pow(np.float32, n, cut)
    assert got[1:].tolist() == [0.0, 0.0, 0.0]     # cut underflows to 0; n = 0; n log2 cut past -125
    assert got[0] == float(P.matches_platform())
    assert not E.inline_pow(np.float64, n, cut).any()


def _bench_frame(w=192, h=108):
    scene = load_scene(ROOT / "assets" / "bench_fullscreen.toml").with_size(w, h)
    return E.prepare(scene, Options("phong", engine="scanline", precision="float32"))


def test_frame_is_the_same_bits_with_the_libm_call():
    """The bench scene's phong frame (a highlight under two lights) with the material table's
    M_POWF column on (the inline powf) and off (libm's call): equal bit for bit."""
    frame = _bench_frame()
    table = frame.inputs.mat
    assert table[:, R.M_POWF].tolist() == [float(P.matches_platform())] * len(table)
    inline, _, _ = E.run(frame)
    off = table.copy()
    off[:, R.M_POWF] = 0.0
    called, _, _ = E.run(dataclasses.replace(frame, inputs=frame.inputs._replace(mat=off)))
    lit = inline[..., 0] > 0.3                       # the highlight is there to be compared
    assert lit.mean() > 0.01
    np.testing.assert_array_equal(inline.view(np.uint32), called.view(np.uint32))


def test_a_frame_drawn_over_an_earlier_one_is_a_fresh_frame():
    """run(frame, target=...) writes every pixel and id: buffers full of NaN and stale ids
    give the fresh frame's bits (uncovered pixels 0, their ids -1)."""
    scene = load_scene(ROOT / "assets" / "demo.toml").with_size(96, 72)
    frame = E.prepare(scene, Options("phong", engine="scanline", precision="float32"))
    fresh = E.run(frame)
    assert (fresh[1] < 0).any() and (fresh[1] >= 0).any()
    stale = (np.full_like(fresh[0], np.nan), np.full_like(fresh[1], 7), np.full_like(fresh[2], -3))
    again = E.run(frame, target=stale)
    assert again[0] is stale[0]
    for a, b in zip(fresh, again):
        np.testing.assert_array_equal(a.view(np.uint8), b.view(np.uint8))
    with pytest.raises(ValueError):
        E.run(frame, target=(fresh[0][:1], fresh[1], fresh[2]))
