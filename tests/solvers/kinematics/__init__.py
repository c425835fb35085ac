"""Kinematics tests; shared helpers."""

from __future__ import annotations

import numpy as np

from solvers.kinematics import Robot


def random_configuration(robot: Robot, rng: np.random.Generator) -> np.ndarray:
    """Draw a configuration within the joint limits (and within +-3 rad)."""
    return rng.uniform(np.maximum(robot.limits.lower, -3), np.minimum(robot.limits.upper, 3))
