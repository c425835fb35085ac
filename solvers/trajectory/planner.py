"""One way down for joint-space requests: :func:`solve` plans, certifies and samples.

The service's adapter turns a request into a :class:`TrajectorySpec` of plain
numpy arrays and makes one call, :func:`solve`: it refuses fields the method
does not read (:func:`solvers.trajectory.registry.refuse_unused_fields`),
turns tool twists into via velocities, plans with the registered method
(:func:`plan_trajectory`: the request's limits join the promises, and a
fixed-time answer that breaks one is refused with the smallest feasible
stretch), certifies (:func:`solvers.trajectory.result.certify_motion`, the one
"certify or refuse" step) and samples.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import DEFAULT_TOLERANCE, CheckResult
from solvers.errors import Infeasible, InvalidInput
from solvers.trajectory.registry import (
    LIMIT_DRIVEN,
    TRAJECTORY_METHODS,
    given_fields,
    refuse_unused_fields,
)
from solvers.trajectory.result import CertifiedMotion, MotionResult, certify_motion
from solvers.trajectory.spec import ToolVelocities, TrajectorySpec

__all__ = ["TrajectorySpec", "plan_trajectory", "solve"]

FloatArray = NDArray[np.float64]


def solve(spec: TrajectorySpec, *, max_samples: int, strict: bool = True) -> CertifiedMotion:
    """Plan, certify and sample ``spec`` (samples at ``spec.sample_rate``, none for 0).

    Raises :class:`InvalidInput` for a field the method does not read, the
    method's own refusals, and :class:`VerificationFailed` when ``strict`` and
    the certificate fails.
    """
    tool_checks: list[CheckResult] = []
    if spec.tool is not None:
        spec = _with_tool_velocities(spec, spec.tool)
    motion = plan_trajectory(spec)
    if spec.budget is not None:
        spec.budget.check(f"planning the {spec.method} trajectory")
    if spec.tool is not None:
        tool_checks = _tool_velocity_checks(spec, spec.tool, motion)
    certified = certify_motion(motion, strict=strict, extra_checks=tool_checks)
    return certified.sampled(spec.sample_rate, max_samples)


def _with_tool_velocities(spec: TrajectorySpec, tool: ToolVelocities) -> TrajectorySpec:
    """``via_velocities = cartesian``: the joint velocities of the tool's twists."""
    from solvers.kinematics import joint_velocities_from_tool

    if spec.dof != tool.robot.dof:
        raise InvalidInput(
            f"waypoints have {spec.dof} joints; {tool.robot.name} has {tool.robot.dof}",
            loc=("waypoints",),
        )
    velocities = joint_velocities_from_tool(tool.robot, spec.waypoints, tool.twists)
    return replace(spec, velocities=velocities, via_velocities="given")


def _tool_velocity_checks(
    spec: TrajectorySpec, tool: ToolVelocities, motion: MotionResult
) -> list[CheckResult]:
    """The tool's velocity at every waypoint, recomputed on the answer."""
    from solvers.cartesian import tool_velocity_checks

    traj = motion.trajectory
    times = [float(t) for t in spec.absolute_times()]
    return tool_velocity_checks(
        tool.robot, traj.breakpoints, traj.coefficients, times, tool.twists, DEFAULT_TOLERANCE
    )


def plan_trajectory(spec: TrajectorySpec) -> MotionResult:
    """Plan ``spec`` with its method and attach the request's limits to the promises.

    A field the method does not read is refused first (``refuse_unused_fields``).
    """
    info = TRAJECTORY_METHODS.info(spec.method)
    refuse_unused_fields(spec.method, given_fields(spec))
    result = info.plan(spec)
    limits = dict(result.promises.limits)
    for d in (1, 2, 3):
        bound = spec.limit(d)
        if bound is not None and d not in limits:
            limits[d] = np.asarray(bound, dtype=float)
    if not info.has(LIMIT_DRIVEN):
        _refuse_broken_limits(result, limits, spec.method)
    if limits.keys() == result.promises.limits.keys():
        return result
    return replace(result, promises=replace(result.promises, limits=limits))


def _stretch_needed(peak: float, bound: float, derivative: int) -> float:
    return (peak / bound) ** (1.0 / derivative)


def _refuse_unbounded_limits(
    result: MotionResult, limits: dict[int, FloatArray], method: str
) -> None:
    """A limit on the d-th derivative needs derivatives below d continuous at every knot."""
    traj = result.trajectory
    if traj.segments < 2:
        return
    knots = traj.breakpoints[1:-1]
    h = np.diff(traj.breakpoints)[:-1]
    powers = h[:, None] ** np.arange(traj.order)[None, :]
    for d in sorted(limits):
        if not np.any(np.isfinite(limits[d])):
            continue
        for lower in range(d):
            coefficients = traj.derivative(lower).coefficients
            left = coefficients[:-1]
            left_values = np.einsum("mjk,mk->mj", left, powers)
            right_values = coefficients[1:, :, 0]
            gaps = np.abs(left_values - right_values)
            scale = np.maximum(1.0, np.maximum(np.abs(left_values), np.abs(right_values)))
            # a jump below 1e-9 of the terms the left value is computed from is rounding
            scale = np.maximum(scale, np.einsum("mjk,mk->mj", np.abs(left), powers))
            bad = np.argwhere(gaps > 1e-9 * scale)
            for m, j in bad:
                if not math.isfinite(float(limits[d][j])):
                    continue
                names = ("position", "velocity", "acceleration", "jerk")
                raise Infeasible(
                    f"limits.{names[d]}[{j}] cannot hold for method {method}: "
                    f"the {names[lower]} of joint {j} jumps by {gaps[m, j]:.6g} at "
                    f"t = {knots[m]:.6g} s, so its {names[d]} is unbounded there; choose a "
                    "method with continuous derivatives up to that order (e.g. quintic with "
                    "continuous_acceleration, or min_jerk)",
                    loc=("limits", names[d], int(j)),
                    extras={"joint": int(j), "quantity": names[d], "time": float(knots[m])},
                )


def _refuse_broken_limits(result: MotionResult, limits: dict[int, FloatArray], method: str) -> None:
    """A fixed-time answer over a requested limit is infeasible: say by how much."""
    traj = result.trajectory
    _refuse_unbounded_limits(result, limits, method)
    worst: tuple[float, int, int, float, float] | None = None
    for d, bound in limits.items():
        peaks, _ = traj.max_abs(d)
        for j in range(traj.dof):
            b = float(bound[j])
            if math.isfinite(b) and peaks[j] > b * (1.0 + 1e-9) + 1e-12:
                stretch = _stretch_needed(float(peaks[j]), b, d)
                if worst is None or stretch > worst[0]:
                    worst = (stretch, d, j, float(peaks[j]), b)
    if worst is None:
        return
    stretch, d, j, peak, limit_value = worst
    name = {1: "velocity", 2: "acceleration", 3: "jerk"}[d]
    detail = (
        f"joint {j} reaches |{name}| = {peak:.6g} > limits.{name}[{j}] = {limit_value:.6g} "
        "with the given times"
    )
    extras: dict[str, object] = {"joint": j, "quantity": name, "peak": peak, "limit": limit_value}
    # Stretching time by s scales the d-th derivative by s^-d only when every
    # boundary derivative the request set is zero (rest); only then is it a bound.
    at_rest = all(bc.value == 0.0 for bc in result.promises.boundary if bc.derivative > 0)
    if at_rest:
        minimum = traj.duration * stretch
        detail += (
            f"; every duration must grow by a factor of at least {stretch:.6g} "
            f"(total duration >= {minimum:.6g} s)"
        )
        extras.update(minimum_duration=minimum, stretch_factor=stretch)
    raise Infeasible(detail, loc=("limits", name, j), extras=extras)
