"""A proven upper bound on the hand's distance from a line (or a moving part).

The distance ``g(t, p)`` of the hand ``p`` to a segment, or to a point moving
at constant velocity ``p_0 + v t``, is convex in ``(t, p)`` and 1-Lipschitz in
``p``, so on a time interval ``[a, b]`` of length ``h``

    g(t, p(t)) <= max(g_a, g_b) + |p(t) - lerp(p(a), p(b))|
               <= max(d_a, d_b) + h^2 / 8 * A,

with ``A`` a bound on the hand's acceleration ``|p''|`` on the interval, and
also ``g <= (d_a + d_b) / 2 + h (V + |v|) / 2`` with ``V`` a bound on its speed.
For a serial chain with per-joint reach bounds ``r_i`` (:meth:`Robot.lever_arms`)

    V = sum_i r_i |qdot_i|,
    A = sum_i r_i |qddot_i| + sum_{i,j} 2 max(r_i, r_j) |qdot_i| |qdot_j|,

since ``|dp/dq_i| <= r_i`` and ``|d^2 p / dq_i dq_j| <= 2 max(r_i, r_j)``.
The hand is evaluated by forward kinematics at the interval ends and the
intervals whose bound is too loose are halved until the bound is within 1 %
(plus 1 nm) of the largest distance seen, or below the requested target.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from solvers.kinematics import Robot, hand_pose

__all__ = ["DeviationReport", "DistanceFunction", "MotionPiece", "certified_deviation"]

FloatArray = NDArray[np.float64]

DistanceFunction = Callable[[FloatArray, FloatArray], tuple[FloatArray, FloatArray]]
"""``(times, hand positions) -> (distances [m], line parameters or times of the feet)``."""


@dataclass(frozen=True, eq=False)
class MotionPiece:
    """A time interval [s] of a motion with per-joint bounds on |qdot| and |qddot| on it."""

    start: float
    end: float
    speed: FloatArray
    acceleration: FloatArray


@dataclass(frozen=True)
class DeviationReport:
    """Largest distance of the hand from the line: measured, and proven bound [m]."""

    max_sampled: float
    t: float
    s: float
    bound: float
    evaluations: int
    worst_piece: int


def _hand_bounds(robot: Robot, piece: MotionPiece) -> tuple[float, float]:
    r = robot.lever_arms()
    speed = np.abs(piece.speed)
    pair = 2.0 * np.maximum(r[:, None], r[None, :])
    accel = float(r @ np.abs(piece.acceleration) + speed @ pair @ speed)
    return float(r @ speed), accel


def certified_deviation(
    robot: Robot,
    distance: DistanceFunction,
    motion: Callable[[FloatArray], FloatArray],
    pieces: Sequence[MotionPiece],
    *,
    target: float = 0.0,
    target_speed: float = 0.0,
    initial_per_piece: int = 8,
    max_evaluations: int = 400_000,
) -> DeviationReport:
    """Bound ``distance(t, hand(motion(t)))`` over all ``pieces``.

    ``motion(times)`` returns joint positions ``(N, dof)``; ``target_speed`` is
    the speed [m/s] of what the distance is measured to (0 for a fixed line). Refinement stops when
    every interval's bound is at most ``max(target, 1.01 * max_sampled + 1e-9)``
    or after ``max_evaluations`` forward-kinematics calls; the reported
    ``bound`` is proven either way.
    """
    starts, ends, speeds, accels, owners = [], [], [], [], []
    for k, piece in enumerate(pieces):
        v, a = _hand_bounds(robot, piece)
        grid = np.linspace(piece.start, piece.end, initial_per_piece + 1)
        starts.append(grid[:-1])
        ends.append(grid[1:])
        speeds.append(np.full(initial_per_piece, v + target_speed))
        accels.append(np.full(initial_per_piece, a))
        owners.append(np.full(initial_per_piece, k))
    lo, hi = np.concatenate(starts), np.concatenate(ends)
    speed, accel, owner = np.concatenate(speeds), np.concatenate(accels), np.concatenate(owners)

    def measure(times: FloatArray) -> tuple[FloatArray, FloatArray]:
        position, _ = hand_pose(robot, motion(times))
        return distance(times, position)

    d_lo, s_lo = measure(lo)
    d_hi, s_hi = measure(hi)
    evaluations = 2 * lo.size
    best = int(np.argmax(np.maximum(d_lo, d_hi)))
    max_sampled = float(max(d_lo[best], d_hi[best]))
    t_max = float(lo[best] if d_lo[best] >= d_hi[best] else hi[best])
    s_max = float(s_lo[best] if d_lo[best] >= d_hi[best] else s_hi[best])
    while True:
        h = hi - lo
        bound = np.minimum(
            np.maximum(d_lo, d_hi) + h * h / 8.0 * accel, 0.5 * (d_lo + d_hi) + 0.5 * h * speed
        )
        threshold = max(target, 1.01 * max_sampled + 1e-9)
        loose = bound > threshold
        if not np.any(loose) or evaluations >= max_evaluations:
            break
        mid = 0.5 * (lo[loose] + hi[loose])
        d_mid, s_mid = measure(mid)
        evaluations += mid.size
        k = int(np.argmax(d_mid))
        if d_mid[k] > max_sampled:
            max_sampled, t_max, s_max = float(d_mid[k]), float(mid[k]), float(s_mid[k])
        keep = ~loose
        lo = np.concatenate([lo[keep], lo[loose], mid])
        hi = np.concatenate([hi[keep], mid, hi[loose]])
        d_lo = np.concatenate([d_lo[keep], d_lo[loose], d_mid])
        d_hi = np.concatenate([d_hi[keep], d_mid, d_hi[loose]])
        speed = np.concatenate([speed[keep], speed[loose], speed[loose]])
        accel = np.concatenate([accel[keep], accel[loose], accel[loose]])
        owner = np.concatenate([owner[keep], owner[loose], owner[loose]])
    worst = int(np.argmax(bound))
    return DeviationReport(
        max_sampled=max_sampled,
        t=t_max,
        s=s_max,
        bound=max(float(bound[worst]), max_sampled),
        evaluations=evaluations,
        worst_piece=int(owner[worst]),
    )
