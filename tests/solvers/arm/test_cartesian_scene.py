"""Cartesian lines and conveyor tracking among obstacles: refused where they hit, proven else."""

from __future__ import annotations

import pytest

from schemas.cartesian import CartesianRequest, TrackRequest
from service.adapters.cartesian import plan_cartesian_request, plan_track_request
from solvers.errors import Infeasible

_START = [0.0, -1.2, 1.5, -1.9, -1.57, 0.0]


def _sphere(position: list[float], radius: float = 0.03) -> dict[str, object]:
    return {
        "objects": [
            {"id": "ball", "type": "sphere", "radius": radius, "pose": {"position": position}}
        ]
    }


def _line(scene: dict[str, object], margin: float = 0.0) -> CartesianRequest:
    return CartesianRequest.model_validate(
        {
            "robot": {"preset": "ur5e"},
            "start": _START,
            "goal": {"position": [-0.4313, -0.0334, 0.2461]},
            "segments": 6,
            "scene": scene,
            "margin": margin,
        }
    )


def test_a_line_through_an_obstacle_names_s_link_and_object() -> None:
    # a ball on the line, halfway: the tool flange meets it near s = 0.5
    with pytest.raises(Infeasible) as caught:
        plan_cartesian_request(_line(_sphere([-0.5313, -0.0834, 0.2961])), 1000)
    extras = caught.value.extras
    assert extras["object"] == "ball" and extras["link"] in {"wrist_3_link", "wrist_2_link"}
    assert 0.0 < extras["s"] < 0.6 and extras["distance"] < 0.0


def test_a_clear_line_carries_the_clearance_proof() -> None:
    answer = plan_cartesian_request(_line(_sphere([0.4, 0.4, 0.8]), margin=0.05), 1000)
    checks = {(c.kind, c.quantity): c for c in answer.verification.checks}
    clearance = checks[("clearance", "min_distance")]
    assert answer.verification.ok and clearance.ok
    assert clearance.expected == 0.05 and clearance.actual >= 0.05


def test_tracking_among_obstacles_is_proven_or_refused() -> None:
    body = {
        "robot": {"preset": "ur5e"},
        "start": _START,
        "target": {"position": [-0.5313, -0.3334, 0.2461], "velocity": [0.0, 0.1, 0.0]},
        "tracking_time": 1.0,
    }
    far = plan_track_request(
        TrackRequest.model_validate({**body, "scene": _sphere([0.5, 0.5, 0.9])}), 1000, 30.0
    )
    assert any(c.kind == "clearance" and c.ok for c in far.verification.checks)
    with pytest.raises(Infeasible, match="hits the scene"):
        plan_track_request(
            TrackRequest.model_validate(
                {**body, "scene": _sphere([-0.5313, -0.2834, 0.2461], 0.05)}
            ),
            1000,
            30.0,
        )
