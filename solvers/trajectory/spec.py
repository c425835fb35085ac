"""A joint-space request in plain numbers: what the service hands to :func:`solve`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from solvers.budget import Budget
from solvers.trajectory.inputs import resolve_times

if TYPE_CHECKING:
    from solvers.kinematics import Robot

__all__ = ["ToolVelocities", "TrajectorySpec"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ToolVelocities:
    """Via velocities given as the tool's twist at every waypoint (``via_velocities = cartesian``).

    ``twists`` (N x task dimension) [m/s, rad/s], NaN rows = rest at the ends;
    the joint velocities follow through the Jacobian of ``robot``, and the
    certificate checks the tool's velocity again on the answer.
    """

    robot: Robot
    twists: FloatArray


@dataclass(frozen=True)
class TrajectorySpec:
    """A joint-space request in plain numbers (NaN = not given).

    ``given``: the request fields the client set (wire names, ``None`` values
    excluded); :func:`solvers.trajectory.solve` refuses those the method does
    not declare (:mod:`solvers.trajectory.registry`). ``budget``: the request's
    wall-clock budget; methods with an iterative solve check it as they go.
    """

    method: str
    waypoints: FloatArray  # (N, dof)
    times: FloatArray | None = None  # (N,) absolute [s]
    durations: FloatArray | None = None  # (N-1,) [s]
    velocities: FloatArray | None = None  # (N, dof), NaN = free
    accelerations: FloatArray | None = None  # (N, dof), NaN = free
    via_velocities: str = "heuristic"
    blend_acceleration: FloatArray | None = None  # (dof,) or (N, dof)
    max_velocity: FloatArray | None = None  # (dof,)
    max_acceleration: FloatArray | None = None  # (dof,)
    max_jerk: FloatArray | None = None  # (dof,)
    sync: str = "time"
    pass_through: bool = False
    sample_rate: float = 0.0
    options: dict[str, object] = field(default_factory=dict)
    tool: ToolVelocities | None = None
    given: frozenset[str] = frozenset()
    budget: Budget | None = None

    @property
    def dof(self) -> int:
        """Degrees of freedom."""
        return int(self.waypoints.shape[1])

    def limit(self, derivative: int) -> FloatArray | None:
        """The request's bound on |d^derivative q / dt^derivative| per joint, if any."""
        return {1: self.max_velocity, 2: self.max_acceleration, 3: self.max_jerk}.get(derivative)

    def absolute_times(self) -> FloatArray:
        """Waypoint times from ``times`` or ``durations``."""
        return resolve_times(self.waypoints.shape[0], self.times, self.durations)
