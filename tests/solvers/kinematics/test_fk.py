"""Forward kinematics and Jacobians against independent oracles."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given
from hypothesis import strategies as st

from solvers.kinematics import (
    PRESETS,
    Robot,
    Task,
    hand_pose,
    hand_transform,
    jacobian,
    manipulability,
    min_singular_value,
    preset,
    rotation_vector,
    task_jacobian,
)
from tests.solvers.kinematics import random_configuration

angles = st.floats(-math.pi, math.pi, allow_nan=False)


@given(
    st.lists(angles, min_size=3, max_size=3), st.lists(st.floats(0.1, 2.0), min_size=3, max_size=3)
)
def test_planar_fk_matches_trigonometry(q: list[float], links: list[float]) -> None:
    robot = Robot.planar_arm(links)
    position, phi = hand_pose(robot, np.array(q))
    a1, a12, a123 = q[0], q[0] + q[1], q[0] + q[1] + q[2]
    x = links[0] * math.cos(a1) + links[1] * math.cos(a12) + links[2] * math.cos(a123)
    y = links[0] * math.sin(a1) + links[1] * math.sin(a12) + links[2] * math.sin(a123)
    assert position[0] == pytest.approx([x, y], abs=1e-12)
    assert math.cos(phi[0]) == pytest.approx(math.cos(a123), abs=1e-12)
    assert math.sin(phi[0]) == pytest.approx(math.sin(a123), abs=1e-12)


def _hat(w: np.ndarray) -> np.ndarray:
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def _poe(
    axes: list[tuple[list[float], list[float]]], home: np.ndarray, q: np.ndarray
) -> np.ndarray:
    """Product of exponentials: T(q) = exp([S1] q1) ... exp([Sn] qn) M, S = (w, -w x p)."""
    t = np.eye(4)
    for (w, p), angle in zip(axes, q, strict=True):
        w_arr, p_arr = np.array(w, float), np.array(p, float)
        twist = np.zeros((4, 4))
        twist[:3, :3] = _hat(w_arr)
        twist[:3, 3] = -np.cross(w_arr, p_arr)
        t = t @ scipy.linalg.expm(twist * angle)
    return t @ home


# Joint axes (direction, a point on it) at q = 0, derived by hand from the DH tables.
PUMA_AXES = [
    ([0, 0, 1], [0, 0, 0]),
    ([0, -1, 0], [0, 0, 0]),
    ([0, -1, 0], [0.4318, 0, 0]),
    ([0, 0, 1], [0.4521, -0.15005, 0]),
    ([0, -1, 0], [0.4521, -0.15005, 0.4318]),
    ([0, 0, 1], [0.4521, -0.15005, 0.4318]),
]
PUMA_HOME = np.array(
    [[1, 0, 0, 0.4521], [0, 1, 0, -0.15005], [0, 0, 1, 0.4318], [0, 0, 0, 1]], dtype=float
)
UR5E_AXES = [
    ([0, 0, 1], [0, 0, 0]),
    ([0, -1, 0], [0, 0, 0.1625]),
    ([0, -1, 0], [-0.425, 0, 0.1625]),
    ([0, -1, 0], [-0.8172, 0, 0.1625]),
    ([0, 0, -1], [-0.8172, -0.1333, 0.1625]),
    ([0, -1, 0], [-0.8172, -0.1333, 0.0628]),
]
UR5E_HOME = np.array(
    [[1, 0, 0, -0.8172], [0, 0, -1, -0.2329], [0, 1, 0, 0.0628], [0, 0, 0, 1]], dtype=float
)


@pytest.mark.parametrize(
    ("name", "axes", "home"), [("puma560", PUMA_AXES, PUMA_HOME), ("ur5e", UR5E_AXES, UR5E_HOME)]
)
def test_six_axis_fk_matches_product_of_exponentials(
    name: str, axes: list[tuple[list[float], list[float]]], home: np.ndarray
) -> None:
    robot = preset(name)
    assert hand_transform(robot, np.zeros(6)) == pytest.approx(home, abs=1e-12)
    rng = np.random.default_rng(7)
    for _ in range(50):
        q = rng.uniform(-math.pi, math.pi, 6)
        assert hand_transform(robot, q) == pytest.approx(_poe(axes, home, q), abs=1e-10)


def test_puma_ready_pose_points_straight_up() -> None:
    # Corke's qr = [0, pi/2, -pi/2, 0, 0, 0]: the arm stands vertically.
    t = hand_transform(preset("puma560"), np.array([0, math.pi / 2, -math.pi / 2, 0, 0, 0]))
    assert t[:3, 3] == pytest.approx([0.0203, -0.15005, 0.8636], abs=1e-12)


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_jacobian_matches_finite_differences(name: str) -> None:
    robot = preset(name)
    rng = np.random.default_rng(3)
    h = 1e-6
    for _ in range(20):
        q = random_configuration(robot, rng)
        jac = jacobian(robot, q)[0]
        for i in range(robot.dof):
            dq = np.zeros(robot.dof)
            dq[i] = h
            tp, tm = hand_transform(robot, q + dq), hand_transform(robot, q - dq)
            linear = (tp[:3, 3] - tm[:3, 3]) / (2 * h)
            angular = rotation_vector(tp[:3, :3] @ tm[:3, :3].T) / (2 * h)
            assert jac[:3, i] == pytest.approx(linear, abs=1e-7)
            assert jac[3:, i] == pytest.approx(angular, abs=1e-7)


def test_planar_2r_manipulability_closed_form() -> None:
    robot = Robot.planar_arm([1.3, 0.7])
    for q2 in np.linspace(-3, 3, 13):
        jac = task_jacobian(robot, np.array([0.4, q2]), Task.POSITION)
        assert manipulability(jac)[0] == pytest.approx(1.3 * 0.7 * abs(math.sin(q2)), abs=1e-12)
    jac = task_jacobian(robot, np.array([0.4, 0.0]), Task.POSITION)
    assert min_singular_value(jac)[0] == pytest.approx(0.0, abs=1e-12)


def test_puma_wrist_singularity_has_zero_measure() -> None:
    robot = preset("puma560")
    jac = task_jacobian(robot, np.array([0.1, 0.7, -2.0, 0.3, 0.0, 0.2]), Task.POSE)
    assert manipulability(jac)[0] == pytest.approx(0.0, abs=1e-12)
    jac = task_jacobian(robot, np.array([0.1, 0.7, -2.0, 0.3, 0.6, 0.2]), Task.POSE)
    assert manipulability(jac)[0] > 1e-3


def test_prismatic_joint_column() -> None:
    from solvers.kinematics import DHJoint, JointLimits

    joints = (DHJoint(0.0, 0.0, 0.0, 0.0), DHJoint(0.0, 0.0, 0.2, 0.0, prismatic=True))
    limits = JointLimits(np.array([-3.0, 0.0]), np.array([3.0, 1.0]), np.ones(2), np.ones(2))
    robot = Robot("scara-ish", joints, limits)
    t = hand_transform(robot, np.array([0.3, 0.5]))
    assert t[:3, 3] == pytest.approx([0.0, 0.0, 0.7], abs=1e-12)
    assert jacobian(robot, np.array([0.3, 0.5]))[0][:, 1] == pytest.approx([0, 0, 1, 0, 0, 0])
    assert robot.reach() == pytest.approx(1.2)


def test_cached_dh_columns_and_prismatic_mask_are_the_tables_and_read_only() -> None:
    """frames() and jacobian() read these caches of the Robot: they may never drift."""
    from solvers.kinematics import DHJoint, JointLimits

    joints = (DHJoint(0.1, 0.2, 0.3, 0.4), DHJoint(0.5, 0.6, 0.7, 0.8, prismatic=True))
    limits = JointLimits(np.array([-3.0, 0.0]), np.array([3.0, 1.0]), np.ones(2), np.ones(2))
    robot = Robot("two", joints, limits)
    theta, d, a, alpha = robot.dh_columns
    for name, column in zip(("theta", "d", "a", "alpha"), (theta, d, a, alpha), strict=True):
        assert column.tolist() == [getattr(joint, name) for joint in joints]
        with pytest.raises(ValueError, match="read-only"):
            column[0] = 9.0
    assert robot.prismatic.tolist() == [False, True]
    with pytest.raises(ValueError, match="read-only"):
        robot.prismatic[0] = True
