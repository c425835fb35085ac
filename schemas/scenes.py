"""Wire models of collision scenes and of ``POST /v1/scenes/check``.

A scene is waypath's own ``{"objects": [...], "allowed": [...]}`` (quaternions
``[w, x, y, z]``) or MoveIt's ``{"collision_objects": [...]}`` as a
``PlanningScene``'s ``world`` writes it (quaternions ``x, y, z, w``: MoveIt's
message order). Everything is in the robot's base frame.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Discriminator, Field, Tag

from schemas._base import MAX_DOF, Coordinate, ResponseModel, StrictModel

__all__ = [
    "MAX_OBJECTS",
    "LinkDistance",
    "MoveItCollisionObject",
    "MoveItPose",
    "MoveItPrimitive",
    "MoveItScene",
    "ObjectPose",
    "PairReport",
    "SceneObject",
    "SceneSpec",
    "WaypathScene",
]

MAX_OBJECTS = 256
MAX_MESH_VERTICES = 20_000
Dimension = Annotated[float, Field(gt=0.0, le=100.0)]
Unit = Annotated[float, Field(ge=-1.0, le=1.0)]
Point = Annotated[list[Coordinate], Field(min_length=3, max_length=3)]
Identifier = Annotated[str, Field(min_length=1, max_length=200)]


class ObjectPose(StrictModel):
    """A pose: position [m] and unit quaternion ``[w, x, y, z]``."""

    position: Point = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    orientation: Annotated[list[Unit], Field(min_length=4, max_length=4)] = Field(
        default_factory=lambda: [1.0, 0.0, 0.0, 0.0], description="[w, x, y, z]"
    )


class SceneObject(StrictModel):
    """One obstacle. Cylinder and capsule axes are the object's z; ``height`` excludes caps."""

    id: Identifier
    type: Literal["box", "sphere", "cylinder", "capsule", "mesh"]
    size: Annotated[list[Dimension], Field(min_length=3, max_length=3)] | None = Field(
        default=None, description="box side lengths [m]"
    )
    radius: Dimension | None = None
    height: Dimension | None = None
    vertices: Annotated[list[Point], Field(min_length=4, max_length=MAX_MESH_VERTICES)] | None = (
        None
    )
    faces: (
        Annotated[
            list[Annotated[list[Annotated[int, Field(ge=0)]], Field(min_length=3, max_length=3)]],
            Field(min_length=1, max_length=2 * MAX_MESH_VERTICES),
        ]
        | None
    ) = None
    pose: ObjectPose = Field(default_factory=ObjectPose)


class WaypathScene(StrictModel):
    """Obstacles and the (link, object id) pairs allowed to touch."""

    objects: Annotated[list[SceneObject], Field(max_length=MAX_OBJECTS)] = Field(
        default_factory=list
    )
    allowed: Annotated[
        list[Annotated[list[Identifier], Field(min_length=2, max_length=2)]],
        Field(max_length=4096),
    ] = Field(default_factory=list, description="[[link, object id], ...]")


class MoveItPrimitive(StrictModel):
    """``shape_msgs/SolidPrimitive``: box [x, y, z], sphere [r], cylinder / cone [h, r]."""

    type: Literal["box", "sphere", "cylinder"] | Annotated[int, Field(ge=1, le=3)]
    dimensions: Annotated[list[Dimension], Field(min_length=1, max_length=3)]


class MoveItPose(StrictModel):
    """``geometry_msgs/Pose`` as MoveIt's YAML writes it: position, orientation [x, y, z, w]."""

    position: Point
    orientation: Annotated[list[Unit], Field(min_length=4, max_length=4)] = Field(
        default_factory=lambda: [0.0, 0.0, 0.0, 1.0], description="[x, y, z, w] (MoveIt's order)"
    )


class MoveItCollisionObject(StrictModel):
    """``moveit_msgs/CollisionObject`` with primitives (other message fields are accepted)."""

    id: Identifier
    primitives: Annotated[list[MoveItPrimitive], Field(max_length=MAX_OBJECTS)] = Field(
        default_factory=list
    )
    primitive_poses: Annotated[list[MoveItPose], Field(max_length=MAX_OBJECTS)] = Field(
        default_factory=list
    )
    header: dict[str, Any] | None = None
    operation: int | str | None = None
    pose: MoveItPose | None = Field(
        default=None, description="the object's pose; primitive poses are relative to it"
    )


class MoveItScene(StrictModel):
    """A ``PlanningScene.world``: ``collision_objects``."""

    collision_objects: Annotated[list[MoveItCollisionObject], Field(max_length=MAX_OBJECTS)]
    allowed: Annotated[
        list[Annotated[list[Identifier], Field(min_length=2, max_length=2)]],
        Field(max_length=4096),
    ] = Field(default_factory=list, description="[[link, object id], ...]")


def _scene_kind(value: Any) -> str | None:
    if isinstance(value, dict):
        return "moveit" if "collision_objects" in value else "waypath"
    if isinstance(value, MoveItScene):
        return "moveit"
    return "waypath"


SceneSpec = Annotated[
    Annotated[WaypathScene, Tag("waypath")] | Annotated[MoveItScene, Tag("moveit")],
    Discriminator(_scene_kind),
]


class PairReport(ResponseModel):
    """A measured pair: the link, the object id (or other link), signed distance [m]."""

    link: str
    object: str
    distance: float = Field(description="signed: negative is the penetration depth [m]")


class LinkDistance(ResponseModel):
    """The smallest signed distance of one link, and to what."""

    link: str
    object: str
    distance: float


JointRow = Annotated[list[Coordinate], Field(min_length=1, max_length=MAX_DOF)]
