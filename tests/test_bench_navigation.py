"""The navigation bench's split of replans into those that made the path dearer and the others."""

from __future__ import annotations

import numpy as np

from bench import bench_navigation
from solvers.navigation.planners import astar_plan
from solvers.navigation.simulate import simulate


def _wall_map() -> np.ndarray:
    """30 x 30, a wall across the middle with a gap at one end, out of sight from the start."""
    truth = np.zeros((30, 30), dtype=bool)
    truth[15, :27] = True
    return truth


def test_open_map_has_no_dearer_replan() -> None:
    truth = np.zeros((30, 30), dtype=bool)
    truth[5:8, 20:23] = True  # seen, but off the straight path
    result = simulate(bench_navigation._problem(truth, (2, 2), (27, 5), 4.0, 1))
    raising = bench_navigation._raising(result, 30)
    assert len(raising) == result.replans
    assert not raising.any()


def test_a_wall_across_the_path_makes_replans_dearer() -> None:
    """Each dearer replan's cost is more than the last plan's less the walk; A* agrees."""
    truth = _wall_map()
    result = simulate(bench_navigation._problem(truth, (2, 5), (27, 5), 4.0, 1))
    raising = bench_navigation._raising(result, 30)
    assert raising.any()  # walking along the wall, each step sees more of it
    # A* from scratch at the same moments (the oracle ran at every replan): its costs
    # rise exactly where D* Lite's do
    dstar, astar = result.stats
    assert np.allclose(dstar.costs, astar.costs)
    free = ~truth
    optimal, _ = astar_plan(free, 2 * 30 + 5, 27 * 30 + 5, jump_points=False)
    assert dstar.costs[-1] <= optimal.cost + 1e-9  # the known map never over-states a cost
    row = bench_navigation._split_row("wall", 4.0, result, 1, 30)
    assert f"| {int(raising.sum())} (" in row
