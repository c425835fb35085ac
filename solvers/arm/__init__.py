"""Arms among obstacles: URDF robots, collision scenes, collision-free motion, clearance proofs."""

from solvers.arm._model import ArmModel, LinkShape
from solvers.arm._presets import ARM_PRESETS, arm_preset, preset_text
from solvers.arm._shapes import SHAPE_KINDS, Shape, pose_matrix
from solvers.arm._srdf import disabled_pairs
from solvers.arm._urdf import DEFAULT_ACCELERATION, load_urdf

__all__ = [
    "ARM_PRESETS",
    "DEFAULT_ACCELERATION",
    "SHAPE_KINDS",
    "ArmModel",
    "LinkShape",
    "Shape",
    "arm_preset",
    "disabled_pairs",
    "load_urdf",
    "pose_matrix",
    "preset_text",
]
