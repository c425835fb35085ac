"""``POST /v1/robots/fk``: joint-frame origins and collision-shape poses for drawing."""

from __future__ import annotations

import numpy as np

from schemas.poses import (
    MAX_SHAPE_POSES,
    RobotPosesRequest,
    RobotPosesResponse,
    SceneShape,
    ShapeInfo,
)
from schemas.robots import PresetRobot, UrdfRobot
from service.adapters.arm import _trajectory_of
from service.adapters.robots import arm_from_spec, robot_from_spec
from service.adapters.scenes import scene_from_spec
from solvers.arm import ARM_PRESETS, ArmModel, Shape
from solvers.errors import InvalidInput, TooLarge
from solvers.kinematics import Robot, frames

__all__ = ["robot_poses"]


def _shape_fields(name: str, shape: Shape) -> dict[str, object]:
    fields: dict[str, object] = {"id": name, "kind": shape.kind}
    if shape.kind in ("sphere", "cylinder", "capsule"):
        fields["radius"] = shape.radius
    if shape.kind in ("cylinder", "capsule"):
        fields["height"] = shape.height
    if shape.kind == "box":
        fields["size"] = np.asarray(shape.size, dtype=float).tolist()
    if shape.kind == "mesh":
        fields["vertices"] = np.asarray(shape.vertices, dtype=float).tolist()
        fields["faces"] = np.asarray(shape.faces, dtype=int).tolist()
    return fields


def _transforms(matrices: np.ndarray) -> list[list[float]]:
    """``(..., 4, 4)`` -> rows of 12 numbers (the top three rows, row-major)."""
    flat = np.asarray(matrices, dtype=float)[..., :3, :].reshape(-1, 12)
    return flat.tolist()


def _models(request: RobotPosesRequest) -> tuple[Robot, ArmModel | None]:
    spec = request.robot
    if isinstance(spec, UrdfRobot) or (
        isinstance(spec, PresetRobot) and spec.preset in ARM_PRESETS
    ):
        arm = arm_from_spec(spec)
        return arm.robot, arm
    return robot_from_spec(spec), None


def _configurations(
    request: RobotPosesRequest, dof: int, name: str
) -> tuple[np.ndarray, list[float] | None]:
    if (request.configurations is None) == (request.trajectory is None):
        raise InvalidInput(
            "give exactly one of configurations or trajectory", loc=("configurations",)
        )
    if request.configurations is not None:
        for k, row in enumerate(request.configurations):
            if len(row) != dof:
                raise InvalidInput(
                    f"configurations[{k}] has {len(row)} entries; {name} has {dof} joints",
                    loc=("configurations", k),
                )
        return np.asarray(request.configurations, dtype=float), None
    assert request.trajectory is not None
    motion = _trajectory_of(request.trajectory.breakpoints, request.trajectory.coefficients)
    if motion.dof != dof:
        raise InvalidInput(
            f"trajectory has {motion.dof} coordinates; {name} has {dof} joints",
            loc=("trajectory", "coefficients"),
        )
    times = np.linspace(motion.breakpoints[0], motion.breakpoints[-1], request.samples)
    return np.asarray(motion.evaluate(times), dtype=float), times.tolist()


def robot_poses(request: RobotPosesRequest) -> RobotPosesResponse:
    """Joint-frame origins and shape poses of every configuration; the scene's objects."""
    robot, arm = _models(request)
    q, times = _configurations(request, robot.dof, robot.name)
    shapes = arm.shapes if arm is not None else ()
    if len(q) * len(shapes) > MAX_SHAPE_POSES:
        raise TooLarge(
            f"{len(q)} configurations x {len(shapes)} collision shapes = "
            f"{len(q) * len(shapes)} poses; at most {MAX_SHAPE_POSES} in one answer",
            loc=("samples",) if times is not None else ("configurations",),
            extras={"limit": MAX_SHAPE_POSES},
        )
    origins = frames(robot, q)[:, :, :3, 3]
    poses = arm.shape_poses(q) if arm is not None else np.zeros((len(q), 0, 4, 4))
    scene = scene_from_spec(request.scene)
    return RobotPosesResponse(
        robot=robot.name,
        dof=robot.dof,
        planar=robot.planar,
        t=times,
        configurations=q.tolist(),
        frames=origins.tolist(),
        shapes=[ShapeInfo(**_shape_fields(s.link, s.shape)) for s in shapes],
        poses=[_transforms(p) for p in poses],
        objects=[
            SceneShape(**_shape_fields(obj.id, obj.shape), pose=_transforms(obj.shape.pose)[0])
            for obj in scene.objects
        ],
    )
