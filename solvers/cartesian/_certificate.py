"""Hand checks of a Cartesian answer, recomputed from the returned coefficients.

The joint polynomials are evaluated here with a power-basis product of our
own (not the planner's Horner evaluation); the hand by forward kinematics
(itself checked in the tests against a product-of-exponentials model). The
checks join the engine's joint-space certificate (boundary, continuity,
exact velocity/acceleration/position limits).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from solvers.cartesian._deviation import DeviationReport, MotionPiece, certified_deviation
from solvers.cartesian._line import CartesianLine
from solvers.certificate import CheckResult
from solvers.kinematics import (
    Pose,
    Robot,
    Task,
    hand_pose,
    manipulability,
    rotation_vector,
    task_jacobian,
    tool_task,
    wrap_angle,
)
from solvers.trajectory import PiecewisePolynomial

__all__ = [
    "evaluate_joints",
    "hand_pose_checks",
    "line_checks",
    "motion_pieces",
    "orientation_deviation",
    "tool_velocity_checks",
]

FloatArray = NDArray[np.float64]


def evaluate_joints(
    breakpoints: FloatArray, coefficients: FloatArray, times: FloatArray, derivative: int = 0
) -> FloatArray:
    """Joint values (or a derivative) at ``times``: shape ``(N, dof)``, power basis."""
    t = np.atleast_1d(np.asarray(times, dtype=float))
    m = np.clip(np.searchsorted(breakpoints, t, side="right") - 1, 0, breakpoints.size - 2)
    tau = t - breakpoints[m]
    order = coefficients.shape[2]
    powers = np.arange(order)
    factor = np.ones(order)
    for k in range(derivative):
        factor = factor * np.clip(powers - k, 0, None)
    shifted = np.clip(powers - derivative, 0, None)
    basis = np.where(powers >= derivative, factor * tau[:, None] ** shifted, 0.0)
    return np.asarray(np.einsum("nk,njk->nj", basis, coefficients[m]), dtype=float)


def motion_pieces(breakpoints: FloatArray, coefficients: FloatArray) -> list[MotionPiece]:
    """Per segment, the exact largest |qdot| and |qddot| of every joint."""
    pieces = []
    for m in range(breakpoints.size - 1):
        one = PiecewisePolynomial(breakpoints[m : m + 2], coefficients[m : m + 1])
        speed, _ = one.max_abs(1)
        accel, _ = one.max_abs(2)
        pieces.append(MotionPiece(float(breakpoints[m]), float(breakpoints[m + 1]), speed, accel))
    return pieces


def _orientation_error(robot: Robot, actual: float | FloatArray, wanted: Pose) -> float:
    if robot.planar:
        return abs(float(wrap_angle(float(wanted.orientation) - float(actual))))  # type: ignore[arg-type]
    rel = np.asarray(wanted.orientation) @ np.asarray(actual).T
    return float(np.linalg.norm(rotation_vector(rel)))


def hand_pose_checks(
    robot: Robot,
    task: Task,
    breakpoints: FloatArray,
    coefficients: FloatArray,
    times: Sequence[float],
    poses: Sequence[Pose],
    kind: str,
    tolerance: float,
    labels: Sequence[int | None] | None = None,
) -> list[CheckResult]:
    """``hand(q(t_k)) == pose_k``: position error [m] and orientation error [rad] per time."""
    q = evaluate_joints(breakpoints, coefficients, np.asarray(times, dtype=float))
    positions, orientations = hand_pose(robot, q)
    checks = []
    for k, (t, pose) in enumerate(zip(times, poses, strict=True)):
        segment = labels[k] if labels is not None else k
        err = float(np.linalg.norm(positions[k] - pose.position))
        scale = max(1.0, float(np.linalg.norm(pose.position)))
        checks.append(
            CheckResult(
                kind,
                "hand_position",
                0.0,
                err,
                err,
                math.isfinite(err) and err <= tolerance * scale,
                t=float(t),
                segment=segment,
                note="distance [m] of the hand (FK of the returned polynomial) from the pose",
                tolerance=tolerance * scale,
                scale=scale,
            )
        )
        if task is Task.POSE and pose.orientation is not None:
            angle = _orientation_error(robot, orientations[k], pose)
            checks.append(
                CheckResult(
                    kind,
                    "hand_orientation",
                    0.0,
                    angle,
                    angle,
                    math.isfinite(angle) and angle <= tolerance,
                    t=float(t),
                    segment=segment,
                    note="rotation angle [rad] between the hand's and the wanted orientation",
                    tolerance=tolerance,
                    scale=1.0,
                )
            )
    return checks


def line_checks(
    robot: Robot,
    task: Task,
    line: CartesianLine,
    breakpoints: FloatArray,
    coefficients: FloatArray,
    tolerance: float | None,
    min_manipulability: float,
) -> tuple[list[CheckResult], DeviationReport]:
    """Largest distance from the line (proven bound) and the smallest manipulability."""

    def motion(times: FloatArray) -> FloatArray:
        return evaluate_joints(breakpoints, coefficients, times)

    report = certified_deviation(
        robot,
        line.distance_at,
        motion,
        motion_pieces(breakpoints, coefficients),
        target=tolerance or 0.0,
    )
    where = (
        f"measured {report.max_sampled:.3g} m at t = {report.t:.6g} s (s = {report.s:.4g}); "
        f"proven bound {report.bound:.3g} m from FK at {report.evaluations} times and the "
        "hand's acceleration bound"
    )
    if tolerance is not None:
        deviation = CheckResult(
            "feasibility",
            "cartesian_deviation",
            tolerance,
            report.bound,
            max(0.0, report.bound - tolerance),
            report.bound <= tolerance,
            t=report.t,
            note=f"largest distance of the hand from the line <= tolerance: {where}",
            tolerance=0.0,
            scale=tolerance,
        )
    else:
        deviation = CheckResult(
            "feasibility",
            "cartesian_deviation",
            report.bound,
            report.max_sampled,
            0.0,
            report.max_sampled <= report.bound,
            t=report.t,
            note=f"no tolerance requested, reported for information: {where}",
            tolerance=0.0,
            scale=report.bound,
        )
    dense = np.linspace(float(breakpoints[0]), float(breakpoints[-1]), 20 * breakpoints.size + 1)
    measure = manipulability(task_jacobian(robot, motion(dense), task))
    k = int(np.argmin(measure))
    manip = CheckResult(
        "feasibility",
        "manipulability",
        min_manipulability,
        float(measure[k]),
        max(0.0, min_manipulability - float(measure[k])),
        float(measure[k]) >= min_manipulability,
        t=float(dense[k]),
        note=f"smallest sqrt(det(J J^T)) over {dense.size} evenly spaced times (sampled)",
        tolerance=0.0,
        scale=min_manipulability,
    )
    return [deviation, manip], report


def orientation_deviation(
    robot: Robot,
    line: CartesianLine,
    breakpoints: FloatArray,
    coefficients: FloatArray,
    per_segment: int = 50,
) -> tuple[float, float] | None:
    """Largest angle [rad] between the hand's and the line's orientation, and its time.

    Measured (not bounded) at ``per_segment`` evenly spaced times of every
    segment: the line's orientation is taken at the foot ``s`` of the hand's
    position on the line. ``None`` when the line carries no orientation.
    """
    if line.start.orientation is None or line.goal.orientation is None:
        return None
    times = np.concatenate(
        [np.linspace(a, b, per_segment, endpoint=False) for a, b in itertools.pairwise(breakpoints)]
        + [breakpoints[-1:]]
    )
    positions, orientations = hand_pose(robot, evaluate_joints(breakpoints, coefficients, times))
    _, feet = line.distance(positions)
    angles = np.array(
        [
            _orientation_error(robot, orientations[k], line.pose(float(feet[k])))
            for k in range(times.size)
        ]
    )
    k = int(np.argmax(angles))
    return float(angles[k]), float(times[k])


def tool_velocity_checks(
    robot: Robot,
    breakpoints: FloatArray,
    coefficients: FloatArray,
    times: Sequence[float],
    tool_velocities: FloatArray,
    tolerance: float,
) -> list[CheckResult]:
    """Check ``J(q(t_k)) qdot(t_k) == v_k``, the tool's velocity at every waypoint."""
    t = np.asarray(times, dtype=float)
    q = evaluate_joints(breakpoints, coefficients, t)
    qdot = evaluate_joints(breakpoints, coefficients, t, derivative=1)
    task = tool_task(robot, tool_velocities.shape[1], ("tool_velocities",))
    twists = np.einsum("nij,nj->ni", task_jacobian(robot, q, task), qdot)
    checks = []
    for k in range(t.size):
        err = float(np.linalg.norm(twists[k] - tool_velocities[k]))
        scale = max(1.0, float(np.linalg.norm(tool_velocities[k])))
        checks.append(
            CheckResult(
                "boundary" if k in (0, t.size - 1) else "via",
                "tool_velocity",
                0.0,
                err,
                err,
                math.isfinite(err) and err <= tolerance * scale,
                t=float(t[k]),
                segment=k,
                note="|J(q) qdot - tool velocity| at the waypoint, from the polynomial",
                tolerance=tolerance * scale,
                scale=scale,
            )
        )
    return checks
