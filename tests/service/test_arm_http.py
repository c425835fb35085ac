"""Arms among obstacles over HTTP: a URDF Panda in a MoveIt scene, presets, refusals."""

from __future__ import annotations

import httpx
import numpy as np
import pytest

from tests.solvers.arm.mbm import DATA, need_data, problem

pytestmark = pytest.mark.http


def test_urdf_panda_in_a_moveit_scene_gets_a_certified_motion(http: httpx.Client) -> None:
    need_data()
    world, start, goal = problem("box", 2)
    body = {
        "robot": {
            "urdf": (DATA / "panda_spherized.urdf").read_text(),
            "srdf": (DATA / "panda.srdf").read_text(),
        },
        "scene": world,
        "start": start.tolist(),
        "goal": goal.tolist(),
        "time_budget": 30.0,
        "sample_rate": 10,
    }
    r = http.post("/v1/plans/arm", json=body, timeout=120.0)
    assert r.status_code == 200, r.text[:500]
    answer = r.json()
    assert answer["verification"]["ok"] is True
    kinds = {(c["kind"], c["quantity"]) for c in answer["verification"]["checks"]}
    assert ("clearance", "min_distance") in kinds and ("clearance", "self_distance") in kinds
    assert answer["min_clearance"] >= 0.0
    assert np.allclose(answer["path"][0], start) and np.allclose(answer["path"][-1], goal)
    assert np.allclose(answer["samples"]["position"][-1], goal, atol=1e-9)
    # the same motion, posted back, is proven clear by /v1/scenes/check
    check = http.post(
        "/v1/scenes/check",
        json={
            "robot": {"preset": "panda"},
            "scene": world,
            "trajectory": {
                "breakpoints": answer["breakpoints"],
                "coefficients": answer["coefficients"],
            },
        },
        timeout=120.0,
    )
    assert check.status_code == 200, check.text[:300]
    assert check.json()["trajectory"]["ok"] is True


def test_robots_lists_presets_with_collision_models(http: httpx.Client) -> None:
    robots = {r["name"]: r for r in http.get("/v1/robots").json()["robots"]}
    assert robots["panda"]["collision_model"]["shapes"] == 59
    assert robots["panda"]["joint_names"][0] == "panda_joint1"
    assert len(robots["ur5e"]["limits"]["position"]) == 6


def test_start_in_collision_names_link_object_and_depth(http: httpx.Client) -> None:
    body = {
        "robot": {"preset": "panda"},
        "scene": {
            "objects": [
                {"id": "post", "type": "sphere", "radius": 0.1, "pose": {"position": [0, 0, 0.3]}}
            ]
        },
        "start": [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785],
        "goal": [0.5, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785],
    }
    r = http.post("/v1/plans/arm", json=body)
    assert r.status_code == 422
    problem_body = r.json()
    assert problem_body["type"] == "/problems/start-in-collision"
    assert problem_body["object"] == "post" and problem_body["depth"] > 0
    assert problem_body["link"].startswith("panda_link")


def test_scene_check_refuses_a_trajectory_body_of_the_wrong_shape(http: httpx.Client) -> None:
    body = {
        "robot": {"preset": "panda"},
        "scene": {"objects": [{"id": "post", "type": "sphere", "radius": 0.1,
                               "pose": {"position": [0.5, 0.5, 0.5]}}]},
        "trajectory": {"breakpoints": [0.0, 2.0], "coefficients": [[[0.0]], [[0.0]]]},
    }  # fmt: skip
    r = http.post("/v1/scenes/check", json=body)
    assert r.status_code == 422, r.text
    assert r.json()["errors"][0]["loc"] == ["body", "trajectory", "coefficients"]
    assert "2 pieces" in r.json()["detail"]
    body["trajectory"] = {"breakpoints": [0.0, 2.0], "coefficients": [[[0.0], [0.0, 1.0]]]}
    ragged = http.post("/v1/scenes/check", json=body)
    assert ragged.status_code == 422, ragged.text
