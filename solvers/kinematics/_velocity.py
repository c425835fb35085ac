"""Joint velocities from tool velocities through the Jacobian (the course's first via rule).

A tool velocity (twist) of ``m`` entries picks the task rows of the geometric
Jacobian: planar ``[v_x, v_y]`` or ``[v_x, v_y, w_z]``, spatial
``[v_x, v_y, v_z]`` or ``[v_x, v_y, v_z, w_x, w_y, w_z]``. The joint velocity
is ``qdot = J^+ v`` (Moore-Penrose pseudo-inverse: the least-norm solution for
a redundant arm). Near a singularity the pseudo-inverse still applies; at one
(smallest singular value below ``singular_threshold``) or for a tool velocity
the arm cannot produce (``|J qdot - v|`` above 1e-9 relative) the waypoint is
refused with :class:`Infeasible`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from solvers.errors import Infeasible, InvalidInput
from solvers.kinematics._fk import min_singular_value, task_jacobian
from solvers.kinematics._robot import Robot, Task

__all__ = ["joint_velocities_from_tool", "tool_task"]

FloatArray = NDArray[np.float64]

#: Smallest singular value [m/rad] below which a configuration counts as singular.
SINGULAR_THRESHOLD = 1e-6


def tool_task(robot: Robot, size: int, loc: Sequence[str | int]) -> Task:
    """The task rows a tool velocity of ``size`` entries refers to."""
    if size == robot.position_dim:
        return Task.POSITION
    if size == robot.pose_dim:
        return Task.POSE
    raise InvalidInput(
        f"a tool velocity of {robot.name} has {robot.position_dim} (linear) or {robot.pose_dim} "
        f"(linear and angular) entries, got {size}",
        loc=loc,
    )


def joint_velocities_from_tool(
    robot: Robot,
    configurations: FloatArray,
    tool_velocities: FloatArray,
    *,
    singular_threshold: float = SINGULAR_THRESHOLD,
    field: str = "tool_velocities",
) -> FloatArray:
    """``qdot_k = J(q_k)^+ v_k`` for every row ``k``; raises at a singular waypoint."""
    q = np.atleast_2d(np.asarray(configurations, dtype=float))
    twists = np.atleast_2d(np.asarray(tool_velocities, dtype=float))
    task = tool_task(robot, twists.shape[1], (field,))
    jac = task_jacobian(robot, q, task)
    sigma = min_singular_value(jac)
    out = np.zeros_like(q)
    for k in range(q.shape[0]):
        if not np.any(twists[k]):
            continue
        if sigma[k] < singular_threshold:
            raise Infeasible(
                f"waypoint {k} is at a singular configuration (smallest singular value of the "
                f"Jacobian {sigma[k]:.3g} < {singular_threshold:g}): {field}[{k}] cannot be "
                "mapped to joint velocities",
                loc=(field, k),
                extras={"waypoint": k, "min_singular_value": float(sigma[k])},
            )
        out[k] = np.linalg.pinv(jac[k]) @ twists[k]
        residual = float(np.linalg.norm(jac[k] @ out[k] - twists[k]))
        if residual > 1e-9 * max(1.0, float(np.linalg.norm(twists[k]))):
            raise Infeasible(
                f"{field}[{k}] is not a velocity the arm can give its tool at waypoint {k}: the "
                f"nearest it can do misses by {residual:.3g}",
                loc=(field, k),
                extras={"waypoint": k, "residual": residual},
            )
    return out
