"""Inverse kinematics: closed form for planar 2R/3R arms, numeric for every chain.

Planar 2R (position) and 3R (position and orientation) arms have two elbow
branches, ``q_2 = +-acos((r^2 - l_1^2 - l_2^2) / (2 l_1 l_2))``. Along a path
the solver keeps the branch of the previous configuration (the seed), so a
straight line never flips the elbow; every angle is taken as the ``2 pi``
equivalent nearest the seed that lies within the joint limits.

Other chains use damped least squares (Levenberg-Marquardt on the task error
of :func:`pose_error`, steps clipped to the joint limits, converged when the
largest task error is below ``tolerance``). When that stalls, IPOPT (through
:func:`solvers.backends.nlp.solve_nlp`) minimizes the squared pose error with
the joint limits as bounds, and damped least squares polishes its answer. A
pose no configuration within the limits reaches raises :class:`Infeasible`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from solvers.backends.nlp import solve_nlp
from solvers.errors import Infeasible, InvalidInput
from solvers.kinematics._fk import frames, task_jacobian_of_frames
from solvers.kinematics._pose import Pose, pose_error, pose_error_of_frames
from solvers.kinematics._robot import Robot, Task

__all__ = ["IKSolution", "inverse_kinematics", "task_of"]

FloatArray = NDArray[np.float64]

#: Largest task error [m or rad] of an accepted solution.
IK_TOLERANCE = 1e-12


@dataclass(frozen=True, eq=False)
class IKSolution:
    """A joint configuration that reaches the target, with how it was found."""

    q: FloatArray
    error: float
    method: str
    iterations: int


def task_of(robot: Robot, target: Pose, loc: Sequence[str | int] = ("goal",)) -> Task:
    """Return the task a target asks for; an orientation the arm cannot control is an error."""
    if target.orientation is None:
        return Task.POSITION
    if not robot.can_orient():
        raise InvalidInput(
            f"{robot.name} has {robot.dof} joints; it places the hand's position only and "
            f"cannot also hold an orientation (that needs {robot.pose_dim} joints): "
            "leave goal.orientation out",
            loc=(*loc, "orientation"),
        )
    return Task.POSE


def _nearest_equivalent(angle: float, seed: float, lower: float, upper: float) -> float | None:
    """Return the angle ``angle + 2 pi k`` within ``[lower, upper]`` nearest ``seed``, if any."""
    two_pi = 2.0 * math.pi
    base = angle + two_pi * round((seed - angle) / two_pi)
    candidates = [base + two_pi * k for k in (-1, 0, 1)]
    inside = [c for c in candidates if lower - 1e-12 <= c <= upper + 1e-12]
    if not inside:
        return None
    return min(inside, key=lambda c: abs(c - seed))


def _describe(target: Pose, label: str) -> str:
    return f"{label} ({target.describe()})"


def _planar_branches(
    robot: Robot, wrist: FloatArray, phi: float | None, label: str, loc: Sequence[str | int]
) -> list[FloatArray]:
    """Both elbow solutions of a planar 2R (or the first two links of a 3R)."""
    l1, l2 = robot.joints[0].a, robot.joints[1].a
    r = float(np.hypot(wrist[0], wrist[1]))
    outer, inner = l1 + l2, abs(l1 - l2)
    point = "the wrist point" if phi is not None else "it"
    if r > outer * (1 + 1e-12) or r < inner * (1 - 1e-12):
        bound = f"reaches {outer:.6g} m" if r > outer else f"cannot come closer than {inner:.6g} m"
        raise Infeasible(
            f"{label} is outside the workspace: {point} is {r:.6g} m from the base; "
            f"the arm {bound}",
            loc=loc,
            extras={"distance": r, "reach": outer, "inner_reach": inner},
        )
    c2 = float(np.clip((r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0))
    out = []
    for sign in (1.0, -1.0):
        q2 = sign * math.acos(c2)
        q1 = math.atan2(wrist[1], wrist[0]) - math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2))
        q = [q1, q2]
        if phi is not None:
            q.append(phi - q1 - q2)
        out.append(np.array(q))
    return out


def _analytic_planar(
    robot: Robot,
    target: Pose,
    seed: FloatArray,
    keep_branch: bool,
    label: str,
    loc: Sequence[str | int],
) -> IKSolution:
    phi = None if target.orientation is None else float(target.orientation)
    p = np.asarray(target.position, dtype=float)
    wrist = p if phi is None else p - robot.joints[2].a * np.array([math.cos(phi), math.sin(phi)])
    branches = _planar_branches(robot, wrist, phi, _describe(target, label), loc)
    seed_sign = math.copysign(1.0, math.sin(seed[1])) if abs(math.sin(seed[1])) > 1e-12 else 0.0
    if keep_branch and seed_sign != 0.0:
        branches = [branches[0] if seed_sign > 0 else branches[1]]
    feasible: list[FloatArray] = []
    violations: list[str] = []
    for raw in branches:
        q = np.empty(robot.dof)
        elbow = "elbow-up (q1 > 0)" if raw[1] > 0 else "elbow-down (q1 < 0)"
        for i, angle in enumerate(raw):
            lo, hi = float(robot.limits.lower[i]), float(robot.limits.upper[i])
            value = _nearest_equivalent(float(angle), float(seed[i]), lo, hi)
            if value is None:
                violations.append(
                    f"{elbow}: joint {i} would be {float(angle):.6g} rad (or a multiple of "
                    f"2 pi away), outside its limits [{lo:.6g}, {hi:.6g}]"
                )
                break
            q[i] = value
        else:
            feasible.append(q)
    if not feasible:
        which = "on the elbow branch of the previous configuration " if keep_branch else ""
        raise Infeasible(
            f"{_describe(target, label)} cannot be reached {which}within the joint limits: "
            + "; ".join(violations),
            loc=loc,
        )
    best = min(feasible, key=lambda q: float(np.linalg.norm(q - seed)))
    err = float(np.max(np.abs(pose_error(robot, best, target, task_of(robot, target, loc)))))
    return IKSolution(best, err, "analytic", 0)


def _clip(robot: Robot, q: FloatArray) -> FloatArray:
    return np.asarray(np.clip(q, robot.limits.lower, robot.limits.upper), dtype=float)


def _damped_least_squares(
    robot: Robot, target: Pose, seed: FloatArray, task: Task, tolerance: float, max_iter: int = 200
) -> tuple[FloatArray, float, int]:
    """Levenberg-Marquardt on the task error; returns (q, largest error, iterations).

    Converged: the largest task error is at most ``tolerance``. Stalled (a
    local minimum of the squared error that is not a solution, e.g. a pose out
    of reach or blocked by a joint limit): no step lowers the cost, or five
    steps in a row lower it by less than one part in a million.
    """
    q = _clip(robot, seed)
    at = frames(robot, q)  # the chain at q: its error and its Jacobian
    err = pose_error_of_frames(robot, at, target, task)
    cost = float(err @ err)
    damping = 1e-3
    slow = 0
    for it in range(max_iter):
        if float(np.max(np.abs(err))) <= tolerance:
            return q, float(np.max(np.abs(err))), it
        jac = task_jacobian_of_frames(robot, at, task)[0]
        gram = jac.T @ jac
        rhs = jac.T @ err
        previous = cost
        while damping < 1e8:
            step = np.linalg.solve(gram + damping * np.eye(robot.dof), rhs)
            trial = _clip(robot, q + step)
            trial_at = frames(robot, trial)
            trial_err = pose_error_of_frames(robot, trial_at, target, task)
            trial_cost = float(trial_err @ trial_err)
            if trial_cost < cost:
                q, at, err, cost = trial, trial_at, trial_err, trial_cost
                damping = max(damping / 10.0, 1e-12)
                break
            damping *= 10.0
        if cost >= previous:
            break
        slow = slow + 1 if cost > previous * (1.0 - 1e-6) else 0
        if slow >= 5:
            break
    return q, float(np.max(np.abs(err))), max_iter


def _casadi_pose(robot: Robot, q: ca.SX) -> tuple[ca.SX, ca.SX]:
    """Symbolic hand position and rotation (CasADi) of the chain."""
    if robot.chain is not None:
        return robot.chain.casadi_pose(q)
    t = ca.SX.eye(4)
    for i, joint in enumerate(robot.joints):
        qi = q[i]
        theta = joint.theta if joint.prismatic else qi + joint.theta
        d = qi + joint.d if joint.prismatic else joint.d
        ct, st = ca.cos(theta), ca.sin(theta)
        sa, cal = math.sin(joint.alpha), math.cos(joint.alpha)
        link = ca.vertcat(
            ca.horzcat(ct, -st * cal, st * sa, joint.a * ct),
            ca.horzcat(st, ct * cal, -ct * sa, joint.a * st),
            ca.horzcat(0, sa, cal, d),
            ca.horzcat(0, 0, 0, 1),
        )
        t = ca.mtimes(t, link)
    return t[:3, 3], t[:3, :3]


def _ipopt(
    robot: Robot, target: Pose, seed: FloatArray, task: Task, time_limit: float
) -> FloatArray | None:
    """Least-squares pose error with the joint limits as bounds, solved by IPOPT."""
    q = ca.SX.sym("q", robot.dof)
    position, rotation = _casadi_pose(robot, q)
    k = robot.position_dim
    goal = np.zeros(3)
    goal[:k] = target.position
    diff = position[:k] - goal[:k]
    cost = ca.sumsqr(diff)
    if task is Task.POSE:
        if robot.planar:
            phi = float(target.orientation)  # type: ignore[arg-type]
            cost += ca.sumsqr(rotation[:2, 0] - np.array([math.cos(phi), math.sin(phi)]))
        else:
            cost += ca.sumsqr(rotation - np.asarray(target.orientation))
    result = solve_nlp(
        {"x": q, "f": cost},
        _clip(robot, seed),
        lbx=robot.limits.lower,
        ubx=robot.limits.upper,
        time_limit=time_limit,
        max_iter=500,
        tol=1e-14,
    )
    return result.x if result.found else None


def _restart_seeds(robot: Robot, seed: FloatArray, restarts: int) -> list[FloatArray]:
    seeds = [seed]
    if restarts <= 0:
        return seeds
    lower = np.maximum(robot.limits.lower, -math.pi)
    upper = np.minimum(robot.limits.upper, math.pi)
    seeds.append(0.5 * (lower + upper))
    rng = np.random.default_rng(20261212)
    seeds.extend(rng.uniform(lower, upper) for _ in range(restarts - 1))
    return seeds


def inverse_kinematics(
    robot: Robot,
    target: Pose,
    seed: ArrayLike,
    *,
    keep_branch: bool = False,
    restarts: int = 0,
    tolerance: float = IK_TOLERANCE,
    label: str = "goal",
    loc: Sequence[str | int] = ("goal",),
    time_limit: float = 5.0,
) -> IKSolution:
    """Find a configuration within the joint limits with the hand at ``target``, near ``seed``.

    ``keep_branch``: for planar 2R/3R arms, stay on the elbow branch of ``seed``.
    ``restarts``: for numeric chains, extra deterministic seeds tried after ``seed``.
    ``label``/``loc``: how error messages name the target (``"goal"``, a line point).
    """
    seed_q = np.asarray(seed, dtype=float)
    task = task_of(robot, target, loc)
    scale = max(robot.reach(), 1.0)
    distance = float(np.linalg.norm(target.position))
    if distance > robot.reach() * (1 + 1e-12) + 1e-12:
        raise Infeasible(
            f"{_describe(target, label)} is outside the workspace: it is {distance:.6g} m "
            f"from the base; the arm reaches at most {robot.reach():.6g} m",
            loc=(*loc, "position"),
            extras={"distance": distance, "reach": robot.reach()},
        )
    analytic = robot.planar and (
        (robot.dof == 2 and task is Task.POSITION) or (robot.dof == 3 and task is Task.POSE)
    )
    if analytic:
        return _analytic_planar(robot, target, seed_q, keep_branch, label, loc)
    best_q, best_err = seed_q, math.inf
    iterations = 0
    for start in _restart_seeds(robot, seed_q, restarts):
        for method in ("damped_least_squares", "ipopt+damped_least_squares"):
            begin = (
                start
                if method == "damped_least_squares"
                else _ipopt(robot, target, start, task, time_limit)
            )
            if begin is None:
                continue
            q, err, its = _damped_least_squares(robot, target, begin, task, tolerance * scale)
            iterations += its
            if err <= tolerance * scale:
                return IKSolution(q, err, method, iterations)
            if err < best_err:
                best_q, best_err = q, err
    raise Infeasible(
        f"{_describe(target, label)} cannot be reached within the joint limits: the closest "
        f"configuration found misses it by {best_err:.3g} (largest position [m] / orientation "
        "[rad] error)",
        loc=loc,
        extras={"closest_configuration": [float(v) for v in best_q], "pose_error": best_err},
    )
