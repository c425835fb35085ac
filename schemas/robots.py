"""Wire models of robot arms and hand poses.

A robot is one of ``{"preset": ...}``, ``{"links": [...]}`` (a planar arm of
revolute joints), ``{"dh": [...]}`` (a standard DH table) or ``{"urdf": ...}``
(a URDF's serial chain, with its collision geometry), each with optional
``joint_limits``. Positions are ``[x, y]`` for a planar arm and
``[x, y, z]`` otherwise [m]; an orientation is an angle [rad] for a planar
arm or a unit quaternion ``[w, x, y, z]``.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Discriminator, Field, Tag

from schemas._base import MAX_DOF, Coordinate, Positive, StrictModel

__all__ = [
    "DHRobot",
    "DHRow",
    "PlanarRobot",
    "PresetName",
    "PresetRobot",
    "RobotJointLimits",
    "RobotSpec",
    "TargetPose",
    "UrdfRobot",
]

PresetName = Literal["planar_2r", "planar_3r", "puma560", "ur5e", "panda"]
Angle = Annotated[float, Field(ge=-4 * math.pi, le=4 * math.pi)]
"""An angle [rad] within two turns either way."""
Length = Annotated[float, Field(ge=-100.0, le=100.0)]
"""A DH length [m]."""
PositionRange = Annotated[list[Coordinate], Field(min_length=2, max_length=2)]
Quaternion = Annotated[
    list[Annotated[float, Field(ge=-1.0, le=1.0)]], Field(min_length=4, max_length=4)
]


class RobotJointLimits(StrictModel):
    """Per-joint limits; each list has one entry per joint. Omitted ones keep the defaults."""

    position: Annotated[list[PositionRange], Field(min_length=1, max_length=MAX_DOF)] | None = (
        Field(default=None, description="[lower, upper] per joint [rad or m]")
    )
    velocity: Annotated[list[Positive], Field(min_length=1, max_length=MAX_DOF)] | None = Field(
        default=None, description="largest |joint velocity| [rad/s or m/s]"
    )
    acceleration: Annotated[list[Positive], Field(min_length=1, max_length=MAX_DOF)] | None = Field(
        default=None, description="largest |joint acceleration| [rad/s^2 or m/s^2]"
    )


class PresetRobot(StrictModel):
    """A preset arm: planar_2r, planar_3r, puma560 (Corke's DH), ur5e, panda (spherized URDF)."""

    preset: PresetName
    joint_limits: RobotJointLimits | None = None


class PlanarRobot(StrictModel):
    """A planar arm of revolute joints with these link lengths [m]."""

    links: Annotated[
        list[Annotated[float, Field(gt=1e-6, le=100.0)]], Field(min_length=2, max_length=MAX_DOF)
    ]
    joint_limits: RobotJointLimits | None = None


class DHRow(StrictModel):
    """One joint of a standard DH table: ``Rz(theta) Tz(d) Tx(a) Rx(alpha)``."""

    a: Length = 0.0
    alpha: Angle = 0.0
    d: Length = Field(default=0.0, description="offset [m]; a prismatic joint adds q to it")
    theta: Angle = Field(default=0.0, description="offset [rad]; a revolute joint adds q to it")
    joint: Literal["revolute", "prismatic"] = "revolute"


class DHRobot(StrictModel):
    """A serial arm given by its standard DH table (base frame = frame 0)."""

    dh: Annotated[list[DHRow], Field(min_length=1, max_length=MAX_DOF)]
    joint_limits: RobotJointLimits | None = None


MAX_URDF_CHARS = 2_000_000
LinkName = Annotated[str, Field(min_length=1, max_length=200)]


class UrdfRobot(StrictModel):
    """A URDF's serial chain from ``base_link`` to ``tip_link`` with its collision geometry."""

    urdf: Annotated[str, Field(min_length=1, max_length=MAX_URDF_CHARS)] = Field(
        description="the URDF's XML text"
    )
    srdf: Annotated[str, Field(min_length=1, max_length=MAX_URDF_CHARS)] | None = Field(
        default=None, description="an SRDF's XML text: its disable_collisions pairs are skipped"
    )
    base_link: LinkName | None = Field(default=None, description="default: the URDF's root")
    tip_link: LinkName | None = Field(
        default=None, description="default: the end of the chain, when it is unambiguous"
    )
    fixed_joints: Annotated[dict[LinkName, Coordinate], Field(max_length=64)] | None = Field(
        default=None, description="values [rad or m] of joints off the chain (default 0)"
    )
    meshes: (
        Annotated[dict[str, Annotated[str, Field(max_length=MAX_URDF_CHARS)]], Field(max_length=64)]
        | None
    ) = Field(
        default=None,
        description="mesh file name as the URDF writes it -> the mesh's text (OBJ, ASCII STL)",
    )
    joint_limits: RobotJointLimits | None = None


def _robot_kind(value: Any) -> str | None:
    if isinstance(value, dict):
        for key in ("preset", "links", "dh", "urdf"):
            if key in value:
                return key
        return None
    if isinstance(value, PresetRobot):
        return "preset"
    if isinstance(value, PlanarRobot):
        return "links"
    if isinstance(value, DHRobot):
        return "dh"
    if isinstance(value, UrdfRobot):
        return "urdf"
    return None


RobotSpec = Annotated[
    Annotated[PresetRobot, Tag("preset")]
    | Annotated[PlanarRobot, Tag("links")]
    | Annotated[DHRobot, Tag("dh")]
    | Annotated[UrdfRobot, Tag("urdf")],
    Discriminator(
        _robot_kind,
        custom_error_type="robot_kind",
        custom_error_message="robot needs one of the keys 'preset', 'links', 'dh' or 'urdf'",
    ),
]


class TargetPose(StrictModel):
    """A hand pose: position, and optionally an orientation."""

    position: Annotated[list[Coordinate], Field(min_length=2, max_length=3)] = Field(
        description="[x, y] for a planar arm, [x, y, z] otherwise [m]"
    )
    orientation: Angle | Quaternion | None = Field(
        default=None,
        description="angle [rad] (planar) or unit quaternion [w, x, y, z]; omitted: an arm that "
        "controls its orientation keeps the start's",
    )
