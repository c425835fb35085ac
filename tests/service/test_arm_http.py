"""Arms among obstacles over HTTP: a URDF Panda in a MoveIt scene, presets, refusals."""

from __future__ import annotations

import httpx
import numpy as np
import pytest

from tests.solvers.arm.mbm import DATA, need_data, problem

pytestmark = pytest.mark.http


def _certified(
    http: httpx.Client, robot: dict, scene: dict, start: list, goal: list, **extra: object
) -> dict:
    """POST /v1/plans/arm (30 s budget) and return the answer, which must be certified."""
    body = {"robot": robot, "scene": scene, "start": start, "goal": goal, "time_budget": 30.0}
    r = http.post("/v1/plans/arm", json=body | extra, timeout=120.0)
    assert r.status_code == 200, r.text[:500]
    answer: dict = r.json()
    assert answer["verification"]["ok"] is True
    return answer


def test_urdf_panda_in_a_moveit_scene_gets_a_certified_motion(http: httpx.Client) -> None:
    need_data()
    world, start, goal = problem("box", 2)
    robot = {
        "urdf": (DATA / "panda_spherized.urdf").read_text(),
        "srdf": (DATA / "panda.srdf").read_text(),
    }
    answer = _certified(http, robot, world, start.tolist(), goal.tolist(), sample_rate=10)
    kinds = {(c["kind"], c["quantity"]) for c in answer["verification"]["checks"]}
    assert ("clearance", "min_distance") in kinds and ("clearance", "self_distance") in kinds
    # the clearance lines say how they were judged: exact (tolerance 0), scale, FCL's error
    for line in answer["verification"]["checks"]:
        if line["kind"] == "clearance":
            assert line["tolerance"] == 0.0 and line["scale"] == 1.0 and line["error"] == 1e-6
            assert line["ok"] is (line["residual"] <= line["tolerance"])
            assert line["actual"] >= line["expected"]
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


def test_a_urdf_with_an_inline_mesh_is_planned_and_checked(http: httpx.Client) -> None:
    from tests.solvers.arm.test_mesh import BLOCK_CENTRE, BLOCK_SIZE, MESHES, URDF

    robot = {"urdf": URDF, "meshes": MESHES}
    scene = {
        "objects": [
            {
                "id": "block",
                "type": "box",
                "size": BLOCK_SIZE.tolist(),
                "pose": {"position": BLOCK_CENTRE.tolist(), "orientation": [1.0, 0.0, 0.0, 0.0]},
            }
        ]
    }
    limits = {"velocity": [1.0, 1.0], "acceleration": [2.0, 2.0]}
    answer = _certified(http, robot, scene, [0.0, 0.0], [3.14159, 0.0], limits=limits, margin=0.01)
    assert answer["min_clearance"] >= 0.01
    # the straight joint line is blocked: the path has a corner
    assert len(answer["path"]) >= 3
    check = http.post(
        "/v1/scenes/check",
        json={
            "robot": robot,
            "scene": scene,
            "margin": 0.01,
            "configurations": [[1.5708, 0.0]],
            "trajectory": {
                "breakpoints": answer["breakpoints"],
                "coefficients": answer["coefficients"],
            },
        },
        timeout=120.0,
    )
    assert check.status_code == 200, check.text[:300]
    result = check.json()
    assert result["trajectory"]["ok"] is True
    assert result["trajectory"]["lower_bound"] >= 0.01
    # stretched toward the block, the outer link's mesh is inside it
    assert result["configurations"][0]["colliding"], result["configurations"][0]
