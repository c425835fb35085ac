"""Joint velocities from tool velocities through the Jacobian."""

from __future__ import annotations

import math

import numpy as np
import pytest

from solvers.errors import Infeasible, InvalidInput
from solvers.kinematics import (
    Task,
    hand_transform,
    joint_velocities_from_tool,
    preset,
    task_jacobian,
)


def test_planar_2r_matches_the_closed_form_inverse() -> None:
    robot = preset("planar_2r")
    q = np.array([0.4, 1.1])
    v = np.array([0.3, -0.2])
    s1, c1 = math.sin(q[0]), math.cos(q[0])
    s12, c12 = math.sin(q.sum()), math.cos(q.sum())
    jac = np.array([[-s1 - s12, -s12], [c1 + c12, c12]])  # by hand
    expected = np.linalg.solve(jac, v)
    got = joint_velocities_from_tool(robot, q[None], v[None])[0]
    assert got == pytest.approx(expected, abs=1e-12)


def test_near_but_not_at_a_singularity() -> None:
    robot = preset("planar_2r")
    near = np.array([[0.2, 1e-3]])
    qdot = joint_velocities_from_tool(robot, near, np.array([[0.0, 0.01]]))
    assert task_jacobian(robot, near, Task.POSITION)[0] @ qdot[0] == pytest.approx([0, 0.01])
    with pytest.raises(Infeasible, match="waypoint 0 is at a singular configuration"):
        joint_velocities_from_tool(robot, np.array([[0.2, 0.0]]), np.array([[0.0, 0.01]]))
    # zero tool velocity is fine anywhere
    assert joint_velocities_from_tool(robot, np.array([[0.2, 0.0]]), np.zeros((1, 2)))[0] == (
        pytest.approx([0, 0])
    )


def test_redundant_arm_gets_the_least_norm_solution() -> None:
    robot = preset("planar_3r")
    q = np.array([[0.3, 0.9, -0.4]])
    v = np.array([[0.1, 0.2]])
    qdot = joint_velocities_from_tool(robot, q, v)[0]
    jac = task_jacobian(robot, q, Task.POSITION)[0]
    assert jac @ qdot == pytest.approx(v[0], abs=1e-12)
    # least norm: orthogonal to the null space of J
    null = np.linalg.svd(jac)[2][-1]
    assert float(null @ qdot) == pytest.approx(0.0, abs=1e-12)


def test_six_axis_twist_by_finite_differences() -> None:
    robot = preset("puma560")
    q = np.array([0.1, 0.7, -2.0, 0.3, 0.6, 0.2])
    twist = np.array([0.05, -0.02, 0.03, 0.1, 0.0, -0.2])
    qdot = joint_velocities_from_tool(robot, q[None], twist[None])[0]
    h = 1e-7
    a, b = hand_transform(robot, q - h * qdot), hand_transform(robot, q + h * qdot)
    assert (b[:3, 3] - a[:3, 3]) / (2 * h) == pytest.approx(twist[:3], abs=1e-7)


def test_wrong_size_and_impossible_twists() -> None:
    with pytest.raises(InvalidInput, match=r"has 2 .* or 3"):
        joint_velocities_from_tool(preset("planar_3r"), np.zeros((1, 3)), np.zeros((1, 5)))
    # a 2R has 2 joints: it cannot also turn its hand at will
    arm = preset("planar_2r")
    with pytest.raises(Infeasible, match="not a velocity the arm can give its tool"):
        joint_velocities_from_tool(arm, np.array([[0.3, 1.0]]), np.array([[0.1, 0.0, 0.5]]))
