"""Per-cell costs on the ``grid`` method: weighted A* against scipy's Dijkstra."""

from __future__ import annotations

import math

import numpy as np
import pytest

from solvers.errors import InvalidInput, NoPath
from solvers.paths import PathProblem, Robot, World, occupancy_from_rows, plan_path
from solvers.paths._astar import Lattice, astar
from tests.solvers.paths.grid_oracles import assert_grid_path_clear, dijkstra_length

MOVES = [(True, False), (True, True), (False, False)]


def _world(free: np.ndarray, resolution: float) -> World:
    rows = ["".join("." if f else "@" for f in row) for row in free]
    grid = occupancy_from_rows(rows, resolution, (0.0, 0.0), 4_000_000)
    return World.build(grid.bounds, grid.obstacles(), grid)


def _case(seed: int) -> tuple[np.ndarray, np.ndarray, tuple[int, int], tuple[int, int]]:
    rng = np.random.default_rng(seed)
    rows, cols = int(rng.integers(2, 26)), int(rng.integers(2, 26))
    free = rng.random((rows, cols)) >= rng.uniform(0.0, 0.35)
    free[0, 0] = True
    cells = np.argwhere(free)
    a, b = cells[rng.integers(len(cells))], cells[rng.integers(len(cells))]
    costs = rng.uniform(1.0, 10.0, (rows, cols))
    return free, costs, (int(a[0]), int(a[1])), (int(b[0]), int(b[1]))


@pytest.mark.parametrize("seed", range(30))
def test_weighted_astar_equals_dijkstra(seed: int) -> None:
    free, costs, start, goal = _case(seed)
    for diagonal, cut in MOVES:
        expected = dijkstra_length(
            free, start, goal, diagonal=diagonal, corner_cutting=cut, costs=costs
        )
        nodes, _, cost = astar(
            free[None], [((0, *start), 0.0)], [((0, *goal), 0.0)],
            diagonal=diagonal, corner_cutting=cut, weights=costs,
        )  # fmt: skip
        if math.isinf(expected):
            assert len(nodes) == 0 and math.isinf(cost)
            continue
        assert cost == pytest.approx(expected, rel=1e-12, abs=1e-12)
        # the returned cells are a walk of allowed moves whose weighted cost is the answer
        cells = nodes[:, 1:]
        steps = np.diff(cells, axis=0)
        assert np.all(np.abs(steps).max(axis=1) == 1)
        assert np.all(free[cells[:, 0], cells[:, 1]])
        walk = (
            np.hypot(steps[:, 0], steps[:, 1])
            * (costs[cells[:-1, 0], cells[:-1, 1]] + costs[cells[1:, 0], cells[1:, 1]])
            / 2
        )
        assert float(walk.sum()) == pytest.approx(expected, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("seed", range(30, 40))
def test_unit_costs_give_the_unweighted_answer(seed: int) -> None:
    free, _, start, goal = _case(seed)
    ones = np.ones(free.shape)
    for diagonal, cut in MOVES:
        plain = astar(
            free[None], [((0, *start), 0.0)], [((0, *goal), 0.0)],
            diagonal=diagonal, corner_cutting=cut,
        )[2]  # fmt: skip
        weighted = astar(
            free[None], [((0, *start), 0.0)], [((0, *goal), 0.0)],
            diagonal=diagonal, corner_cutting=cut, weights=ones,
        )[2]  # fmt: skip
        assert weighted == pytest.approx(plain, rel=1e-12) or math.isinf(plain) == math.isinf(
            weighted
        )


def test_weights_refuse_jump_points_and_bad_values() -> None:
    free = np.ones((1, 3, 3), dtype=bool)
    with pytest.raises(ValueError, match="uniform costs"):
        Lattice(free, jump_points=True, weights=np.ones((3, 3)))
    with pytest.raises(ValueError, match="shape"):
        Lattice(free, weights=np.ones((3, 2)))
    with pytest.raises(ValueError, match="> 0"):
        Lattice(free, weights=np.zeros((3, 3)))
    assert not Lattice(free, weights=np.ones((3, 3))).jump_points


@pytest.mark.parametrize("seed", range(40, 50))
def test_the_grid_method_reports_the_weighted_optimum(seed: int) -> None:
    free, costs, (si, sj), (gi, gj) = _case(seed)
    r = 0.5
    world = _world(free, r)
    start = np.array([(sj + 0.5) * r, (si + 0.5) * r])
    goal = np.array([(gj + 0.5) * r, (gi + 0.5) * r])
    expected = dijkstra_length(free, (si, sj), (gi, gj), costs=costs)
    problem = PathProblem("grid", world, Robot("point"), start, goal, costs=costs)
    if math.isinf(expected):
        with pytest.raises(NoPath):
            plan_path(problem)
        return
    result = plan_path(problem)
    assert result.certificate.ok
    assert result.planned.cost is not None
    assert result.planned.cost == pytest.approx(r * expected, rel=1e-12, abs=1e-12)
    assert "A*" in result.planned.solver and "jump point" not in result.planned.solver
    assert_grid_path_clear(result.path, ~free, resolution=r)


def test_a_start_off_centre_pays_the_mean_cost_of_its_piece() -> None:
    free = np.ones((1, 3), dtype=bool)
    costs = np.array([[1.0, 3.0, 5.0]])
    world = _world(free, 1.0)
    problem = PathProblem(
        "grid", world, Robot("point"), np.array([0.25, 0.5]), np.array([2.5, 0.5]), costs=costs
    )
    result = plan_path(problem)
    # 0.25 m inside cell 0 to its centre (cost 1), then 1 m at (1 + 3) / 2 and 1 m at (3 + 5) / 2
    assert result.planned.cost == pytest.approx(0.25 + 2.0 + 4.0, rel=1e-12)
    assert result.length == pytest.approx(2.25, rel=1e-12)


def test_costs_need_the_occupancys_own_resolution() -> None:
    free = np.ones((4, 4), dtype=bool)
    world = _world(free, 1.0)
    problem = PathProblem(
        "grid", world, Robot("point"), np.array([0.5, 0.5]), np.array([3.5, 3.5]),
        resolution=0.5, costs=np.ones((4, 4)),
    )  # fmt: skip
    with pytest.raises(InvalidInput) as caught:
        plan_path(problem)
    assert caught.value.loc == ("costs",)
