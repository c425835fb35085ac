"""Time-optimal 1-D profiles between two states (here at zero boundary accelerations).

Every profile is ``ramp(v0 -> vc)``, a cruise at ``vc`` for ``tc >= 0``, and
``ramp(vc -> vf)``. A ramp is the fastest change of velocity from rest
acceleration to rest acceleration:

- acceleration limit ``a`` only: one phase of constant acceleration, ``|dv| / a``;
- with a jerk limit ``j``: jerk ``+j, 0, -j`` (``a`` reached when ``|dv| >= a^2 / j``,
  time ``|dv| / a + a / j``) or ``+j, -j`` (time ``2 sqrt(|dv| / j)``).

Its acceleration is symmetric in time, so it covers ``(v_from + v_to) / 2 * time``.
The seven-phase double-S (and the trapezoid/triangle) is this family; the
minimum time is the best of cruising at ``+-v_max`` and of no cruise at a
root of ``ramp distance(vc) = distance``. A fixed duration ``T`` is met by the
cruise speed ``vc`` at which the family takes exactly ``T``.

The arithmetic is compiled (:mod:`solvers.trajectory._profile_kernel`); this
module is its scalar Python face: one joint's limits and profile as objects.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from solvers.trajectory import _profile_kernel as kernel

__all__ = ["Limits1D", "Profile", "fixed_time_profile", "minimum_time_profile"]

FloatArray = NDArray[np.float64]

#: (duration [s], acceleration at the phase start [unit/s^2], jerk [unit/s^3])
Phase = tuple[float, float, float]


@dataclass(frozen=True)
class Limits1D:
    """Magnitude limits of one joint; ``jerk = inf`` means acceleration-limited only."""

    velocity: float
    acceleration: float
    jerk: float = math.inf


@dataclass(frozen=True)
class Profile:
    """A 1-D motion of constant-jerk phases from ``start_position``/``start_velocity``."""

    start_position: float
    start_velocity: float
    phases: tuple[Phase, ...]

    @property
    def duration(self) -> float:
        """Total time [s]."""
        return float(sum(p[0] for p in self.phases))

    def pieces(self, start_time: float = 0.0) -> tuple[FloatArray, FloatArray]:
        """Breakpoints (P+1,) and cubic coefficients (P, 4) in local time, ascending powers."""
        if self.duration <= 0.0:
            raise ValueError("a profile of zero duration has no pieces")
        table = np.zeros((1, kernel.MAX_PHASES, 3))
        if self.phases:
            table[0, : len(self.phases)] = self.phases
        p, v = self.start_position, self.start_velocity
        for h, a, j in self.phases:  # the end state, to integrate back from
            p, v = p + h * (v + h * (a / 2.0 + h * j / 6.0)), v + h * (a + h * j / 2.0)
        zero = np.zeros(1)
        breaks, coefficients = kernel.stack_states(
            np.array([self.start_position]),
            np.array([p]),
            np.array([self.start_velocity]),
            np.array([v]),
            zero,
            zero,
            table,
            np.array([len(self.phases)], dtype=np.int64),
            np.array([self.duration]),
            start_time,
            any(phase[2] != 0.0 for phase in self.phases),
        )
        return breaks, coefficients[:, 0, :]


def _profile(start: float, v0: float, table: FloatArray, count: int) -> Profile:
    return Profile(start, v0, tuple((float(h), float(a), float(j)) for h, a, j in table[:count]))


def minimum_time_profile(
    limits: Limits1D, start: float, goal: float, v0: float = 0.0, vf: float = 0.0
) -> Profile:
    """Fastest motion ``(start, v0) -> (goal, vf)`` within ``limits`` (zero end accelerations).

    ``|v0|`` and ``|vf|`` must not exceed ``limits.velocity`` (the caller checks).
    """
    table = np.zeros((kernel.MAX_PHASES, 3))
    count = kernel.minimum_time_phases(
        table, start, goal, v0, vf, limits.velocity, limits.acceleration, limits.jerk
    )
    return _profile(start, v0, table, count)


def fixed_time_profile(
    limits: Limits1D,
    start: float,
    goal: float,
    duration: float,
    v0: float = 0.0,
    vf: float = 0.0,
) -> Profile | None:
    """A motion of exactly ``duration`` [s] in the same family, or None when none exists.

    The cruise speed is re-solved (not a uniform slow-down): the ramps stay as
    fast as the limits allow and the cruise is slower and longer.
    """
    table = np.zeros((kernel.MAX_PHASES, 3))
    count = kernel.fixed_time_phases(
        table, start, goal, duration, v0, vf, limits.velocity, limits.acceleration, limits.jerk
    )
    return None if count < 0 else _profile(start, v0, table, count)
