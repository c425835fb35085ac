"""Wire models of the setpoint table of a stored trajectory."""

from __future__ import annotations

from pydantic import Field

from schemas.trajectories import Samples

__all__ = ["MAX_SETPOINT_RATE", "SetpointTable"]

#: Highest setpoint rate accepted by ``/table`` and ``/stream`` [Hz].
MAX_SETPOINT_RATE = 1.0e5


class SetpointTable(Samples):
    """Setpoints of a stored trajectory at ``t_0 + k / rate``, with ``t_M`` the last row."""

    id: str = Field(description="the stored trajectory")
    rate: float = Field(description="setpoints per second [Hz]")
    dof: int
