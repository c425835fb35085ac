"""Arms among obstacles: URDF robots, collision scenes, collision-free motion, clearance proofs."""

from solvers.arm._certify import ClearanceProof, prove_clearance
from solvers.arm._collision import CollisionModel, Contact
from solvers.arm._kernel import warm_up
from solvers.arm._model import ArmModel, LinkShape
from solvers.arm._plan import (
    ArmPlan,
    check_endpoint,
    plan_arm,
    polyline_proof,
    shortcut,
    time_joint_path,
)
from solvers.arm._presets import ARM_PRESETS, arm_preset, preset_text
from solvers.arm._rrt import rrt_connect
from solvers.arm._scene import Scene
from solvers.arm._scene import SceneObject as SceneItem
from solvers.arm._shapes import SHAPE_KINDS, Shape, pose_matrix
from solvers.arm._srdf import disabled_pairs
from solvers.arm._urdf import DEFAULT_ACCELERATION, load_urdf

__all__ = [
    "ARM_PRESETS",
    "DEFAULT_ACCELERATION",
    "SHAPE_KINDS",
    "ArmModel",
    "ArmPlan",
    "ClearanceProof",
    "CollisionModel",
    "Contact",
    "LinkShape",
    "Scene",
    "SceneItem",
    "Shape",
    "arm_preset",
    "check_endpoint",
    "disabled_pairs",
    "load_urdf",
    "plan_arm",
    "polyline_proof",
    "pose_matrix",
    "preset_text",
    "prove_clearance",
    "rrt_connect",
    "shortcut",
    "time_joint_path",
    "warm_up",
]
