"""Interleaved timing rounds: every variant once per round, the order rotated by one each round.

The one protocol of every timer in the package (the GL `bench`, the scan-line loops, setups,
operations and frame modes): a slow drift of the machine (another process, the clock, the
cache) then falls on every variant alike instead of on whichever runs first or last, and a
same-round ratio compares neighbours in time (round_ratios). per_sample sizes a sample in frames
for every timer that runs several frames a sample.
"""

from __future__ import annotations

import math
import statistics
from typing import Callable, Hashable, Sequence


def rotated(labels: Sequence, r: int) -> list:
    """Round r's order: labels rotated left by r."""
    k = r % len(labels) if labels else 0
    return list(labels[k:]) + list(labels[:k])


def interleave(labels: Sequence[Hashable], rounds: int, sample: Callable, *, warmup: int = 0,
               samples: dict | None = None, after_round: Callable | None = None) -> dict:
    """{label: [sample(label), one per timed round]}: warmup untimed rounds first, then `rounds`
    timed ones, each calling sample(label) for every label in round r's rotated order.

    samples: an earlier call's dict to extend (the rotation goes on from its length);
    after_round(): called after each timed round (a benchmark's moving camera)."""
    labels = list(labels)
    samples = samples if samples is not None else {label: [] for label in labels}
    first = len(samples[labels[0]]) if labels else 0
    for i in range(warmup + rounds):
        for label in rotated(labels, first + i):
            x = sample(label)
            if i >= warmup:
                samples[label].append(x)
        if after_round is not None and i >= warmup:
            after_round()
    return samples


def round_ratios(a: list, b: list) -> list:
    """a[r] / b[r] per round, rounds whose b is not positive left out (an inner loop
    timed as a difference of two frame times can come out <= 0 on a tiny frame)."""
    return [x / y for x, y in zip(a, b) if y > 0]


def median_ratio(a: list, b: list) -> float:
    """The median of round_ratios(a, b): the figure a paired timing reports."""
    return statistics.median(round_ratios(a, b))


def per_sample(seconds: Callable[[], float], target_s: float, most: int, floor_s: float = 1e-6) -> int:
    """Frames per timed sample so that one sample lasts about target_s: seconds() (one frame's
    time) once to compile and warm the caches, then once timed; 1 to `most`."""
    seconds()
    return max(1, min(most, math.ceil(target_s / max(seconds(), floor_s))))
