"""Wire models of the setpoint table and stream of a stored trajectory."""

from __future__ import annotations

from pydantic import BaseModel, Field

from schemas.trajectories import Samples

__all__ = [
    "MAX_SETPOINT_RATE",
    "Duration",
    "Header",
    "JointTrajectory",
    "JointTrajectoryPoint",
    "SetpointEvent",
    "SetpointTable",
    "StreamEnd",
]

#: Highest setpoint rate accepted by ``/table`` and ``/stream`` [Hz].
MAX_SETPOINT_RATE = 1.0e5


class SetpointTable(Samples):
    """Setpoints of a stored trajectory at ``t_0 + k / rate``, with ``t_M`` the last row."""

    id: str = Field(description="the stored trajectory")
    rate: float = Field(description="setpoints per second [Hz]")
    dof: int


class Duration(BaseModel):
    """ROS 2 ``builtin_interfaces/Duration``: ``sec + nanosec * 1e-9`` [s]."""

    sec: int
    nanosec: int = Field(ge=0, lt=1_000_000_000)


class Header(BaseModel):
    """ROS 2 ``std_msgs/Header``; ``stamp`` is a ``builtin_interfaces/Time`` (same fields)."""

    stamp: Duration
    frame_id: str = ""


class JointTrajectoryPoint(BaseModel):
    """ROS 2 ``trajectory_msgs/JointTrajectoryPoint`` (no efforts)."""

    positions: list[float]
    velocities: list[float]
    accelerations: list[float]
    effort: list[float] = Field(default_factory=list)
    time_from_start: Duration = Field(description="time since the first breakpoint")


class JointTrajectory(BaseModel):
    """ROS 2 ``trajectory_msgs/JointTrajectory`` JSON (``format=joint_trajectory``)."""

    header: Header = Field(
        default_factory=lambda: Header(stamp=Duration(sec=0, nanosec=0)),
        description="an empty header: the receiver stamps it",
    )
    joint_names: list[str]
    points: list[JointTrajectoryPoint]


class SetpointEvent(BaseModel):
    """The ``data`` of one Server-Sent Event of ``/stream`` (its ``id`` is the index k)."""

    t: float = Field(description="absolute time of the setpoint [s]")
    position: list[float]
    velocity: list[float]
    acceleration: list[float]


class StreamEnd(BaseModel):
    """The ``data`` of the final ``event: end`` of ``/stream``."""

    setpoints: int = Field(description="how many setpoint events were sent")
