"""The course's straight-line algorithm in Cartesian space.

1. The line from the start pose (forward kinematics of ``start``) to the goal
   is split into ``K`` segments: via points at ``s_k = k / K``.
   In ``tolerance`` mode the split is adaptive instead: a segment whose
   joint-space interpolation strays more than ``tolerance`` from the line
   (proven bound, :mod:`solvers.cartesian._deviation`) is halved until none does.
2. Inverse kinematics at every via point, seeded with the previous one (same
   elbow branch); the whole line is walked densely first
   (:func:`scan_line`) against the workspace boundary and singularities.
3. Each segment's duration from the joints' top speeds,
   ``T_k = max_i |q_i(k+1) - q_i(k)| / w_i,max``; the joints move linearly in
   between (or, with ``timing`` ``cubic``/``quintic``, along a C2 spline
   through the via points, slowed uniformly until every limit holds).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from solvers.budget import Budget
from solvers.cartesian._certificate import (
    hand_pose_checks,
    line_checks,
    motion_pieces,
)
from solvers.cartesian._deviation import DeviationReport, MotionPiece, certified_deviation
from solvers.cartesian._line import CartesianLine
from solvers.cartesian._scan import LineScan, scan_line, scan_samples
from solvers.cartesian._timing import joint_timing
from solvers.certificate import DEFAULT_TOLERANCE, CheckResult
from solvers.errors import Infeasible, InvalidInput, TooLarge
from solvers.kinematics import Pose, Robot, Task, inverse_kinematics, rotation_vector, task_of
from solvers.trajectory import CertifiedMotion, MotionResult, certify_motion

__all__ = [
    "StraightLineResult",
    "certify_straight_line",
    "check_start",
    "line_of",
    "plan_straight_line",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class StraightLineResult:
    """The planned motion and what the certificate needs to check it."""

    motion: MotionResult
    line: CartesianLine
    task: Task
    via_s: FloatArray
    via_q: FloatArray
    deviation: DeviationReport
    scan: LineScan
    min_manipulability: float
    timing: str
    tolerance: float | None
    notes: list[str] = field(default_factory=list)


def check_start(robot: Robot, start: FloatArray, loc: str = "start") -> FloatArray:
    """Validate a start configuration: one value per joint, within the position limits."""
    q = np.asarray(start, dtype=float)
    if q.shape != (robot.dof,):
        raise InvalidInput(
            f"{loc} has {q.size} joint values; {robot.name} has {robot.dof} joints",
            loc=(loc,),
        )
    bad = robot.limits.violation(q)
    if bad is not None:
        joint, value, lower, upper = bad
        raise Infeasible(
            f"{loc}[{joint}] = {value:.6g} is outside joint {joint}'s position limits "
            f"[{lower:.6g}, {upper:.6g}]",
            loc=(loc, joint),
        )
    return q


def line_of(robot: Robot, start: FloatArray, goal: Pose) -> tuple[CartesianLine, Task]:
    """Return the line from the hand at ``start`` to ``goal``, and the IK task along it.

    An arm that controls its orientation keeps it: a goal without orientation
    holds the start's orientation along the line.
    """
    orient = robot.can_orient()
    here = Pose.of(robot, start, with_orientation=orient)
    if goal.orientation is None and orient:
        goal = Pose(goal.position, here.orientation)
    task_of(robot, goal)  # an orientation the arm cannot hold is refused here
    task = Task.POSE if orient else Task.POSITION
    return CartesianLine(here, goal), task


def _rotation_angle(line: CartesianLine) -> float:
    a, b = line.start.orientation, line.goal.orientation
    if a is None or b is None:
        return 0.0
    if isinstance(a, float) and isinstance(b, float):
        return abs(b - a)
    return float(np.linalg.norm(rotation_vector(np.asarray(b) @ np.asarray(a).T)))


def _joint_linear_bound(
    robot: Robot, line: CartesianLine, qa: FloatArray, qb: FloatArray, tolerance: float
) -> float:
    """Deviation bound of the joint-linear motion from ``qa`` to ``qb`` (parameter in [0, 1])."""
    delta = qb - qa

    def motion(lam: FloatArray) -> FloatArray:
        return np.asarray(qa + np.asarray(lam)[:, None] * delta, dtype=float)

    piece = MotionPiece(0.0, 1.0, np.abs(delta), np.zeros_like(delta))
    return certified_deviation(robot, line.distance_at, motion, [piece], target=tolerance).bound


def _refine(
    robot: Robot,
    line: CartesianLine,
    scan: LineScan,
    via_s: list[float],
    via_q: list[FloatArray],
    split: list[int],
    max_points: int,
    tolerance: float,
    budget: Budget | None = None,
) -> None:
    """Halve the segments listed in ``split`` (IK at each midpoint, seeded from the scan)."""
    for k in sorted(split, reverse=True):
        if budget is not None:
            budget.check(f"refining the line to tolerance = {tolerance:g} m")
        if len(via_s) >= max_points:
            raise TooLarge(
                f"tolerance = {tolerance:g} m needs more than max_points = {max_points} via "
                "points; raise the tolerance or max_points",
                loc=("tolerance",),
                extras={"max_points": max_points},
            )
        s_mid = 0.5 * (via_s[k] + via_s[k + 1])
        sol = inverse_kinematics(
            robot,
            line.pose(s_mid),
            scan.nearest(s_mid),
            keep_branch=True,
            label=f"the via point at s = {s_mid:.4g}",
        )
        via_s.insert(k + 1, s_mid)
        via_q.insert(k + 1, sol.q)


def _via_points(
    robot: Robot,
    line: CartesianLine,
    scan: LineScan,
    segments: int | None,
    tolerance: float | None,
    max_points: int,
    budget: Budget | None = None,
) -> tuple[list[float], list[FloatArray]]:
    if tolerance is None:
        count = segments or 1
        step = (scan.s.size - 1) // count
        return [float(s) for s in scan.s[::step]], [q for q in scan.q[::step]]
    via_s, via_q = [0.0, 1.0], [scan.q[0], scan.q[-1]]
    while True:
        bounds = []
        for k in range(len(via_s) - 1):
            if budget is not None:
                budget.check(f"bounding the deviation to tolerance = {tolerance:g} m")
            bounds.append(_joint_linear_bound(robot, line, via_q[k], via_q[k + 1], tolerance))
        split = [k for k, b in enumerate(bounds) if b > tolerance]
        if not split:
            return via_s, via_q
        _refine(robot, line, scan, via_s, via_q, split, max_points, tolerance, budget)


def plan_straight_line(
    robot: Robot,
    start: FloatArray,
    goal: Pose,
    *,
    segments: int | None = None,
    tolerance: float | None = None,
    timing: str = "linear",
    min_manipulability: float,
    max_points: int = 512,
    sample_rate: float = 0.0,
    budget: Budget | None = None,
) -> StraightLineResult:
    """Plan the straight-line motion from ``start`` (joints) to ``goal`` (pose).

    ``sample_rate`` [Hz]: with linear timing, segments take whole command periods.
    ``budget``: checked between the IK solves and deviation bounds of the refinement.
    """
    if segments is not None and tolerance is not None:
        raise InvalidInput("give either segments or tolerance, not both", loc=("tolerance",))
    start_q = check_start(robot, start)
    line, task = line_of(robot, start_q, goal)
    rotation = _rotation_angle(line)
    if line.length < 1e-12 and rotation < 1e-12:
        raise InvalidInput("goal equals the start pose: the hand would not move", loc=("goal",))
    # the goal itself first, so that an unreachable goal is named as such
    inverse_kinematics(robot, line.goal, start_q, restarts=4, label="goal", loc=("goal",))
    samples = scan_samples(line.length, rotation, segments if tolerance is None else None)
    scan = scan_line(robot, line, start_q, task, min_manipulability, samples, budget)
    via_s, via_q = _via_points(robot, line, scan, segments, tolerance, max_points, budget)
    notes: list[str] = []
    while True:
        if budget is not None:
            budget.check("timing and bounding the straight line")
        motion = joint_timing(np.asarray(via_q), robot.limits, timing, sample_rate)
        traj = motion.trajectory
        pieces = motion_pieces(traj.breakpoints, traj.coefficients)
        report = certified_deviation(
            robot, line.distance_at, traj.evaluate, pieces, target=tolerance or 0.0
        )
        if tolerance is None or report.bound <= tolerance:
            break
        # A spline strays from the joint-linear path the via points were chosen for.
        split = [
            k
            for k, piece in enumerate(pieces)
            if certified_deviation(
                robot, line.distance_at, traj.evaluate, [piece], target=tolerance
            ).bound
            > tolerance
        ]
        _refine(robot, line, scan, via_s, via_q, split, max_points, tolerance, budget)
        notes.append(f"the spline strayed {report.bound:.3g} m: split {len(split)} segment(s)")
    return StraightLineResult(
        motion=motion,
        line=line,
        task=task,
        via_s=np.asarray(via_s),
        via_q=np.asarray(via_q),
        deviation=report,
        scan=scan,
        min_manipulability=min_manipulability,
        timing=timing,
        tolerance=tolerance,
        notes=notes,
    )


def certify_straight_line(
    robot: Robot,
    result: StraightLineResult,
    *,
    strict: bool = True,
    extra_checks: Sequence[CheckResult] = (),
) -> tuple[CertifiedMotion, DeviationReport]:
    """Certify the joint motion (engine) and the hand's path (here) from the coefficients.

    ``extra_checks``: further lines of the same answer (the scene's clearance proof).
    """
    traj = result.motion.trajectory
    poses = [result.line.pose(float(s)) for s in result.via_s]
    vias = hand_pose_checks(
        robot,
        result.task,
        traj.breakpoints,
        traj.coefficients,
        [float(t) for t in traj.breakpoints],
        poses,
        "via",
        DEFAULT_TOLERANCE,
    )
    along, report = line_checks(
        robot,
        result.task,
        result.line,
        traj.breakpoints,
        traj.coefficients,
        result.tolerance,
        result.min_manipulability,
    )
    certified = certify_motion(
        result.motion, strict=strict, extra_checks=[*vias, *along, *extra_checks]
    )
    return certified, report
