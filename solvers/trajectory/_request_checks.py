"""Request checks shared by the blend methods (ptp, linear, lspb, multi_lspb).

Each refuses, with a message naming the field, what a method would otherwise
ignore or could only certify falsely: end velocities a rest-to-rest method
does not meet, jerk (or acceleration) limits of a profile whose acceleration
(or velocity) jumps, missing limits of a limit-driven method.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from solvers.errors import InvalidInput

__all__ = ["refuse_motion_at_waypoints", "refuse_unbounded_limit", "require_limits"]

FloatArray = NDArray[np.float64]


def require_limits(
    method: str, max_velocity: FloatArray | None, max_acceleration: FloatArray | None
) -> tuple[FloatArray, FloatArray]:
    """The velocity and acceleration limits a limit-driven method needs, or a clear 422."""
    if max_velocity is None:
        raise _missing_limit(method, "velocity")
    if max_acceleration is None:
        raise _missing_limit(method, "acceleration")
    return max_velocity, max_acceleration


def _missing_limit(method: str, name: str) -> InvalidInput:
    return InvalidInput(
        f"method {method!r} without times needs limits.{name} (one positive value per joint) "
        "to set the duration",
        loc=("limits", name),
    )


def refuse_motion_at_waypoints(
    method: str, velocities: FloatArray | None, accelerations: FloatArray | None, why: str
) -> None:
    """Refuse non-zero ``velocities``/``accelerations``: the method stops (``why``)."""
    for name, values in (("velocities", velocities), ("accelerations", accelerations)):
        if values is None:
            continue
        moving = np.argwhere(np.isfinite(values) & (values != 0.0))
        if moving.size:
            i, j = (int(x) for x in moving[0])
            raise InvalidInput(
                f"{name}[{i}][{j}] = {values[i, j]:g}, but method {method!r} {why}; "
                f"leave {name} null (or 0), or use method 'cubic' / 'quintic'",
                loc=(name, i, j),
            )


def refuse_unbounded_limit(method: str, name: str, limit: FloatArray | None, jumping: str) -> None:
    """Refuse ``limits.<name>``: the method's ``jumping`` quantity jumps, so it is unbounded."""
    if limit is not None:
        raise InvalidInput(
            f"method {method!r} jumps in {jumping} (at its blends or waypoints), so limits.{name} "
            "cannot be met; leave it out, or use a method with continuous "
            f"{jumping}",
            loc=("limits", name),
        )
