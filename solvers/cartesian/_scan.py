"""Walk the whole line with inverse kinematics: workspace boundary and singularities.

The line is sampled densely (``s_j = j / N``); inverse kinematics at every
sample is seeded with the previous solution and keeps its elbow branch. The
walk stops with :class:`Infeasible` at the first sample that is out of reach
or outside the joint limits, whose manipulability ``sqrt(det(J J^T))`` is
below the threshold (the singularity margin), or where a joint jumps (the
solution branch changed: the line passes through a singular region). Every
message says where along the line: the fraction ``s`` and the point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from solvers.budget import Budget
from solvers.cartesian._line import CartesianLine, describe_point
from solvers.errors import Infeasible
from solvers.kinematics import Robot, Task, inverse_kinematics, manipulability, task_jacobian

__all__ = ["LineScan", "default_min_manipulability", "scan_line"]

FloatArray = NDArray[np.float64]

#: Largest joint change between neighbouring scan samples before the walk counts as a jump.
MAX_JOINT_STEP = 0.5


def default_min_manipulability(robot: Robot) -> float:
    """Return the default singularity margin: ``1e-2 R^2`` planar, ``1e-3 R^3`` spatial.

    ``R`` is the reach bound of the arm [m]; the measure has units of m^2 for a
    planar arm and m^3 for a spatial one (its rotation rows are unitless).
    """
    reach = robot.reach()
    return 1e-2 * reach**2 if robot.planar else 1e-3 * reach**3


@dataclass(frozen=True, eq=False)
class LineScan:
    """Joint solutions at dense line samples and their manipulability."""

    s: FloatArray
    q: FloatArray
    manipulability: FloatArray
    ik_methods: tuple[str, ...]

    def nearest(self, s: float) -> FloatArray:
        """The scanned configuration nearest the line parameter ``s`` (an IK seed)."""
        return np.asarray(self.q[int(np.argmin(np.abs(self.s - s)))], dtype=float)


def _where(line: CartesianLine, s: float) -> str:
    return f"at s = {s:.4g} along the line (point {describe_point(line.position(s)[0])})"


def scan_line(
    robot: Robot,
    line: CartesianLine,
    start: FloatArray,
    task: Task,
    min_manipulability: float,
    samples: int,
    budget: Budget | None = None,
) -> LineScan:
    """IK at ``samples + 1`` equally spaced points of the line, checked as described above.

    ``budget``: checked before every IK solve.
    """
    s_values = np.linspace(0.0, 1.0, samples + 1)
    qs = np.empty((samples + 1, robot.dof))
    measure = np.empty(samples + 1)
    qs[0] = start
    methods = {"start"}
    for j in range(samples + 1):
        s = float(s_values[j])
        if j > 0:
            if budget is not None:
                budget.check("scanning the line by inverse kinematics")
            qs[j], method = _solve(robot, line, s, qs[j - 1])
            methods.add(method)
        measure[j] = manipulability(task_jacobian(robot, qs[j], task))[0]
        if measure[j] < min_manipulability:
            raise Infeasible(
                f"the straight line comes too close to a singular configuration "
                f"{_where(line, s)}: manipulability {measure[j]:.3g} is below "
                f"min_manipulability {min_manipulability:.3g}",
                loc=("goal",),
                extras={
                    "s": s,
                    "point": [float(v) for v in line.position(s)[0]],
                    "manipulability": float(measure[j]),
                    "min_manipulability": min_manipulability,
                    "configuration": [float(v) for v in qs[j]],
                },
            )
        if j > 0:
            step = np.abs(qs[j] - qs[j - 1])
            worst = int(np.argmax(step))
            if step[worst] > MAX_JOINT_STEP:
                raise Infeasible(
                    f"the joint motion is not continuous {_where(line, s)}: joint {worst} jumps "
                    f"by {step[worst]:.3g} rad between s = {s_values[j - 1]:.4g} and s = {s:.4g} "
                    f"(more than {MAX_JOINT_STEP} rad); the line passes through a singular region",
                    loc=("goal",),
                    extras={"s": s, "joint": worst, "jump": float(step[worst])},
                )
    return LineScan(s_values, qs, measure, tuple(sorted(methods)))


def _solve(robot: Robot, line: CartesianLine, s: float, seed: FloatArray) -> tuple[FloatArray, str]:
    """IK at line parameter ``s``; out of reach becomes a message that says where."""
    try:
        sol = inverse_kinematics(
            robot,
            line.pose(s),
            seed,
            keep_branch=True,
            label=f"the line point at s = {s:.4g}",
            loc=("goal",),
        )
    except Infeasible as exc:
        raise Infeasible(
            f"the straight line leaves the reachable workspace {_where(line, s)}: {exc.detail}",
            loc=("goal",),
            extras={**exc.extras, "s": s, "point": [float(v) for v in line.position(s)[0]]},
        ) from exc
    return sol.q, sol.method


def scan_samples(line_length: float, rotation: float, segments: int | None) -> int:
    """Number of scan intervals: 1 per 5 mm or 0.01 rad (at least 100, at most 2000).

    With ``segments`` given the count is rounded up to a multiple of it, so the
    via points are scan samples.
    """
    n = max(100, math.ceil(line_length / 0.005), math.ceil(rotation / 0.01))
    n = min(n, 2000)
    if segments:
        n = segments * max(1, math.ceil(n / segments))
    return n
