"""The navigation bench's split of replans into those that made the path dearer and the others."""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import cast

import numpy as np

from bench import bench_navigation
from solvers.navigation.planners import astar_plan
from solvers.navigation.simulate import Simulation, simulate


def _wall_map() -> np.ndarray:
    """30 x 30, a wall across the middle with a gap at one end, out of sight from the start."""
    truth = np.zeros((30, 30), dtype=bool)
    truth[15, :27] = True
    return truth


def test_open_map_has_no_dearer_replan() -> None:
    truth = np.zeros((30, 30), dtype=bool)
    truth[5:8, 20:23] = True  # seen, but off the straight path
    result = simulate(bench_navigation._problem(truth, (2, 2), (27, 5), 4.0, 1))
    raising = bench_navigation._raising(result)
    assert len(raising) == result.replans
    assert not raising.any()


def test_a_wall_across_the_path_makes_replans_dearer() -> None:
    """Each dearer replan's cost is more than the last plan's less the walk; A* agrees."""
    truth = _wall_map()
    result = simulate(bench_navigation._problem(truth, (2, 5), (27, 5), 4.0, 1))
    raising = bench_navigation._raising(result)
    assert raising.any()  # walking along the wall, each step sees more of it
    # A* from scratch at the same moments (the oracle ran at every replan): its costs
    # rise exactly where D* Lite's do
    dstar, astar = result.stats
    assert np.allclose(dstar.costs, astar.costs)
    # the known map never over-states a cost: each plan is at most the true optimum from its cell
    free = ~truth
    for cost, step in zip(dstar.costs, dstar.steps, strict=True):
        row, col = result.travelled_cells[step]
        optimal, _ = astar_plan(free, int(row) * 30 + int(col), 27 * 30 + 5)
        assert cost <= optimal.cost + 1e-9
    row = bench_navigation._split_row("wall", 4.0, result, 1)
    assert f"| {int(raising.sum())} (" in row


def test_the_walk_between_replans_counts_diagonals_as_sqrt_2() -> None:
    """A plan 1 cell cheaper after a diagonal step (of sqrt 2) got dearer by 0.41."""
    diagonal = np.array([[0, 0], [1, 1], [2, 2], [3, 3]])
    stats = SimpleNamespace(costs=[10.0, 10.0 - math.sqrt(2.0), 10.0 - math.sqrt(2.0) - 1.0],
                            steps=[0, 1, 2])  # fmt: skip
    result = cast(Simulation, SimpleNamespace(stats=[stats], travelled_cells=diagonal))
    assert bench_navigation._raising(result).tolist() == [False, True]


def test_the_largest_tenth_of_the_replans() -> None:
    """The split row's last columns: the tenth of replans with most expansions, against A*."""
    result = simulate(bench_navigation._problem(_wall_map(), (2, 5), (27, 5), 4.0, 1))
    planner = np.array(result.stats[0].expansions_per_plan[1:], dtype=float)
    astar = np.array(result.stats[1].expansions_per_plan[1:], dtype=float)
    assert len(planner) >= 10  # a tenth of more than one replan
    top = np.argsort(-planner, kind="stable")[: len(planner) // 10]
    share = planner[top].sum() / planner.sum()
    mine, theirs = planner[top].mean(), astar[top].mean()
    cells = [c.strip() for c in bench_navigation._split_row("wall", 4.0, result, 1).split("|")]
    assert cells[-5:-1] == [f"{share:.0%}", f"{mine:.1f}", f"{theirs:.1f}", f"{theirs / mine:.1f}x"]
    # the largest replans are the dearer ones here: the wall, seen a piece at a time
    assert mine > planner.mean()
