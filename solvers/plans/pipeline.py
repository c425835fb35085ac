"""``/v1/plans``: search a path, smooth it as a QP, time it onto the limits, prove the motion.

1. :func:`solvers.paths.plan_path` finds and verifies a path (any method).
2. For a robot that keeps its heading, :func:`smooth_polyline` smooths it
   inside its free corridor (radii from the exact clearance of each piece,
   less the requested clearance and a margin).
3. The engine's ``time_optimal`` method times the smoothed points (a spline
   through them, time-optimal under the limits, bounds exact); if its motion
   misses the clearance, :func:`time_polyline` (a C2 spline stretched exactly
   onto the limits) is tried.
4. :func:`motion_clearance` proves a lower bound of the clearance along the
   continuous motion. If it is below the requested clearance, the margin
   grows and steps 2-4 run again; the last resort is the verified path itself
   timed stop-and-go (rest at every vertex, so the motion stays on its
   straight pieces).

The certificate joins the trajectory's checks (start and goal, knots,
continuity, limits, exact from the polynomial) with the continuous clearance.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import Certificate, CheckResult, certify, combine
from solvers.errors import InvalidInput, VerificationFailed
from solvers.paths import PathProblem, PathResult, path_length, plan_path, start_budget
from solvers.paths.verify import segment_clearances
from solvers.plans.smoothing import simplify_polyline, smooth_polyline
from solvers.plans.timing import (
    CLEARANCE_TOLERANCE,
    REFUTED,
    dedupe_points,
    motion_clearance,
    time_polyline,
)
from solvers.trajectory import MotionResult, TrajectorySpec, plan_trajectory
from solvers.trajectory.parts import DEFAULT_INTERVALS, Limits1D, time_optimal_path
from solvers.trajectory.parts import warm_up_path_timing as warm_up_timing
from solvers.trajectory.polynomial import cubic

__all__ = ["PlanResult", "plan_motion"]

FloatArray = NDArray[np.float64]

#: Fractions of each point's spare clearance kept free of smoothing, tried in turn.
_MARGINS = (0.3, 0.6, 0.9)
#: Share of a smoothed point's spare clearance it may lie off the simplified path.
_SIMPLIFY = 0.25
#: Grid intervals of the time-optimal timing through many points (about; see ``_time_optimal``).
_TIMING_INTERVALS = 1024


@dataclass(frozen=True)
class PlanResult:
    """The searched path, the smoothed one, the timed motion and its certificate."""

    path: PathResult
    smoothed: FloatArray
    motion: MotionResult
    certificate: Certificate
    min_clearance: float
    notes: list[str]
    timings: dict[str, float]


def _stop_and_go(
    points: FloatArray, max_velocity: FloatArray, max_acceleration: FloatArray
) -> MotionResult:
    """Rest-to-rest cubics along each straight piece: the motion never leaves the polyline.

    A rest-to-rest cubic over ``T`` peaks at ``1.5 |dq| / T`` in velocity and
    ``6 |dq| / T^2`` in acceleration, so ``T = max_j max(1.5 |dq_j| / v_j,
    sqrt(6 |dq_j| / a_j))`` meets both limits; every coordinate follows the
    same profile ``3 s^2 - 2 s^3``, so the robot moves along the chord.
    """
    dq = np.abs(np.diff(points, axis=0))
    durations = np.max(
        np.maximum(1.5 * dq / max_velocity, np.sqrt(6.0 * dq / max_acceleration)), axis=1
    )
    durations = np.maximum(durations, 1e-6) * (1.0 + 1e-9)
    times = np.concatenate([[0.0], np.cumsum(durations)])
    rest = np.zeros_like(points)
    motion = cubic(points, times, rest, "given")
    limits = {1: np.asarray(max_velocity, float), 2: np.asarray(max_acceleration, float)}
    return replace(
        motion,
        promises=replace(motion.promises, limits=limits),
        formulation="stop-and-go along the verified path: a rest-to-rest cubic per straight "
        "piece, durations from the limits",
    )


def _time_optimal(
    points: FloatArray, max_velocity: FloatArray, max_acceleration: FloatArray
) -> MotionResult:
    """The engine's time-optimal parameterization through the points (exact limits).

    Through three or more points the path grid has ``32`` intervals per piece
    up to 33 points, then fewer (at least 4) so that it stays near
    :data:`_TIMING_INTERVALS`: the geometric path (the spline) is the same,
    only the timing is a little less tight, and the limits hold exactly as ever.
    """
    if points.shape[0] >= 3:
        limits = [
            Limits1D(float(v), float(a))
            for v, a in zip(max_velocity, max_acceleration, strict=True)
        ]
        per_piece = min(DEFAULT_INTERVALS, _TIMING_INTERVALS // (points.shape[0] - 1))
        return time_optimal_path(points, limits, intervals=max(4, per_piece))
    spec = TrajectorySpec(
        method="time_optimal",
        waypoints=points,
        max_velocity=max_velocity,
        max_acceleration=max_acceleration,
    )
    return plan_trajectory(spec)


def plan_motion(
    problem: PathProblem,
    max_velocity: FloatArray,
    max_acceleration: FloatArray,
    *,
    smooth: bool = True,
    strict: bool = True,
) -> PlanResult:
    """Plan, smooth, time and certify one motion in the plane.

    One :class:`solvers.budget.Budget` (``problem.limits.time_budget``) covers
    the search, the smoothing and the timing; the stop-and-go fallback is not
    charged (it is closed-form).
    """
    started = time.perf_counter()
    dims = problem.start.size
    for name, values in (("velocity", max_velocity), ("acceleration", max_acceleration)):
        if values.size != dims:
            raise InvalidInput(
                f"limits.{name} has {values.size} entries; this plan has {dims} coordinates "
                f"({'x, y, theta' if dims == 3 else 'x, y'})",
                loc=("limits", name),
            )
        bad = np.flatnonzero(~(np.isfinite(values) & (values > 0.0)))
        if bad.size:
            i = int(bad[0])
            raise InvalidInput(
                f"limits.{name}[{i}] = {values[i]!r}: a limit must be finite and positive",
                loc=("limits", name, i),
            )
    warm_up_timing()  # a cold numba compile of the timing passes is not the request's time
    budget = start_budget(problem)
    found = plan_path(problem, budget)
    timings = {"path": time.perf_counter() - started}
    world, robot, required = problem.world, problem.robot, problem.clearance
    weights = np.ones(dims)
    if dims == 3:
        weights[2] = robot.reach
    scale = max(world.bounds[2] - world.bounds[0], world.bounds[3] - world.bounds[1])
    # a piece is free for the smoothing where the clearance check would accept it
    floor = required - CLEARANCE_TOLERANCE * max(1.0, required)
    path = dedupe_points(found.path)
    notes: list[str] = []
    if path.shape[0] < 2:
        raise InvalidInput("start and goal coincide: there is no motion to plan", loc=("goal",))

    def pieces(points: FloatArray) -> FloatArray:
        return segment_clearances(points, world, robot)

    def too_close(positions: FloatArray, below: float) -> tuple[int, float] | None:
        """A sampled configuration keeping less than ``below`` (exact distances), or None."""
        theta = positions[:, 2] if dims == 3 else None
        shapes = robot.footprints(positions[:, 0], positions[:, 1], theta)
        hit = world.distances.closest_within(shapes, below + robot.inflation)
        if hit is None or not hit[1] - robot.inflation < below:
            return None
        return hit[0], hit[1] - robot.inflation

    def attempt(
        points: FloatArray, motion: MotionResult, refute: bool
    ) -> tuple[CheckResult, float]:
        return motion_clearance(
            motion.trajectory,
            pieces,
            required,
            resolution=scale / 2000.0,
            deviation_weights=weights,
            settle=scale * 1e-4,
            refute=too_close if refute else None,
        )

    def spare_per_point(points: FloatArray) -> FloatArray:
        spare = pieces(points) - required
        return np.maximum(np.minimum(np.r_[spare, spare[-1]], np.r_[spare[0], spare]), 0.0)

    def candidates() -> Iterator[tuple[FloatArray, str]]:
        """Smoothed paths (simplified for timing), widest margin first, then the searched one."""
        if smooth and dims == 2 and path.shape[0] > 2:
            spacing = max(path_length(path) / 200.0, scale / 500.0)
            for fraction in _MARGINS:
                budget.check("smoothing the path")
                clock = time.perf_counter()
                keep = 1.0 - fraction

                def free_radius(points: FloatArray, keep: float = keep) -> FloatArray:
                    return spare_per_point(points) * keep

                smoothed = smooth_polyline(
                    path,
                    free_radius,
                    lambda p: pieces(p) >= floor,
                    max_spacing=spacing,
                    margin=0.0,
                )
                dense = dedupe_points(smoothed.points)
                # fewer waypoints for the timing: each dropped point within a quarter of
                # its spare clearance of the new piece (the motion is proven below anyway)
                points = simplify_polyline(dense, _SIMPLIFY * spare_per_point(dense))
                timings["smooth"] = timings.get("smooth", 0.0) + time.perf_counter() - clock
                if points.shape[0] < dense.shape[0]:
                    kept = f"{points.shape[0]} of {dense.shape[0]} points kept"
                    yield points, f"smoothed (margin {fraction:.0%}, {kept})"
                yield dense, f"smoothed (margin {fraction:.0%})"
        yield path, "searched path"

    if dims == 3:
        notes.append("a turning robot's path is timed as searched (no smoothing in theta)")

    chosen: tuple[FloatArray, MotionResult, CheckResult, float, str] | None = None
    for points, label in candidates():
        for timing, timed in (("time-optimal", _time_optimal), ("spline", time_polyline)):
            budget.check("timing the path")
            motion = timed(points, max_velocity, max_acceleration)
            check, bound = attempt(points, motion, True)
            if check.ok:
                chosen = (points, motion, check, bound, f"{label}, {timing}")
                break
            notes.append(
                f"{label}, {timing}: clearance "
                f"{'at most' if (check.note or '').startswith(REFUTED) else 'bound'} "
                f"{bound:.6g} m below {required:g} m; next"
            )
        if chosen is not None:
            break
    if chosen is None:
        motion = _stop_and_go(path, max_velocity, max_acceleration)
        check, bound = attempt(path, motion, False)
        chosen = (path, motion, check, bound, "searched path, stop-and-go")
    points, motion, check, bound, label = chosen
    notes.append(f"timed: {label}")
    traj = motion.trajectory
    trajectory_cert = certify(traj.breakpoints, traj.coefficients, motion.promises)
    certificate = combine(trajectory_cert.tolerance, trajectory_cert.checks, [check])
    timings["total"] = time.perf_counter() - started
    if strict and not certificate.ok:
        first = certificate.failures()[0]
        raise VerificationFailed(
            f"the plan failed its check: {first.kind} {first.quantity}: expected "
            f"{first.expected:.9g}, got {first.actual:.9g}",
            extras={"failed_checks": len(certificate.failures())},
        )
    return PlanResult(found, points, motion, certificate, bound, notes, timings)
