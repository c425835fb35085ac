"""LSPB through N via points by Craig's formulas (多段拋物線與直線混合補間法).

Waypoint ``k`` has time ``tau_k`` and blend acceleration magnitude ``|a_k|``;
``t_djk`` is the duration between waypoints ``j`` and ``k``. Per joint:

* first segment: ``a_1 = sgn(q_2 - q_1) |a_1|``,
  ``t_1 = t_d12 - sqrt(t_d12^2 - 2 (q_2 - q_1) / a_1)``, ``v_12 = (q_2 - q_1) / (t_d12 - t_1 / 2)``;
* last segment: ``a_n = sgn(q_(n-1) - q_n) |a_n|``,
  ``t_n = t_d(n-1)n - sqrt(t_d(n-1)n^2 + 2 (q_n - q_(n-1)) / a_n)``,
  ``v_(n-1)n = (q_n - q_(n-1)) / (t_d(n-1)n - t_n / 2)``;
* interior: ``v_jk = (q_k - q_j) / t_djk``, ``a_k = sgn(v_kl - v_jk) |a_k|``,
  ``t_k = (v_kl - v_jk) / a_k``;
* linear times: ``t_12 = t_d12 - t_1 - t_2 / 2``, ``t_jk = t_djk - t_j / 2 - t_k / 2``,
  ``t_(n-1)n = t_d(n-1)n - t_n - t_(n-1) / 2``.

The first blend starts at ``tau_1``, the last ends at ``tau_n``, the interior
blends are centred on their via times: the motion passes *near* interior via
points, at ``q_k + a_k t_k^2 / 8`` at time ``tau_k``. With ``pass_through``
each interior via point is replaced by two pseudo via points
``q_k -/+ v_k delta_k`` at ``tau_k -/+ delta_k`` (``v_k`` the heuristic via
velocity, ``delta_k`` a quarter of the shorter neighbouring duration): the via
point lies on the straight piece between them and is reached exactly.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import BoundaryCondition, FeasibilityCondition, Promises, ViaPoint
from solvers.errors import Infeasible
from solvers.trajectory._blends import JointPieces, assemble
from solvers.trajectory._ppoly import taylor_shift
from solvers.trajectory.lspb import (
    lspb,
    speed_over_limit,
)
from solvers.trajectory.polynomial import heuristic_velocities
from solvers.trajectory.result import MotionResult

__all__ = ["CraigBlends", "craig_blends", "multi_lspb"]

FloatArray = NDArray[np.float64]

#: A linear time above ``-_ROUNDING * duration`` counts as zero (rounding), not as negative;
#: the blends then overlap by at most that, a velocity jump of ``a`` times it.
_ROUNDING = 1e-14
#: Fraction of the shorter neighbouring duration between a via point and its pseudo points.
PSEUDO_FRACTION = 0.25


@dataclass(frozen=True)
class CraigBlends:
    """Craig's blend schedule of one joint through N >= 3 points."""

    blend_times: FloatArray  # (N,) t_k [s]
    accelerations: FloatArray  # (N,) signed a_k
    velocities: FloatArray  # (N-1,) v_jk of the linear pieces
    linear_times: FloatArray  # (N-1,) t_jk [s]
    end_arguments: tuple[float, float]  # sqrt arguments of the first and last segment [s^2]


@dataclass(frozen=True)
class _Violation:
    """The first reason a schedule does not fit, in words and numbers."""

    segment: int
    what: str
    value: float


def _end_blend(distance: float, duration: float, magnitude: float) -> tuple[float, float]:
    """Blend time of a first/last segment and its sqrt argument ``t_d^2 - 2 |dq| / |a|``."""
    need = 2.0 * abs(distance) / magnitude
    argument = duration**2 - need
    if need == 0.0:
        return 0.0, argument
    # a negative argument is infeasible (reported by the caller); clamp to stay finite
    return min(need / (duration + math.sqrt(max(argument, 0.0))), duration), argument


def craig_blends(
    positions: FloatArray, durations: FloatArray, magnitudes: FloatArray
) -> CraigBlends:
    """Blend times, signed accelerations, linear velocities and times (Craig)."""
    n = positions.size
    first_dq = float(positions[1] - positions[0])
    last_dq = float(positions[-1] - positions[-2])
    t_first, arg_first = _end_blend(first_dq, float(durations[0]), float(magnitudes[0]))
    t_last, arg_last = _end_blend(last_dq, float(durations[-1]), float(magnitudes[-1]))
    velocities = np.diff(positions) / durations
    velocities[0] = first_dq / (durations[0] - 0.5 * t_first)
    velocities[-1] = last_dq / (durations[-1] - 0.5 * t_last)
    blend_times = np.zeros(n)
    accelerations = np.zeros(n)
    blend_times[0], blend_times[-1] = t_first, t_last
    accelerations[0] = math.copysign(magnitudes[0], first_dq) if first_dq else 0.0
    accelerations[-1] = -math.copysign(magnitudes[-1], last_dq) if last_dq else 0.0
    change = np.diff(velocities)  # v_kl - v_jk at the interior points
    blend_times[1:-1] = np.abs(change) / magnitudes[1:-1]
    accelerations[1:-1] = np.sign(change) * magnitudes[1:-1]
    linear = durations - 0.5 * blend_times[:-1] - 0.5 * blend_times[1:]
    linear[0] -= 0.5 * t_first
    linear[-1] -= 0.5 * t_last
    return CraigBlends(blend_times, accelerations, velocities, linear, (arg_first, arg_last))


def _violation(blends: CraigBlends, durations: FloatArray, pass_through: bool) -> _Violation | None:
    """The first condition Craig's schedule breaks, if any."""
    for segment, argument in zip((0, durations.size - 1), blends.end_arguments, strict=True):
        if argument < -_ROUNDING * durations[segment] ** 2:
            return _Violation(segment, "sqrt argument t_d^2 - 2 |dq| / |a|", argument)
    bad = np.flatnonzero(blends.linear_times < -_ROUNDING * durations)
    if bad.size:
        k = int(bad[0])
        return _Violation(k, "linear time", float(blends.linear_times[k]))
    if pass_through:
        # the via point sits mid-way between its two pseudo points: no blend may reach it
        # points: q_0, p_1-, p_1+, p_2-, p_2+, ..., q_n; segment 2k+1 runs p_k- -> p_k+
        half = 0.5 * durations[1::2]
        for side, blend in (
            ("before", blends.blend_times[1:-1:2]),
            ("after", blends.blend_times[2:-1:2]),
        ):
            over = np.flatnonzero(0.5 * blend > half * (1.0 + _ROUNDING))
            if over.size:
                k = int(over[0])
                room = float(half[k] - 0.5 * blend[k])
                return _Violation(2 * k + 1, f"room for the blend {side} via point {k + 1}", room)
    return None


def _minimum_scale(fits: Callable[[float], bool]) -> float:
    """Smallest factor >= 1 that ``fits`` (bisection after doubling; inf if none by 1e30).

    The caller knows ``fits(1)`` is false; the answer always fits.
    """
    low, high = 1.0, 2.0
    while not fits(high):
        low, high = high, 2.0 * high
        if high > 1e30:
            return math.inf
    for _ in range(80):
        mid = 0.5 * (low + high)
        if fits(mid):
            high = mid
        else:
            low = mid
        if high - low <= 1e-12 * high:
            break
    return high


def _grid_span(start: float, end: float, nominal: float) -> float:
    """``end`` moved up by whole ulps until ``end - start >= nominal`` (at most 16)."""
    for _ in range(16):
        if end - start >= nominal:
            break
        end = float(np.nextafter(end, np.inf))
    return end


def _pieces(positions: FloatArray, taus: FloatArray, blends: CraigBlends) -> JointPieces:
    """Parabolas and lines of one joint in time order; empty pieces dropped.

    Each blend's acceleration is its velocity change over its duration as the
    breakpoints hold it (a difference of absolute times, rounded): so the
    velocity is continuous to rounding at both ends however short the blend
    (a 3e-12 s blend at t = 105 s is 200 ulps: with the nominal acceleration
    its end velocity was 0.4% of the change off). A blend that rounding made
    shorter than nominal ends a few ulps later (the line after it starts
    later), so its acceleration never exceeds the nominal one.
    """
    n = positions.size
    t, acc, vel = blends.blend_times, blends.accelerations, blends.velocities
    first_end = _grid_span(float(taus[0]), float(taus[0] + t[0]), float(t[0]))
    first = first_end - float(taus[0])
    starts: list[float] = [float(taus[0])]
    a0 = vel[0] / first if first > 0.0 else acc[0]
    coeffs: list[list[float]] = [[float(positions[0]), 0.0, 0.5 * a0]]
    begin = first_end
    for i in range(n - 1):
        anchor = 1 if i == 0 else i  # the first line runs through q_2, the others through q_i
        value = positions[anchor] + vel[i] * (begin - taus[anchor])
        starts.append(float(begin))
        coeffs.append([float(value), float(vel[i]), 0.0])
        if i < n - 2:
            begin = float(taus[i + 1] - 0.5 * t[i + 1])
            end = _grid_span(begin, float(taus[i + 1] + 0.5 * t[i + 1]), float(t[i + 1]))
            value = positions[anchor] + vel[i] * (begin - taus[anchor])
            span = end - begin
            blend = (vel[i + 1] - vel[i]) / span if span > 0.0 else acc[i + 1]
            starts.append(begin)
            coeffs.append([float(value), float(vel[i]), 0.5 * blend])
            begin = end
    last_start = float(taus[-1] - t[-1])
    last = float(taus[-1]) - last_start  # the stored interval
    if last < t[-1] and last_start > starts[-1]:
        last_start = float(np.nextafter(last_start, -np.inf))  # give the last blend its time
        last = float(taus[-1]) - last_start
    a_last = -vel[n - 2] / last if last > 0.0 else acc[-1]  # from the line's speed to rest
    starts.append(last_start)
    coeffs.append([positions[-1] + 0.5 * a_last * last**2, -a_last * last, 0.5 * a_last])
    ends = [*starts[1:], float(taus[-1])]
    keep = [i for i in range(len(starts)) if ends[i] > starts[i]]
    kept = np.array([coeffs[i] for i in keep], dtype=float)
    # a dropped first piece: the next one takes over from tau_1 (re-expanded, exact)
    kept[0] = taylor_shift(kept[0], float(taus[0]) - starts[keep[0]])
    breaks = np.array([float(taus[0])] + [starts[i] for i in keep[1:]] + [float(taus[-1])])
    return breaks, kept


def _with_pseudo_points(
    waypoints: FloatArray, times: FloatArray, magnitudes: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Replace every interior via point by two pseudo points with it mid-way on their line."""
    n = waypoints.shape[0]
    rest = np.zeros(waypoints.shape[1])
    speeds = heuristic_velocities(waypoints, times, rest, rest)
    durations = np.diff(times)
    points, stamps, accels = [waypoints[0]], [times[0]], [magnitudes[0]]
    for k in range(1, n - 1):
        delta = PSEUDO_FRACTION * min(durations[k - 1], durations[k])
        for sign in (-1.0, 1.0):
            points.append(waypoints[k] + sign * delta * speeds[k])
            stamps.append(times[k] + sign * delta)
            accels.append(magnitudes[k])
    points.append(waypoints[-1])
    stamps.append(times[-1])
    accels.append(magnitudes[-1])
    return np.array(points), np.array(stamps), np.array(accels)


def multi_lspb(
    waypoints: FloatArray,
    times: FloatArray,
    blend_acceleration: FloatArray,
    pass_through: bool = False,
    max_velocity: FloatArray | None = None,
) -> MotionResult:
    """Craig's multi-segment LSPB through ``waypoints`` (N x dof) at ``times`` (N,).

    ``blend_acceleration``: magnitudes per joint (dof,) or per waypoint (N, dof).
    Starts and ends at rest. A linear speed above ``max_velocity`` is refused.
    """
    started = time.perf_counter()
    n, dof = waypoints.shape
    per_point = blend_acceleration.ndim == 2
    magnitudes = blend_acceleration if per_point else np.tile(blend_acceleration, (n, 1))
    if n == 2:
        try:
            return lspb(waypoints, times, magnitudes.min(axis=0), max_velocity)
        except Infeasible as err:
            raise _per_point_terms(err, magnitudes) if per_point else err from None
    points, taus, accels = waypoints, times, magnitudes
    if pass_through:
        points, taus, accels = _with_pseudo_points(waypoints, times, magnitudes)
    durations = np.diff(taus)
    per_joint: list[JointPieces] = []
    schedules: list[CraigBlends] = []
    for j in range(dof):
        blends = craig_blends(points[:, j], durations, accels[:, j])
        problem = _violation(blends, durations, pass_through)
        if problem is not None:
            _refuse(problem, points[:, j], durations, accels[:, j], j, per_point, pass_through)
        schedules.append(blends)
        per_joint.append(_pieces(points[:, j], taus, blends))
    _refuse_fast_lines(schedules, max_velocity, pass_through)
    promises = _promises(waypoints, times, taus, schedules, accels, pass_through)
    if pass_through:
        how = "pseudo via points around each via (passes through them)"
    else:
        how = "passes near the via points"
    return MotionResult(
        trajectory=assemble(per_joint),
        promises=promises,
        formulation=f"multi_lspb: Craig's blends through {n} points, {how} (closed form)",
        solver="closed form",
        timings={"solve": time.perf_counter() - started},
        notes=[
            f"blend times of joint {j}: " + ", ".join(f"{t:.6g}" for t in s.blend_times)
            for j, s in enumerate(schedules)
        ],
    )


def _refuse(
    problem: _Violation,
    positions: FloatArray,
    durations: FloatArray,
    magnitudes: FloatArray,
    joint: int,
    per_point: bool,
    pass_through: bool,
) -> None:
    """Raise :class:`Infeasible` naming the segment, with the smallest fitting accelerations."""

    def fits(scale: float) -> bool:
        blends = craig_blends(positions, durations, magnitudes * scale)
        return _violation(blends, durations, pass_through) is None

    scale = _minimum_scale(fits)
    minimum = (magnitudes * scale).tolist()
    k = problem.segment
    detail = (
        f"{_piece_name(k, pass_through)} ({durations[k]:.6g} s) of joint {joint} "
        f"is too short for its blends: {problem.what} = {problem.value:.6g} < 0; "
        f"the smallest common factor on the blend_acceleration of joint {joint} that fits is "
        f"{scale:.6g} (minimum_acceleration {', '.join(f'{a:.6g}' for a in minimum)})"
    )
    loc: tuple[str | int, ...] = ("durations", k) if not pass_through else ("blend_acceleration",)
    if not pass_through and problem.what.startswith("sqrt"):
        point = 0 if k == 0 else positions.size - 1
        loc = ("blend_acceleration", point, joint) if per_point else ("blend_acceleration", joint)
    extras: dict[str, object] = {
        "joint": joint,
        "segment": k,
        "condition": problem.what,
        "value": problem.value,
        "acceleration_scale": scale,
        "minimum_acceleration": minimum,
    }
    if not pass_through:

        def fits_longer(stretch: float) -> bool:
            longer = durations.copy()
            longer[k] *= stretch
            return _violation(craig_blends(positions, longer, magnitudes), longer, False) is None

        stretch = _minimum_scale(fits_longer)
        if math.isfinite(stretch):
            extras["minimum_duration"] = float(durations[k] * stretch)
            detail += (
                f"; or durations[{k}] = {durations[k] * stretch:.6g} s with the rest unchanged"
            )
    raise Infeasible(detail, loc=loc, extras=extras)


def _promises(
    waypoints: FloatArray,
    times: FloatArray,
    taus: FloatArray,
    schedules: list[CraigBlends],
    magnitudes: FloatArray,
    pass_through: bool,
) -> Promises:
    n = waypoints.shape[0]
    boundary: list[BoundaryCondition] = []
    feasibility: list[FeasibilityCondition] = []
    vias: list[ViaPoint] = []
    durations = np.diff(taus)
    for j, blends in enumerate(schedules):
        for i, derivative in ((0, 0), (n - 1, 0), (0, 1), (n - 1, 1)):
            value = float(waypoints[i, j]) if derivative == 0 else 0.0
            boundary.append(BoundaryCondition(float(times[i]), j, derivative, value))
        for k in range(1, n - 1):
            if pass_through:
                vias.append(ViaPoint(float(times[k]), j, float(waypoints[k, j])))
                continue
            offset = blends.accelerations[k] * blends.blend_times[k] ** 2 / 8.0
            boundary.append(
                BoundaryCondition(
                    float(times[k]),
                    j,
                    0,
                    float(waypoints[k, j] + offset),
                    f"near via {k}: Craig's blend passes a_k t_k^2 / 8 = {offset:.6g} from it",
                )
            )
        for m in range(durations.size):
            feasibility.append(
                FeasibilityCondition(
                    "linear_time",
                    0.0,
                    float(max(blends.linear_times[m], 0.0)),
                    ">=",
                    joint=j,
                    segment=m,
                    note="t_jk >= 0: the blends fit in the segment",
                )
            )
    return Promises(
        boundary=boundary,
        vias=vias,
        continuity_order=1,
        limits={2: magnitudes.max(axis=0)},
        feasibility=feasibility,
    )


def _piece_name(segment: int, pass_through: bool) -> str:
    """A segment of the schedule in the request's terms (pseudo points are not in the request)."""
    if not pass_through:
        return f"segment {segment} (waypoints {segment} -> {segment + 1})"
    if segment % 2:
        return f"the piece through via point {segment // 2 + 1} (between its pseudo points)"
    m = segment // 2
    return f"the part of segment {m} (waypoints {m} -> {m + 1}) outside the pseudo points"


def _refuse_fast_lines(
    schedules: list[CraigBlends], max_velocity: FloatArray | None, pass_through: bool
) -> None:
    """A linear speed above ``limits.velocity`` (the peak speed of Craig's profile) is refused."""
    if max_velocity is None:
        return
    for j, blends in enumerate(schedules):
        over = np.flatnonzero(np.abs(blends.velocities) > max_velocity[j] * (1.0 + 1e-9))
        if over.size:
            k = int(over[0])
            original = k // 2 if pass_through else k
            raise speed_over_limit(
                j,
                original,
                float(abs(blends.velocities[k])),
                float(max_velocity[j]),
                f"runs that fast on the linear part of {_piece_name(k, pass_through)}; "
                f"lengthen durations[{original}]",
            )


def _per_point_terms(err: Infeasible, magnitudes: FloatArray) -> Infeasible:
    """An lspb refusal of ``blend_acceleration[j]`` names the row the request gave (N x dof)."""
    if err.loc[:1] != ("blend_acceleration",) or len(err.loc) != 2:
        return err
    j = int(err.loc[1])
    i = int(np.argmin(magnitudes[:, j]))
    detail = err.detail.replace(f"blend_acceleration[{j}]", f"blend_acceleration[{i}][{j}]")
    return Infeasible(detail, loc=("blend_acceleration", i, j), extras=err.extras)
