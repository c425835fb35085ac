"""Inverse kinematics: round trips, elbow branches, unreachable poses."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from solvers.errors import Infeasible, InvalidInput
from solvers.kinematics import (
    PRESETS,
    JointLimits,
    Pose,
    Robot,
    hand_transform,
    inverse_kinematics,
    preset,
    task_of,
)
from tests.solvers.kinematics import random_configuration


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_ik_of_fk_reproduces_the_pose(name: str) -> None:
    robot = preset(name)
    rng = np.random.default_rng(11)
    far_seed = 0.5 * (robot.limits.lower + robot.limits.upper)
    for _ in range(12):
        q = random_configuration(robot, rng)
        target = Pose.of(robot, q, with_orientation=robot.can_orient())
        sol = inverse_kinematics(robot, target, far_seed, restarts=8)
        reached = hand_transform(robot, sol.q)
        wanted = hand_transform(robot, q)
        if robot.planar and not robot.can_orient():
            assert reached[:2, 3] == pytest.approx(wanted[:2, 3], abs=1e-9)
        else:
            assert reached == pytest.approx(wanted, abs=1e-9)
        assert robot.limits.violation(sol.q) is None


def test_planar_2r_gives_both_branches_and_keeps_the_seeds() -> None:
    robot = preset("planar_2r")
    target = Pose(np.array([1.2, 0.5]))
    up = inverse_kinematics(robot, target, np.array([0.0, 1.0]), keep_branch=True)
    down = inverse_kinematics(robot, target, np.array([0.0, -1.0]), keep_branch=True)
    assert up.q[1] > 0 > down.q[1]
    assert up.q[1] == pytest.approx(-down.q[1], abs=1e-12)
    # law of cosines, by hand
    c2 = (1.2**2 + 0.5**2 - 2.0) / 2.0
    assert up.q[1] == pytest.approx(math.acos(c2), abs=1e-12)
    for sol in (up, down):
        assert hand_transform(robot, sol.q)[:2, 3] == pytest.approx([1.2, 0.5], abs=1e-12)


def test_planar_3r_pose_branch_nearest_previous() -> None:
    robot = preset("planar_3r")
    q = np.array([0.3, -0.9, 0.4])
    target = Pose.of(robot, q)
    sol = inverse_kinematics(robot, target, q + 0.05, keep_branch=True)
    assert sol.method == "analytic"
    assert sol.q == pytest.approx(q, abs=1e-12)


def test_unreachable_goal_names_distance_and_reach() -> None:
    robot = preset("planar_2r")
    with pytest.raises(Infeasible) as err:
        inverse_kinematics(robot, Pose(np.array([3.1, 0.0])), np.zeros(2))
    assert "3.1 m from the base" in err.value.detail
    assert "reaches at most 2 m" in err.value.detail
    assert err.value.extras["reach"] == pytest.approx(2.0)


def test_spatial_unreachable_goal() -> None:
    robot = preset("ur5e")
    target = Pose(np.array([2.0, 0.0, 0.5]), np.eye(3))
    with pytest.raises(Infeasible, match="from the base; the arm reaches at most"):
        inverse_kinematics(robot, target, np.zeros(6))


def test_joint_limits_make_a_reachable_pose_infeasible() -> None:
    limits = JointLimits(np.array([-0.5, 0.1]), np.array([0.5, 2.0]), np.ones(2), np.ones(2))
    robot = Robot.planar_arm([1.0, 1.0], limits)
    # elbow-up needs q0 = -pi/2, elbow-down needs q1 = -pi/2: both outside the limits
    with pytest.raises(Infeasible) as err:
        inverse_kinematics(robot, Pose(np.array([1.0, -1.0])), np.array([0.0, 1.0]))
    assert "elbow-up (q1 > 0): joint 0 would be -1.5708 rad" in err.value.detail
    assert "outside its limits [-0.5, 0.5]" in err.value.detail
    assert "elbow-down (q1 < 0): joint 1 would be -1.5708 rad" in err.value.detail
    assert "outside its limits [0.1, 2]" in err.value.detail


def test_numeric_ik_respects_limits_or_refuses() -> None:
    robot = preset("puma560")
    q = np.array([0.2, 0.6, -2.5, 0.4, 0.8, -0.3])
    target = Pose.of(robot, q)
    tight = JointLimits(
        robot.limits.lower, robot.limits.upper, robot.limits.velocity, robot.limits.acceleration
    )
    sol = inverse_kinematics(Robot("p", robot.joints, tight), target, q + 0.2)
    assert robot.limits.violation(sol.q) is None
    lower = robot.limits.lower.copy()
    lower[4] = 1.0  # joint 4 must stay above 1 rad: this pose (and its flips) need 0.8
    upper = robot.limits.upper.copy()
    upper[4] = 1.7
    narrow = Robot("p", robot.joints, JointLimits(lower, upper, np.ones(6), np.ones(6)))
    with pytest.raises(Infeasible, match="cannot be reached within the joint limits"):
        inverse_kinematics(narrow, target, q + 0.2, restarts=2)


def test_orientation_on_a_2r_is_refused() -> None:
    with pytest.raises(InvalidInput, match="cannot also hold an orientation"):
        task_of(preset("planar_2r"), Pose(np.array([1.0, 0.5]), 0.3))


def test_dh_chain_with_a_prismatic_joint_round_trips() -> None:
    from solvers.kinematics import DHJoint

    joints = (
        DHJoint(a=0.4, alpha=0.0, d=0.3, theta=0.0),
        DHJoint(a=0.3, alpha=math.pi, d=0.0, theta=0.0),
        DHJoint(a=0.0, alpha=0.0, d=0.0, theta=0.0, prismatic=True),
    )
    limits = JointLimits(
        np.array([-3.0, -2.5, 0.0]), np.array([3.0, 2.5, 0.25]), np.ones(3), np.ones(3)
    )
    robot = Robot("scara", joints, limits)
    rng = np.random.default_rng(2)
    for _ in range(10):
        q = rng.uniform(limits.lower, limits.upper)
        target = Pose.of(robot, q, with_orientation=False)
        # SCARA by hand: x, y from the two arms, z = d1 - q3 (alpha2 = pi flips z)
        x = 0.4 * math.cos(q[0]) + 0.3 * math.cos(q[0] + q[1])
        y = 0.4 * math.sin(q[0]) + 0.3 * math.sin(q[0] + q[1])
        assert target.position == pytest.approx([x, y, 0.3 - q[2]], abs=1e-12)
        sol = inverse_kinematics(robot, target, 0.5 * (limits.lower + limits.upper), restarts=4)
        assert hand_transform(robot, sol.q)[:3, 3] == pytest.approx(target.position, abs=1e-9)
        assert robot.limits.violation(sol.q) is None


@given(
    st.floats(0.2, 2.0),
    st.floats(0.2, 2.0),
    st.floats(-3.0, 3.0),
    st.floats(0.05, 3.0),
    st.booleans(),
)
def test_planar_2r_round_trip_keeps_the_elbow(
    l1: float, l2: float, q1: float, elbow: float, up: bool
) -> None:
    robot = Robot.planar_arm([l1, l2])
    q = np.array([q1, elbow if up else -elbow])
    target = Pose.of(robot, q, with_orientation=False)
    seed = np.array([0.0, 0.5 if up else -0.5])  # same elbow, far from q
    sol = inverse_kinematics(robot, target, seed, keep_branch=True)
    assert np.sign(sol.q[1]) == np.sign(q[1])
    assert sol.q == pytest.approx(q, abs=1e-7)
    assert hand_transform(robot, sol.q)[:2, 3] == pytest.approx(target.position, abs=1e-9)
