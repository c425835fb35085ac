"""Samples of a trajectory at a fixed rate (the contract's ``samples``)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from solvers.errors import TooLarge
from solvers.trajectory._ppoly import PiecewisePolynomial

__all__ = [
    "BYTES_PER_NUMBER",
    "SampleCap",
    "answer_bytes",
    "sample",
    "sample_count",
    "sample_times",
]

#: Bytes of JSON one number of an answer may take: the longest shortest round-trip
#: form of a double (``-2.2250738585072014e-308``, 24 characters) and its separator.
BYTES_PER_NUMBER = 25


class SampleCap(int):
    """The most samples of one answer [count], with the most bytes of JSON of its numbers.

    An ``int`` (every caller that caps samples takes one) that also carries
    ``max_bytes``: :func:`sample` refuses, before evaluating anything, an answer
    whose samples and coefficients would take more (:func:`answer_bytes`).
    """

    max_bytes: int | None

    def __new__(cls, samples: int, max_bytes: int | None = None) -> SampleCap:
        """``samples`` [count], ``max_bytes`` [bytes] (None: no byte cap)."""
        cap = super().__new__(cls, samples)
        cap.max_bytes = max_bytes
        return cap

    def __reduce__(self) -> tuple[type[SampleCap], tuple[int, int | None]]:
        """Pickle as its two numbers (it crosses to the planner processes)."""
        return (SampleCap, (int(self), self.max_bytes))


@dataclass(frozen=True)
class Samples:
    """Positions, velocities and accelerations at ``t`` (each len(t) x dof)."""

    t: NDArray[np.float64]
    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    acceleration: NDArray[np.float64]


def sample_count(start: float, end: float, rate: float) -> int:
    """An upper bound of the number of samples :func:`sample_times` gives (at most one over)."""
    return math.floor((end - start) * rate * (1.0 + 1e-12)) + 2


def answer_bytes(samples: int, dof: int, other_numbers: int = 0) -> int:
    """Upper estimate of the JSON bytes of an answer's numbers [bytes].

    ``samples`` rows of ``t`` and of position, velocity and acceleration per
    joint (``1 + 3 dof`` numbers a row), plus ``other_numbers`` (breakpoints,
    coefficients), each at most :data:`BYTES_PER_NUMBER` bytes.
    """
    return (samples * (1 + 3 * dof) + other_numbers) * BYTES_PER_NUMBER


def sample_times(start: float, end: float, rate: float, max_samples: int) -> NDArray[np.float64]:
    """``start + k / rate`` for every k with the time before ``end``, then ``end`` itself."""
    count = sample_count(start, end, rate)
    if count > max_samples:
        raise TooLarge(
            f"sample_rate = {rate:g} Hz over {end - start:g} s gives {count} samples; "
            f"the cap is {max_samples} samples per answer",
            loc=("sample_rate",),
            extras={"limit": max_samples, "samples": count},
        )
    t = np.empty(count)
    np.divide(np.arange(count - 1, dtype=float), rate, out=t[:-1])
    t[:-1] += start
    keep = int(np.searchsorted(t[:-1], end - 1e-9 / rate))  # the times before end (ascending)
    t[keep] = end
    return t[: keep + 1]


def sample(trajectory: PiecewisePolynomial, rate: float, max_samples: int) -> Samples:
    """Evaluate position, velocity and acceleration at the contract's sample times.

    A :class:`SampleCap` with ``max_bytes`` refuses (``TooLarge``, after the
    sample count's own cap and before any evaluation) samples whose answer
    would take more bytes of JSON.
    """
    t = sample_times(trajectory.start_time, trajectory.end_time, rate, max_samples)
    max_bytes = getattr(max_samples, "max_bytes", None)
    if max_bytes is not None:
        _refuse_over_bytes(trajectory, rate, t.size, max_bytes)
    position, velocity, acceleration = trajectory.evaluate_orders(t, (0, 1, 2))
    return Samples(t=t, position=position, velocity=velocity, acceleration=acceleration)


def _refuse_over_bytes(
    trajectory: PiecewisePolynomial, rate: float, count: int, max_bytes: int
) -> None:
    dof = trajectory.dof
    estimate = answer_bytes(count, dof, trajectory.coefficients.size + trajectory.breakpoints.size)
    if estimate > max_bytes:
        raise TooLarge(
            f"sample_rate = {rate:g} Hz over {trajectory.duration:g} s gives {count} samples of "
            f"{dof} joints (t and 3 x {dof} numbers a sample): an answer of up to {estimate} bytes "
            f"of JSON, over the cap of {max_bytes} bytes (max_answer_bytes); lower the rate, or "
            "store the answer and read its /table or /stream",
            loc=("sample_rate",),
            extras={"limit": max_bytes, "estimate": estimate, "samples": count},
        )
