"""Samples of a trajectory at a fixed rate (the contract's ``samples``)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from solvers.errors import TooLarge
from solvers.trajectory._ppoly import PiecewisePolynomial

__all__ = ["Samples", "sample", "sample_times"]


@dataclass(frozen=True)
class Samples:
    """Positions, velocities and accelerations at ``t`` (each len(t) x dof)."""

    t: NDArray[np.float64]
    position: NDArray[np.float64]
    velocity: NDArray[np.float64]
    acceleration: NDArray[np.float64]


def sample_times(start: float, end: float, rate: float, max_samples: int) -> NDArray[np.float64]:
    """``start + k / rate`` for every k with the time before ``end``, then ``end`` itself."""
    count = math.floor((end - start) * rate * (1.0 + 1e-12)) + 2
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
    """Position, velocity and acceleration at the contract's sample times (one evaluation)."""
    t = sample_times(trajectory.start_time, trajectory.end_time, rate, max_samples)
    position, velocity, acceleration = trajectory.evaluate_orders(t, (0, 1, 2))
    return Samples(t=t, position=position, velocity=velocity, acceleration=acceleration)
