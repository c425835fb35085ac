"""Preset arms with collision models: the Panda (spherized) and the UR5e.

- ``panda``: the Franka Emika Panda of MotionBenchMaker/VAMP (``data/panda.urdf``,
  59 collision spheres; ``data/panda.srdf`` for the disabled pairs), chain
  ``panda_link0`` -> ``panda_hand``, fingers held at 0.065 m (as in the
  benchmark problems). Position and velocity limits from the URDF; acceleration
  limits from Franka's data sheet (15, 7.5, 10, 12.5, 15, 20, 20 rad/s^2).
- ``ur5e``: ``data/ur5e.urdf``, written from Universal Robots' published DH
  parameters (the same as :func:`solvers.kinematics.preset` ``"ur5e"``: joint
  ``i``'s origin is row ``i-1``'s ``Tz(d) Tx(a) Rx(alpha)``), with cylinders and
  spheres (capsule-like) sized from the published link dimensions.
"""

from __future__ import annotations

import functools
from importlib import resources

import numpy as np

from solvers.arm._model import ArmModel
from solvers.arm._urdf import load_urdf
from solvers.errors import InvalidInput
from solvers.kinematics import JointLimits, Robot

__all__ = ["ARM_PRESETS", "arm_preset", "preset_text"]

ARM_PRESETS = ("panda", "ur5e")
PANDA_FINGERS = {"panda_finger_joint1": 0.065, "panda_finger_joint2": 0.065}
_PANDA_ACCELERATION = np.array([15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0])


def preset_text(filename: str) -> str:
    """The text of one of the package's robot data files."""
    return resources.files("solvers.arm").joinpath("data", filename).read_text()


@functools.cache
def arm_preset(name: str) -> ArmModel:
    """The preset arm ``name`` with its collision model (built once per process)."""
    if name == "panda":
        model = load_urdf(
            preset_text("panda.urdf"),
            srdf=preset_text("panda.srdf"),
            fixed_joints=PANDA_FINGERS,
            name="panda",
        )
        lim = model.robot.limits
        limits = JointLimits(lim.lower, lim.upper, lim.velocity, _PANDA_ACCELERATION)
        robot = Robot("panda", (), limits, chain=model.robot.chain)
        return ArmModel(
            robot,
            model.joint_names,
            model.base_link,
            model.tip_link,
            model.shapes,
            model.self_pairs,
            model.disabled,
        )
    if name == "ur5e":
        return load_urdf(preset_text("ur5e.urdf"), name="ur5e")
    raise InvalidInput(
        f"robot.preset = {name!r} has no collision model; choose one of {list(ARM_PRESETS)}",
        loc=("robot", "preset"),
    )
