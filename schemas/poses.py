"""Wire models of ``POST /v1/robots/fk``: where a robot's joints and collision shapes are.

The viewer (and any client that draws) asks the service for the geometry instead
of re-implementing the kinematics: for each configuration (given, or sampled from
a trajectory body) the answer has the origins of the robot's joint frames (base
first, hand last), and, for a robot with a collision model (a URDF robot, the
``panda`` and ``ur5e`` presets), the world pose of every collision shape; the
scene's objects come back in the same terms, MoveIt's shapes included.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from schemas._base import MAX_DOF, Coordinate, ResponseModel, StrictModel
from schemas.arm import TrajectoryInput
from schemas.robots import RobotSpec
from schemas.scenes import SceneSpec

__all__ = [
    "MAX_POSE_CONFIGURATIONS",
    "MAX_SHAPE_POSES",
    "RobotPosesRequest",
    "RobotPosesResponse",
    "SceneShape",
    "ShapeInfo",
]

#: Most configurations in one request (given or sampled).
MAX_POSE_CONFIGURATIONS = 1000
#: Most shape poses (configurations x collision shapes) in one answer.
MAX_SHAPE_POSES = 20_000

JointRow = Annotated[list[Coordinate], Field(min_length=1, max_length=MAX_DOF)]
Transform = Annotated[
    list[float],
    Field(
        min_length=12,
        max_length=12,
        description="the top three rows of the 4 x 4 homogeneous transform, row-major: "
        "[r00, r01, r02, x, r10, r11, r12, y, r20, r21, r22, z] (base frame, metres)",
    ),
]


class RobotPosesRequest(StrictModel):
    """Configurations (or a trajectory to sample) of a robot, and optionally its scene."""

    robot: RobotSpec
    scene: SceneSpec | None = Field(default=None, description="returned as `objects`")
    configurations: (
        Annotated[list[JointRow], Field(min_length=1, max_length=MAX_POSE_CONFIGURATIONS)] | None
    ) = Field(default=None, description="K x dof joint positions [rad or m]")
    trajectory: TrajectoryInput | None = Field(
        default=None, description="a trajectory body's polynomial, sampled at `samples` times"
    )
    samples: Annotated[int, Field(ge=2, le=MAX_POSE_CONFIGURATIONS)] = Field(
        default=101,
        description="with `trajectory`: this many times evenly spaced from the first to the "
        "last breakpoint, both included",
    )


class ShapeInfo(ResponseModel):
    """A collision shape: its kind and dimensions, centred on its own frame.

    A cylinder's and a capsule's axis is the frame's z axis; ``height`` is the
    length of the cylinder part (a capsule is ``height + 2 radius`` long);
    a box has full side lengths ``size``.
    """

    id: str = Field(description="the link that carries it, or the scene object's id")
    kind: Literal["sphere", "box", "cylinder", "capsule", "mesh"]
    radius: float | None = None
    height: float | None = None
    size: list[float] | None = None
    vertices: list[list[float]] | None = Field(default=None, description="mesh only")
    faces: list[list[int]] | None = Field(default=None, description="mesh only")


class SceneShape(ShapeInfo):
    """A scene object in the robot's base frame."""

    pose: Transform


class RobotPosesResponse(ResponseModel):
    """Per configuration: joint-frame origins and collision-shape poses."""

    robot: str = Field(description="the robot's name")
    dof: int
    planar: bool = Field(description="a planar arm: every point has z = 0")
    t: list[float] | None = Field(description="the sample times [s] (null: configurations given)")
    configurations: list[list[float]] = Field(description="K x dof [rad or m]")
    frames: list[list[list[float]]] = Field(
        description="K x (dof + 1) x 3: origins of the joint frames [m], the base first and "
        "the hand last"
    )
    shapes: list[ShapeInfo] = Field(
        description="the collision model, one entry a shape (empty: the robot has none, e.g. "
        "a DH or planar robot)"
    )
    poses: list[list[Transform]] = Field(
        description="K x len(shapes): each shape's pose in the base frame"
    )
    objects: list[SceneShape] = Field(description="the scene's objects (empty: no scene)")
