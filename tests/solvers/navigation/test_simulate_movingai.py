"""The whole sense-plan-move loop on a Moving AI maze, every replan checked against A*."""

from __future__ import annotations

import numpy as np

from solvers.navigation.simulate import ORACLE_FIRST, SimulationProblem, oracle_due, simulate
from solvers.paths.world import occupancy_from_rows
from tests.solvers.paths.movingai import read_map, require_data


def test_maze512_discovered_cell_by_cell_reaches_the_goal_with_optimal_repairs() -> None:
    """maze512-1-0, unknown at the start, its longest scenario: every plan is A*'s length.

    No time is asserted (the loop's cost is measured in bench/bench_navigation.py);
    the budget is set out of the way so that a loaded machine cannot fail it.
    """
    require_data()
    truth = occupancy_from_rows(read_map("maze512-1-0.map"), 1.0, (0.0, 0.0), 10**7).blocked
    start, goal = (6, 481), (511, 24)  # the scenario with the largest Manhattan distance
    problem = SimulationProblem(
        truth=truth,
        resolution=1.0,
        origin=(0.0, 0.0),
        reach_cells=0.0,
        start=start,
        goal=goal,
        range_cells=5.0,
        model="disc",
        time_budget=3600.0,
        oracle_every=1,  # compare: A* from scratch at every replan
    )
    result = simulate(problem)
    assert result.status == "reached"
    assert result.certificate.ok, result.certificate.failures()
    dstar, astar = result.stats
    assert (dstar.name, astar.name) == ("dstar_lite", "astar")
    assert dstar.plans == astar.plans == result.replans + 1 > 100
    assert result.length >= result.optimal_length
    np.testing.assert_array_equal(result.travelled_cells[0], start)
    np.testing.assert_array_equal(result.travelled_cells[-1], goal)
    # D* Lite repairs: far fewer expansions than A* from scratch over the loop
    assert dstar.expansions * 5 < astar.expansions


def test_oracle_sample_without_compare() -> None:
    """Without compare the oracle checks the first replans, then every 16th."""
    due = [r for r in range(100) if oracle_due(r, 16)]
    assert due[:ORACLE_FIRST] == list(range(ORACLE_FIRST))
    assert due[ORACLE_FIRST:] == [16, 32, 48, 64, 80, 96]
    assert all(oracle_due(r, 1) for r in range(100))
