"""The cost estimates' size counts (service/costs.py), without a server."""

from __future__ import annotations

import math

import pytest

from schemas.arm import ArmPlanRequest
from schemas.navigation import SimulationRequest
from schemas.paths import PathRequest
from service.costs import (
    CIRCLE_VERTICES,
    _blocked_runs,
    arm_estimate,
    path_budget,
    path_estimate,
    refuse_over_cap,
    sensed_range_cells,
    simulation_estimate,
    trajectory_estimate,
)
from solvers.errors import TooLarge


@pytest.mark.parametrize(
    ("row", "runs"),
    [("....", 0), ("@", 1), ("@@..@", 2), (".@.@.@", 3), ("T.@@..", 2), ("..GS@@1", 1), (".é.", 1)],
)
def test_blocked_runs_count_every_run_of_blocked_characters(row: str, runs: int) -> None:
    assert _blocked_runs(row) == runs


def _request(**fields: object) -> PathRequest:
    body: dict[str, object] = {"method": "visibility", "robot": {"shape": "point"}}
    body.update({"start": [0.5, 0.5], "goal": [3.5, 0.5]})
    body.update(fields)
    return PathRequest.model_validate(body)


def test_vertices_of_polygons_boxes_circles_and_occupancy_runs() -> None:
    obstacles = [
        {"type": "polygon", "vertices": [[1, 1], [2, 1], [2, 2], [1, 2], [1.5, 1.5]]},
        {"type": "box", "center": [5, 5], "size": [1, 1]},
        {"type": "circle", "center": [8, 8], "radius": 0.5},
    ]
    request = _request(bounds=[0, 0, 10, 10], obstacles=obstacles)
    vertices = 5 + 4 + CIRCLE_VERTICES
    assert path_estimate(request).work == pytest.approx(0.02 * vertices**2)
    grid = _request(occupancy={"rows": [".@@.", "@..@"]})  # three runs, 4 vertices each
    assert path_estimate(grid).work == pytest.approx(0.02 * 12**2)


def test_grid_cells_from_bounds_and_resolution_times_heading_slices() -> None:
    request = _request(method="grid", bounds=[0, 0, 10, 20], resolution=0.5)
    assert path_estimate(request).work == pytest.approx(20 * 40 / 8000)
    turning = _request(
        method="grid",
        bounds=[0, 0, 10, 20],
        resolution=0.5,
        theta_slices=8,
        robot={"shape": "rectangle", "width": 0.2, "length": 0.4},
        start=[0.5, 0.5, 0.0],
        goal=[3.5, 0.5, 0.0],
    )
    assert path_estimate(turning).work == pytest.approx(20 * 40 * 8 / 8000)


def test_the_budget_is_the_time_budget_capped_by_the_setting() -> None:
    assert path_budget(_request(bounds=[0, 0, 4, 1]), 20.0) == 20.0
    assert path_budget(_request(bounds=[0, 0, 4, 1], time_budget=0.5), 20.0) == 0.5
    assert path_budget(_request(bounds=[0, 0, 4, 1], time_budget=60.0), 20.0) == 20.0


def test_refusal_names_estimate_cap_and_setting_and_zero_turns_it_off() -> None:
    estimate = trajectory_estimate("time_optimal", 100, 6, objective="jerk", limited=True)
    assert estimate.work == 100 * (7 + 3)
    refuse_over_cap(estimate, 2.0, 500.0)  # 1000 <= 1000: admitted
    refuse_over_cap(estimate, 1.0, 0.0)  # no estimate at all
    with pytest.raises(TooLarge) as caught:
        refuse_over_cap(estimate, 1.0, 500.0)
    assert caught.value.extras == {"limit": 500.0, "estimate": 1000.0, "time_budget": 1.0}
    assert "max_work_per_second" in str(caught.value)
    assert trajectory_estimate("time_optimal", 2, 6, objective="jerk", limited=True).work == 3.0


def _simulation(truth: dict[str, object], rng: float, goal: list[float]) -> SimulationRequest:
    return SimulationRequest.model_validate(
        {"truth": truth, "start": [0.5, 0.5], "goal": goal, "sensor": {"range": rng}}
    )


def test_a_simulation_is_its_cells_and_its_sensing_along_the_straight_line() -> None:
    rows = ["." * 40] * 30  # 30 x 40 cells of 0.5 m: goal 15 m right, 10 m up: 30 steps at least
    request = _simulation({"rows": rows, "resolution": 0.5}, 2.0, [15.25, 10.25])
    estimate = simulation_estimate(request)
    assert estimate.work == pytest.approx(1200 / 8000 + 30 * math.pi * 4.0**2 / 5e5)
    assert estimate.loc == ("sensor", "range")
    ros: dict[str, object] = {"info": {"width": 40, "height": 30, "resolution": 0.5}}
    ros["data"] = [0] * 1200
    assert simulation_estimate(_simulation(ros, 2.0, [15.25, 10.25])).work == pytest.approx(
        estimate.work
    )


def test_a_sensor_longer_than_the_grid_counts_as_the_grid_diagonal() -> None:
    reach = sensed_range_cells(30, 40)
    assert reach == pytest.approx(51.0)
    far = simulation_estimate(_simulation({"rows": ["." * 40] * 30}, 1e6, [39.5, 29.5]))
    assert far.work == pytest.approx(1200 / 8000 + 39 * math.pi * reach**2 / 5e5)
    assert far.work < 10.0  # a range of 1e6 m is no larger than the diagonal's


def test_an_arm_plan_counts_scene_primitives_and_mesh_faces() -> None:
    body: dict[str, object] = {
        "robot": {"preset": "panda"},
        "start": [0.0] * 7,
        "goal": [0.1] * 7,
    }
    box = {"id": "b", "type": "box", "size": [0.1, 0.1, 0.1]}
    mesh = {
        "id": "m",
        "type": "mesh",
        "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
        "faces": [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]],
    }
    waypath = ArmPlanRequest.model_validate(body | {"scene": {"objects": [box, box, mesh]}})
    assert arm_estimate(waypath).work == pytest.approx(0.35 * 3 + 4 / 200)
    prims = [{"type": "box", "dimensions": [0.1, 0.1, 0.1]}] * 5
    poses = [{"position": [1.0, 0.0, 0.0]}] * 5
    world = [{"id": f"o{k}", "primitives": prims, "primitive_poses": poses} for k in range(3)]
    moveit = ArmPlanRequest.model_validate(body | {"scene": {"collision_objects": world}})
    assert arm_estimate(moveit).work == pytest.approx(0.35 * 15)
    assert arm_estimate(ArmPlanRequest.model_validate(body)).work == 0.0
    with pytest.raises(TooLarge) as caught:  # a time_budget of 0.01 s at 500 a second: 5 units
        refuse_over_cap(arm_estimate(moveit), 0.01, 500.0)
    assert caught.value.loc == ("scene",)
