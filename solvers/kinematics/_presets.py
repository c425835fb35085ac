"""Preset robots: the course's planar arms, the PUMA 560 and the UR5e.

- ``planar_2r``, ``planar_3r``: links of 1 m (3R: 1, 1, 0.5 m), joints +-pi,
  1 rad/s, 4 rad/s^2.
- ``puma560``: P. Corke's standard DH model (Robotics Toolbox ``mdl_puma560``,
  after Corke & Armstrong-Helouvry 1994) with its joint ranges; speed and
  acceleration limits (1.5 rad/s, 5 rad/s^2) are this service's defaults, the
  model gives none.
- ``ur5e``: Universal Robots' published standard DH parameters
  (d1 = 0.1625, a2 = -0.425, a3 = -0.3922, d4 = 0.1333, d5 = 0.0997,
  d6 = 0.0996 m; alpha = [pi/2, 0, 0, pi/2, -pi/2, 0]); joint ranges +-2 pi and
  180 deg/s from the data sheet; 5 rad/s^2 is this service's default.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from solvers.errors import InvalidInput
from solvers.kinematics._robot import DHJoint, JointLimits, Robot

__all__ = ["PRESETS", "preset"]

_DEG = math.pi / 180.0


def _planar(links: list[float], name: str) -> Robot:
    n = len(links)
    limits = JointLimits(np.full(n, -math.pi), np.full(n, math.pi), np.ones(n), np.full(n, 4.0))
    return Robot.planar_arm(links, limits, name=name)


def _puma560() -> Robot:
    joints = (
        DHJoint(a=0.0, alpha=math.pi / 2, d=0.0, theta=0.0),
        DHJoint(a=0.4318, alpha=0.0, d=0.0, theta=0.0),
        DHJoint(a=0.0203, alpha=-math.pi / 2, d=0.15005, theta=0.0),
        DHJoint(a=0.0, alpha=math.pi / 2, d=0.4318, theta=0.0),
        DHJoint(a=0.0, alpha=-math.pi / 2, d=0.0, theta=0.0),
        DHJoint(a=0.0, alpha=0.0, d=0.0, theta=0.0),
    )
    lower = np.array([-160, -45, -225, -110, -100, -266]) * _DEG
    upper = np.array([160, 225, 45, 170, 100, 266]) * _DEG
    return Robot("puma560", joints, JointLimits(lower, upper, np.full(6, 1.5), np.full(6, 5.0)))


def _ur5e() -> Robot:
    half = math.pi / 2
    joints = (
        DHJoint(a=0.0, alpha=half, d=0.1625, theta=0.0),
        DHJoint(a=-0.425, alpha=0.0, d=0.0, theta=0.0),
        DHJoint(a=-0.3922, alpha=0.0, d=0.0, theta=0.0),
        DHJoint(a=0.0, alpha=half, d=0.1333, theta=0.0),
        DHJoint(a=0.0, alpha=-half, d=0.0997, theta=0.0),
        DHJoint(a=0.0, alpha=0.0, d=0.0996, theta=0.0),
    )
    full = 2.0 * math.pi
    limits = JointLimits(np.full(6, -full), np.full(6, full), np.full(6, math.pi), np.full(6, 5.0))
    return Robot("ur5e", joints, limits)


PRESETS: dict[str, Callable[[], Robot]] = {
    "planar_2r": lambda: _planar([1.0, 1.0], "planar_2r"),
    "planar_3r": lambda: _planar([1.0, 1.0, 0.5], "planar_3r"),
    "puma560": _puma560,
    "ur5e": _ur5e,
}


def preset(name: str) -> Robot:
    """Build the preset robot called ``name``."""
    try:
        return PRESETS[name]()
    except KeyError:
        raise InvalidInput(
            f"robot.preset = {name!r} is not a preset; choose one of {sorted(PRESETS)}",
            loc=("robot", "preset"),
        ) from None
