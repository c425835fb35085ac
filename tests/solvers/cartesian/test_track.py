"""Conveyor tracking: the meeting condition and the tracking checked by independent FK."""

from __future__ import annotations

import re

import numpy as np
import pytest

from solvers.cartesian import (
    ConveyorPart,
    certify_track,
    default_min_manipulability,
    plan_track,
)
from solvers.cartesian._track import _feasible, _Planner
from solvers.errors import Infeasible, SolverTimeout
from solvers.kinematics import Pose, Task, hand_transform, preset


def _fk_2r(q: np.ndarray) -> np.ndarray:
    q1, q12 = q[:, 0], q[:, 0] + q[:, 1]
    return np.stack([np.cos(q1) + np.cos(q12), np.sin(q1) + np.sin(q12)], 1)


def test_planar_2r_meets_the_part_and_follows_it() -> None:
    robot = preset("planar_2r")
    start = np.array([0.0, 1.5])
    part = ConveyorPart(np.array([1.5, -0.8]), np.array([0.0, 0.1]))
    threshold = default_min_manipulability(robot)
    result = plan_track(robot, start, part, tracking_time=2.0, min_manipulability=threshold)
    certified, report = certify_track(robot, result)
    assert certified.certificate.ok
    traj = result.motion.trajectory
    t_meet = result.meeting_time
    assert traj.start_time == 0.0
    assert traj.end_time == pytest.approx(t_meet + 2.0, abs=1e-12)
    # at rest at t = 0 in the start configuration
    assert traj.evaluate([0.0])[0] == pytest.approx(start, abs=1e-12)
    assert traj.evaluate([0.0], 1)[0] == pytest.approx([0, 0], abs=1e-12)
    # meeting: hand position by trigonometry, hand velocity by a central difference of it
    hand = _fk_2r(traj.evaluate([t_meet]))[0]
    assert hand == pytest.approx(part.position + t_meet * part.velocity, abs=1e-9)
    h = 1e-6
    after = _fk_2r(traj.evaluate([t_meet + h, t_meet + 2 * h]))
    forward = (-3 * hand + 4 * after[0] - after[1]) / (2 * h)
    assert forward == pytest.approx(part.velocity, abs=1e-6)
    # following: dense trigonometric FK against the part's position
    dense = np.linspace(t_meet, t_meet + 2.0, 4001)
    gap = np.linalg.norm(
        _fk_2r(traj.evaluate(dense)) - (part.position + dense[:, None] * part.velocity), axis=1
    )
    assert gap.max() <= report.bound <= 1e-4
    # limits, by sampling (the certificate does it exactly)
    every = np.linspace(0.0, traj.end_time, 20001)
    assert np.all(np.abs(traj.evaluate(every, 1)) <= robot.limits.velocity * (1 + 1e-9))
    assert np.all(np.abs(traj.evaluate(every, 2)) <= robot.limits.acceleration * (1 + 1e-9))


def test_meeting_time_is_the_earliest_feasible() -> None:
    robot = preset("planar_2r")
    start = np.array([0.0, 1.5])
    part = ConveyorPart(np.array([1.5, -0.8]), np.array([0.0, 0.1]))
    threshold = default_min_manipulability(robot)
    result = plan_track(robot, start, part, tracking_time=2.0, min_manipulability=threshold)
    planner = _Planner(robot, start, part, Task.POSITION, 2.0, 0.05, threshold)
    knots = result.knot_times.size - 1
    assert _feasible(planner, result.meeting_time, knots)[0] is not None
    for earlier in (result.meeting_time - 1e-4, result.meeting_time * 0.9, result.meeting_time / 2):
        candidate, why = _feasible(planner, earlier, knots)
        assert candidate is None and why


def test_six_axis_meeting_pose_and_velocity() -> None:
    robot = preset("ur5e")
    start = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])
    here = Pose.of(robot, start)
    part = ConveyorPart(here.position + np.array([0.1, -0.2, -0.1]), np.array([0.0, 0.1, 0.0]))
    result = plan_track(
        robot, start, part, tracking_time=1.0, min_manipulability=default_min_manipulability(robot)
    )
    certified, _ = certify_track(robot, result)
    assert certified.certificate.ok
    traj = result.motion.trajectory
    t = result.meeting_time
    meet = hand_transform(robot, traj.evaluate([t])[0])
    assert meet[:3, 3] == pytest.approx(part.position + t * part.velocity, abs=1e-9)
    assert meet[:3, :3] == pytest.approx(here.orientation, abs=1e-9)  # orientation held
    h = 1e-6
    ahead = hand_transform(robot, traj.evaluate([t + h])[0])
    assert (ahead[:3, 3] - meet[:3, 3]) / h == pytest.approx(part.velocity, abs=1e-5)


@pytest.mark.parametrize(
    ("position", "velocity", "options", "error", "text"),
    [
        (
            [3.0, -0.8],
            [0.0, 0.1],
            {"max_meeting_time": 5.0},
            Infeasible,
            "up to max_meeting_time = 5 s",
        ),
        ([2.5, 0.0], [1.0, 0.0], {}, Infeasible, "leaves the arm's reach for good"),
        ([1.5, -0.8], [0.0, 0.1], {"time_budget": 0.0}, SolverTimeout, "used its budget of 0 s"),
    ],
)
def test_refusals(
    position: list[float],
    velocity: list[float],
    options: dict[str, float],
    error: type[Exception],
    text: str,
) -> None:
    part = ConveyorPart(np.array(position), np.array(velocity))
    with pytest.raises(error, match=re.escape(text)):
        plan_track(
            preset("planar_2r"),
            np.array([0.0, 1.5]),
            part,
            tracking_time=1.0,
            min_manipulability=0.04,
            **options,
        )
