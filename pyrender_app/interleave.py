"""Interleaved timing rounds: every variant once per round, the order rotated by one each round.

The one protocol of every timer in the package (the GL `bench`, the scan-line loops, setups,
operations and frame modes): a slow drift of the machine (another process, the clock, the
cache) then falls on every variant alike instead of on whichever runs first or last, and a
same-round ratio compares neighbours in time.
"""

from __future__ import annotations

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
