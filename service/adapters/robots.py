"""Robot and pose wire models -> :mod:`solvers.kinematics` objects."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from schemas.cartesian import CartesianLimits
from schemas.robots import DHRobot, PlanarRobot, PresetRobot, RobotJointLimits, UrdfRobot
from schemas.trajectories import TrajectoryRequest
from solvers.arm import ARM_PRESETS, ArmModel, arm_preset, load_urdf
from solvers.errors import InvalidInput
from solvers.kinematics import (
    DHJoint,
    JointLimits,
    Pose,
    Robot,
    default_limits,
    preset,
    quaternion_to_matrix,
)

__all__ = [
    "arm_from_spec",
    "robot_from_spec",
    "target_pose",
    "tool_velocity_matrix",
]


def _replace(
    current: np.ndarray, name: str, values: Sequence[float] | Sequence[Sequence[float]] | None
) -> np.ndarray:
    """``values`` (one entry per joint) as an array, or ``current`` when not given."""
    if values is None:
        return current
    if len(values) != current.shape[0]:
        raise InvalidInput(
            f"{name} has {len(values)} entries; the robot has {current.shape[0]} joints",
            loc=tuple(name.split(".")),
        )
    return np.asarray(values, dtype=float)


def _limits(
    base: JointLimits, given: RobotJointLimits | None, overrides: CartesianLimits | None
) -> JointLimits:
    given = given or RobotJointLimits()
    overrides = overrides or CartesianLimits()
    lower, upper = base.lower, base.upper
    if given.position is not None:
        pos = _replace(
            np.zeros((base.lower.size, 2)), "robot.joint_limits.position", given.position
        )
        lower, upper = pos[:, 0], pos[:, 1]
    velocity = _replace(base.velocity, "robot.joint_limits.velocity", given.velocity)
    velocity = _replace(velocity, "limits.velocity", overrides.velocity)
    acceleration = _replace(
        base.acceleration, "robot.joint_limits.acceleration", given.acceleration
    )
    acceleration = _replace(acceleration, "limits.acceleration", overrides.acceleration)
    return JointLimits(lower, upper, velocity, acceleration)


RobotKind = PresetRobot | PlanarRobot | DHRobot | UrdfRobot


def arm_from_spec(spec: RobotKind, overrides: CartesianLimits | None = None) -> ArmModel:
    """The robot with its collision model (a URDF, or a preset that has one), limits applied."""
    if isinstance(spec, UrdfRobot):
        arm = load_urdf(
            spec.urdf,
            srdf=spec.srdf,
            base_link=spec.base_link,
            tip_link=spec.tip_link,
            fixed_joints=spec.fixed_joints,
            mesh_files=spec.meshes,
        )
    elif isinstance(spec, PresetRobot) and spec.preset in ARM_PRESETS:
        arm = arm_preset(spec.preset)
    else:
        raise InvalidInput(
            "robot needs a collision model here: give {'urdf': ...} or a preset with one "
            f"({list(ARM_PRESETS)})",
            loc=("robot",),
        )
    robot = arm.robot
    limits = _limits(robot.limits, spec.joint_limits, overrides)
    fitted = Robot(robot.name, robot.joints, limits, chain=robot.chain)
    return replace(arm, robot=fitted, lever=np.zeros(0))


def robot_from_spec(spec: RobotKind, overrides: CartesianLimits | None = None) -> Robot:
    """Build the robot, with its joint limits and the request's ``limits`` applied."""
    if isinstance(spec, UrdfRobot) or (isinstance(spec, PresetRobot) and spec.preset == "panda"):
        return arm_from_spec(spec, overrides).robot
    if isinstance(spec, PresetRobot):
        robot = preset(spec.preset)
    elif isinstance(spec, PlanarRobot):
        robot = Robot.planar_arm(spec.links, name=f"planar arm of {len(spec.links)} links")
    else:
        joints = tuple(
            DHJoint(row.a, row.alpha, row.d, row.theta, prismatic=row.joint == "prismatic")
            for row in spec.dh
        )
        if spec.joint_limits is None or spec.joint_limits.position is None:
            default_limits(joints)  # a prismatic joint has no default stroke: raises
        revolute = [replace(j, prismatic=False) for j in joints]
        robot = Robot(f"DH chain of {len(joints)} joints", joints, default_limits(revolute))
    limits = _limits(robot.limits, spec.joint_limits, overrides)
    return Robot(robot.name, robot.joints, limits, planar=robot.planar)


def target_pose(
    robot: Robot,
    position: Sequence[float],
    orientation: float | Sequence[float] | None,
    loc: str,
) -> Pose:
    """A hand pose in the robot's terms: 2-D + angle for a planar arm, 3-D + quaternion else."""
    if len(position) != robot.position_dim:
        raise InvalidInput(
            f"{loc}.position has {len(position)} coordinates; {robot.name} needs "
            f"{robot.position_dim} ({'[x, y]' if robot.planar else '[x, y, z]'})",
            loc=(loc, "position"),
        )
    point = np.asarray(position, dtype=float)
    if orientation is None:
        return Pose(point)
    if robot.planar:
        if not isinstance(orientation, float):
            raise InvalidInput(
                f"{loc}.orientation must be an angle [rad] for a planar arm, not a quaternion",
                loc=(loc, "orientation"),
            )
        return Pose(point, float(orientation))
    if isinstance(orientation, float):
        raise InvalidInput(
            f"{loc}.orientation must be a unit quaternion [w, x, y, z] for {robot.name}",
            loc=(loc, "orientation"),
        )
    norm = float(np.linalg.norm(orientation))
    if abs(norm - 1.0) > 1e-6:
        raise InvalidInput(
            f"{loc}.orientation has norm {norm:.9g}; a unit quaternion needs norm 1 (within 1e-6)",
            loc=(loc, "orientation"),
        )
    return Pose(point, quaternion_to_matrix(orientation))


def tool_velocity_matrix(request: TrajectoryRequest, n_points: int) -> tuple[Robot, np.ndarray]:
    """The robot and the tool velocities (N x m, null ends = rest) of a 'cartesian' request."""
    if request.method != "cubic":
        raise InvalidInput(
            f"via_velocities = 'cartesian' works with method = 'cubic', not {request.method!r}",
            loc=("via_velocities",),
        )
    if request.robot is None or request.tool_velocities is None:
        missing = "robot" if request.robot is None else "tool_velocities"
        raise InvalidInput(f"via_velocities = 'cartesian' needs {missing}", loc=(missing,))
    if request.velocities is not None:
        raise InvalidInput(
            "via_velocities = 'cartesian' computes the joint velocities from tool_velocities; "
            "leave velocities out",
            loc=("velocities",),
        )
    rows = request.tool_velocities
    if len(rows) != n_points:
        raise InvalidInput(
            f"tool_velocities has {len(rows)} rows; expected {n_points} (one per waypoint)",
            loc=("tool_velocities",),
        )
    sizes = {len(r) for r in rows if r is not None}
    if len(sizes) != 1:
        raise InvalidInput(
            "every tool_velocities row must have the same length (and one must be given)",
            loc=("tool_velocities",),
        )
    size = sizes.pop()
    out = np.zeros((n_points, size))
    for i, row in enumerate(rows):
        if row is None:
            if 0 < i < n_points - 1:
                raise InvalidInput(
                    f"tool_velocities[{i}] is null; every via point needs a tool velocity",
                    loc=("tool_velocities", i),
                )
            continue
        out[i] = row
    return robot_from_spec(request.robot, None), out
