"""Scene clearance proofs keep to the call's budget: `/v1/scenes/check` and the arm lines."""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import pytest

import service.adapters.cartesian as cartesian
from schemas.arm import SceneCheckRequest
from schemas.cartesian import CartesianRequest, TrackRequest
from schemas.examples.arm import SCENE_CHECK_EXAMPLES
from service.adapters.arm import check_scene_request, scene_clearance_checks
from solvers.errors import SolverTimeout
from solvers.trajectory import PiecewisePolynomial

_START = [0.0, -1.2, 1.5, -1.9, -1.57, 0.0]
_FAR = {
    "objects": [
        {"id": "ball", "type": "sphere", "radius": 0.03, "pose": {"position": [0.4, 0.4, 0.8]}}
    ]
}


def _scene_check() -> SceneCheckRequest:
    return SceneCheckRequest.model_validate(SCENE_CHECK_EXAMPLES["ur5e_trajectory"]["value"])


def test_a_scene_check_with_a_spent_budget_stops_with_solver_timeout() -> None:
    with pytest.raises(SolverTimeout) as caught:
        check_scene_request(_scene_check(), time_budget=0.0)
    assert caught.value.loc == ("time_budget",)
    assert "clearance proof" in str(caught.value)


def test_a_scene_check_within_its_budget_is_proven() -> None:
    answer = check_scene_request(_scene_check(), time_budget=30.0)
    assert answer.trajectory is not None and answer.trajectory.ok is True


def test_the_cartesian_scene_proof_stops_on_a_passed_deadline() -> None:
    coefficients = np.zeros((1, 6, 2))
    coefficients[0, :, 0] = _START  # standing still at the start
    motion = PiecewisePolynomial(np.array([0.0, 1.0]), coefficients)
    robot = CartesianRequest.model_validate(
        {"robot": {"preset": "ur5e"}, "start": _START, "goal": {"position": [0.0, 0.0, 0.5]}}
    ).robot
    scene = SceneCheckRequest.model_validate(
        {"robot": {"preset": "ur5e"}, "scene": _FAR, "configurations": [_START]}
    ).scene
    assert scene_clearance_checks(robot, scene, 0.0, motion)  # no deadline: the proof's lines
    with pytest.raises(SolverTimeout):
        scene_clearance_checks(robot, scene, 0.0, motion, deadline=time.perf_counter() - 1.0)


@pytest.fixture
def deadlines(monkeypatch: pytest.MonkeyPatch) -> list[Any]:
    """The ``deadline`` each Cartesian adapter hands the (real) scene clearance proof."""
    seen: list[Any] = []
    real = cartesian.scene_clearance_checks

    def spy(*args: Any, **kwargs: Any) -> Any:
        seen.append(kwargs.get("deadline"))
        return real(*args, **kwargs)

    monkeypatch.setattr(cartesian, "scene_clearance_checks", spy)
    return seen


def test_a_cartesian_line_gives_its_budget_to_the_scene_proof(deadlines: list[Any]) -> None:
    request = CartesianRequest.model_validate(
        {
            "robot": {"preset": "ur5e"},
            "start": _START,
            "goal": {"position": [-0.4313, -0.0334, 0.2461]},
            "segments": 6,
            "scene": _FAR,
        }
    )
    began = time.perf_counter()
    cartesian.plan_cartesian_request(request, 1000, time_budget=20.0)
    ended = time.perf_counter()
    assert len(deadlines) == 1 and deadlines[0] is not None  # 20 s from the call's start
    assert began + 20.0 <= deadlines[0] <= ended + 20.0


def test_conveyor_tracking_gives_its_budget_to_the_scene_proof(deadlines: list[Any]) -> None:
    request = TrackRequest.model_validate(
        {
            "robot": {"preset": "ur5e"},
            "start": _START,
            "target": {"position": [-0.5313, -0.3334, 0.2461], "velocity": [0.0, 0.1, 0.0]},
            "tracking_time": 1.0,
            "scene": _FAR,
        }
    )
    began = time.perf_counter()
    cartesian.plan_track_request(request, 1000, 20.0)
    ended = time.perf_counter()
    assert len(deadlines) == 1 and deadlines[0] is not None
    assert began + 20.0 <= deadlines[0] <= ended + 20.0
