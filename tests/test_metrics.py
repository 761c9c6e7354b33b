"""metrics.py on crafted image pairs whose answers are known by construction."""

import math

import numpy as np
import pytest

from pyrender_app.analysis import metrics


def pair(h=24, w=32, seed=0, covered=None):
    """A random reference (H, W, 4) with RGB in [0.1, 0.8] and coverage; RGB 0 where uncovered."""
    rng = np.random.default_rng(seed)
    img = np.zeros((h, w, 4))
    img[..., :3] = rng.uniform(0.1, 0.8, (h, w, 3))
    cov = np.ones((h, w), bool) if covered is None else covered
    img[..., 3] = cov
    img[~cov, :3] = 0.0
    return img


def half_covered(h=24, w=32):
    cov = np.zeros((h, w), bool)
    cov[:, : w // 2] = True
    return cov


def test_identical_images_have_zero_error():
    ref = pair()
    e, diff, emap = metrics.evaluate(ref, ref.astype(np.float32))
    assert e["max_abs_error"] == pytest.approx(0.0, abs=1e-7)   # float32 rounding of the copy
    assert e["rmse"] == pytest.approx(0.0, abs=1e-7)
    assert e["flip_mean"] == 0.0
    assert e["nan_pixels"] == 0
    assert e["covered_pixels"] == 24 * 32
    assert set(e) == set(metrics.METRIC_KEYS)


def test_constant_offset_gives_that_offset():
    ref = pair()
    test = ref.copy()
    test[..., :3] += 0.1          # stays inside [0, 1]: no clamping
    assert metrics.max_abs_error(ref, test) == pytest.approx(0.1, abs=1e-12)
    assert metrics.rmse(ref, test) == pytest.approx(0.1, abs=1e-12)


def test_offset_in_one_channel_rmse_is_over_all_three():
    ref = pair()
    test = ref.copy()
    test[..., 1] -= 0.06
    assert metrics.max_abs_error(ref, test) == pytest.approx(0.06, abs=1e-12)
    assert metrics.rmse(ref, test) == pytest.approx(0.06 / math.sqrt(3), abs=1e-12)


def test_uncovered_pixels_are_ignored():
    cov = half_covered()
    ref = pair(covered=cov)
    test = ref.copy()
    test[~cov, :3] = 0.9          # garbage where neither image covers the pixel
    e, diff, emap = metrics.evaluate(ref, test)
    assert e["max_abs_error"] == 0.0 and e["rmse"] == 0.0 and e["flip_mean"] == 0.0
    assert e["covered_pixels"] == int(cov.sum())
    assert not diff[~cov].any() and not emap[~cov].any()


def test_offset_on_covered_half_only_counts_the_covered_half():
    cov = half_covered()
    ref = pair(covered=cov)
    test = ref.copy()
    test[cov, :3] += 0.05
    assert metrics.rmse(ref, test) == pytest.approx(0.05, abs=1e-12)  # not diluted by the empty half


def test_a_pixel_only_one_image_covers_counts():
    cov = half_covered()
    ref = pair(covered=cov)
    test = ref.copy()
    test[0, -1] = [0.5, 0.5, 0.5, 1.0]   # test covers a pixel the reference does not
    e, _, _ = metrics.evaluate(ref, test)
    assert e["covered_pixels"] == int(cov.sum()) + 1
    assert e["max_abs_error"] == pytest.approx(0.5)


def test_errors_are_of_clamped_rgb():
    ref = pair()
    ref[0, 0, :3] = 1.0
    test = ref.copy()
    test[0, 0, :3] = 7.5          # HDR overshoot: the PNG shows 1.0 either way
    test[1, 1, :3] = -2.0         # shows 0: the error is ref's value there
    assert metrics.max_abs_error(ref, test) == pytest.approx(ref[1, 1, :3].max())


def test_non_finite_pixels_are_counted_and_errors_stay_finite():
    ref = pair()
    test = ref.copy()
    test[2, 3, 0] = np.nan
    test[4, 5, 2] = np.inf
    test[6, 7, 3] = np.nan        # a NaN in coverage counts too
    e, _, _ = metrics.evaluate(ref, test)
    assert e["nan_pixels"] == 3
    assert all(math.isfinite(e[k]) for k in ("max_abs_error", "rmse", "flip_mean"))
    # NaN is shown (and measured) as 0, +Inf as 1, as in the PNG
    assert e["max_abs_error"] == pytest.approx(max(ref[2, 3, 0], 1.0 - ref[4, 5, 2]))


def test_empty_coverage_gives_zero():
    ref = pair(covered=np.zeros((24, 32), bool))
    e, _, _ = metrics.evaluate(ref, ref.copy())
    assert e["covered_pixels"] == 0 and e["max_abs_error"] == 0.0 and e["flip_mean"] == 0.0


def test_flip_gets_float32_rgb_in_unit_range(monkeypatch):
    """flip-evaluator silently misreads RGBA, uint8 or out-of-range input: check what it is given."""
    import flip_evaluator

    seen = []
    real = flip_evaluator.evaluate

    def spy(reference, test, dynamic_range, *a, **k):
        seen.append((reference, test, dynamic_range))
        return real(reference, test, dynamic_range, *a, **k)

    monkeypatch.setattr(flip_evaluator, "evaluate", spy)
    ref = pair()
    ref[0, 0, :3] = 3.0           # HDR, float64, RGBA: everything flip must not see
    test = ref.copy()
    test[5, 5, :3] = [np.nan, -1.0, np.inf]
    metrics.flip_mean(ref, test)
    assert len(seen) == 1
    r, t, dr = seen[0]
    assert dr == "LDR"
    for a in (r, t):
        assert a.dtype == np.float32 and a.shape == (24, 32, 3)
        assert np.isfinite(a).all() and a.min() >= 0.0 and a.max() <= 1.0


def test_flip_grows_with_the_error():
    ref = pair()
    means = []
    for off in (0.0, 0.02, 0.1):
        test = ref.copy()
        test[..., :3] += off
        means.append(metrics.flip_mean(ref, test))
    assert means[0] == 0.0
    assert 0.0 < means[1] < means[2] <= 1.0


@pytest.mark.parametrize("value, top", [(0.57, 1.0), (0.13, 0.2), (0.1, 0.1), (8.8e-6, 1e-5), (0.015, 0.02),
                                        (0.0, 1e-6)])
def test_nice_scale(value, top):
    assert metrics.nice_scale(value) == pytest.approx(top)
