"""Timing helpers the benchmark modules share: medians, and two calls in alternation."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

__all__ = ["alternating", "median_time"]


def median_time(fn: Callable[[], object], repeats: int, *, warm: bool = False) -> float:
    """Median seconds of ``repeats`` calls of ``fn`` (after one untimed call if ``warm``)."""
    if warm:
        fn()
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


def alternating(
    first: Callable[[], object],
    second: Callable[[], object],
    repeats: int,
    *,
    warm: bool = False,
) -> tuple[float, float]:
    """Median seconds of ``first`` and ``second`` called in alternation (the same load on both).

    ``warm``: one untimed call of each first.
    """
    if warm:
        first()
        second()
    one, two = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        first()
        middle = time.perf_counter()
        second()
        one.append(middle - start)
        two.append(time.perf_counter() - middle)
    return statistics.median(one), statistics.median(two)
