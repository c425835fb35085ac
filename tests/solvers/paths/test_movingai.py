"""Grid paths on the Moving AI benchmark maps equal the scenario files' optimal lengths."""

from __future__ import annotations

import numpy as np
import pytest

from solvers.paths import PathProblem, Robot, World, occupancy_from_rows, plan_path
from tests.solvers.paths.grid_oracles import assert_grid_path_clear
from tests.solvers.paths.movingai import Scenario, map_names, read_map, read_scenarios, require_data

#: Scenarios per map in the fixed sample (evenly spread over the file, so every bucket length).
SAMPLE = 12
EXPECTED_MAPS = {
    "8room_000.map",
    "Berlin_0_512.map",
    "arena2.map",
    "maze512-1-0.map",
    "random512-10-0.map",
}


def _sample(name: str) -> list[Scenario]:
    scenarios = read_scenarios(name)
    step = max(1, len(scenarios) // SAMPLE)
    chosen = [*scenarios[::step][:SAMPLE], scenarios[-1]]
    chosen += [s for s in scenarios if s.optimal == 0.0]  # random512's start == goal line
    return chosen


def test_every_map_is_present() -> None:
    require_data()
    assert set(map_names()) >= EXPECTED_MAPS


def test_berlin_rows_have_crlf_and_parse() -> None:
    require_data()
    rows = read_map("Berlin_0_512.map")
    assert rows[0].endswith("\r")
    grid = occupancy_from_rows(rows, 1.0, (0.0, 0.0), 4_000_000)
    assert grid.shape == (512, 512)


def test_random512_has_a_start_equals_goal_line() -> None:
    require_data()
    assert any(s.optimal == 0.0 and s.start == s.goal for s in read_scenarios("random512-10-0.map"))


@pytest.mark.parametrize("name", sorted(EXPECTED_MAPS))
def test_scenario_lengths(name: str) -> None:
    require_data()
    rows = read_map(name)
    grid = occupancy_from_rows(rows, 1.0, (0.0, 0.0), 4_000_000)
    world = World.build(grid.bounds, grid.obstacles(), grid)
    checked = 0
    for scenario in _sample(name):
        (sx, sy), (gx, gy) = scenario.start, scenario.goal
        start = np.array([sx + 0.5, sy + 0.5])
        goal = np.array([gx + 0.5, gy + 0.5])
        problem = PathProblem("grid", world, Robot("point"), start, goal)
        result = plan_path(problem)
        assert result.certificate.ok
        assert result.length == pytest.approx(scenario.optimal, rel=1e-6, abs=1e-9), (
            f"{name} line {scenario.line}: {result.length} != {scenario.optimal}"
        )
        assert np.array_equal(result.path[0], start) and np.array_equal(result.path[-1], goal)
        assert_grid_path_clear(result.path, grid.blocked)
        checked += 1
    assert checked >= SAMPLE
