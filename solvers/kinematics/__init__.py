"""Robot arms: models, forward and inverse kinematics, Jacobians and singularity measures."""

from solvers.kinematics._chain import JointChain, axis_rotation
from solvers.kinematics._fk import (
    frames,
    hand_pose,
    hand_transform,
    jacobian,
    manipulability,
    min_singular_value,
    task_jacobian,
)
from solvers.kinematics._ik import IKSolution, inverse_kinematics, task_of
from solvers.kinematics._pose import (
    Pose,
    matrix_to_quaternion,
    pose_error,
    quaternion_to_matrix,
    rotation_vector,
    slerp,
    wrap_angle,
)
from solvers.kinematics._presets import PRESETS, preset
from solvers.kinematics._robot import DHJoint, JointLimits, Robot, Task, default_limits
from solvers.kinematics._velocity import joint_velocities_from_tool, tool_task

__all__ = [
    "PRESETS",
    "DHJoint",
    "IKSolution",
    "JointChain",
    "JointLimits",
    "Pose",
    "Robot",
    "Task",
    "axis_rotation",
    "default_limits",
    "frames",
    "hand_pose",
    "hand_transform",
    "inverse_kinematics",
    "jacobian",
    "joint_velocities_from_tool",
    "manipulability",
    "matrix_to_quaternion",
    "min_singular_value",
    "pose_error",
    "preset",
    "quaternion_to_matrix",
    "rotation_vector",
    "slerp",
    "task_jacobian",
    "task_of",
    "tool_task",
    "wrap_angle",
]
