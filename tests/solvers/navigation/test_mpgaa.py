"""MPGAA* against A* from scratch: every plan exactly as long, however the map changes."""

from __future__ import annotations

import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solvers.errors import SolverTimeout
from solvers.navigation import _mpgaa
from solvers.navigation.dstar_lite import CHUNK
from solvers.navigation.mpgaa import MPGAAStar, octile_to
from solvers.navigation.planners import astar_plan
from solvers.navigation.simulate import SimulationProblem, simulate
from solvers.paths.world import occupancy_from_rows
from tests.solvers.navigation.test_dstar_lite import _assert_same_length


def _consistent(search: MPGAAStar) -> bool:
    """``h[u] <= c(u, v) + h[v]`` on every allowed move, and ``h[goal] == 0``."""
    free, h, cols = search.free, search.h, search.cols
    rows = search.rows
    for u in np.flatnonzero(free):
        i, j = divmod(int(u), cols)
        for m in range(8):
            c = _mpgaa._cost(free, rows, cols, search.corner_cutting, int(u), i, j, m)
            if c < np.inf:
                v = int(u) + int(_mpgaa.DI[m]) * cols + int(_mpgaa.DJ[m])
                if h[u] > c + h[v] + 1e-9:
                    return False
    return bool(h[search.goal] == 0.0)


@settings(max_examples=80, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    rows=st.integers(2, 24),
    cols=st.integers(2, 24),
    density=st.floats(0.0, 0.45),
    corner_cutting=st.booleans(),
)
def test_random_changes_match_astar(
    seed: int, rows: int, cols: int, density: float, corner_cutting: bool
) -> None:
    """Cells flip both ways (freed ones lower the heuristic) while the robot walks; each plan
    is exactly as long as A* from scratch, and the heuristic stays consistent."""
    rng = np.random.default_rng(seed)
    free = rng.random((rows, cols)) >= density
    start, goal = (int(v) for v in rng.integers(0, rows * cols, 2))
    free.reshape(-1)[[start, goal]] = True
    search = MPGAAStar(free, start, goal, corner_cutting=corner_cutting)
    plan = search.plan()
    for _ in range(8):
        if corner_cutting:
            oracle, _ = astar_plan(free, start, goal, corner_cutting=True)
            assert (plan.found, round(plan.cost, 9)) == (oracle.found, round(oracle.cost, 9))
        else:
            _assert_same_length(free, plan.cells, start, goal)
        assert _consistent(search)
        before = free.copy()
        flips = rng.integers(0, rows * cols, int(rng.integers(1, 6)))
        free.reshape(-1)[flips] = ~free.reshape(-1)[flips]
        if plan.found and len(plan.cells) > 1:
            start = int(plan.cells[int(rng.integers(1, len(plan.cells)))])  # jumps, too
        free.reshape(-1)[[start, goal]] = True
        changed = np.flatnonzero(before.reshape(-1) != free.reshape(-1))
        plan = search.repair(changed, start)


def test_unchanged_path_is_reused_with_one_pop() -> None:
    """A change away from the path costs one pop: the robot's stored path is intact."""
    free = np.ones((30, 40), dtype=bool)
    free[5:25, 20] = False  # a wall, so the path is not an octile line
    cols = 40
    search = MPGAAStar(free, 15 * cols + 2, 15 * cols + 37)
    plan = search.plan()
    assert plan.expansions > 1
    free[28, 2] = False
    again = search.repair(np.array([28 * cols + 2]), int(plan.cells[3]))
    assert again.expansions == 1
    assert np.array_equal(again.cells, plan.cells[3:])


def test_free_octile_line_ends_the_search() -> None:
    """In open space the first pop's octile line is free: a plan of one pop, the octile cost."""
    free = np.ones((50, 60), dtype=bool)
    search = MPGAAStar(free, 3 * 60 + 4, 41 * 60 + 55)
    plan = search.plan()
    assert plan.expansions == 1
    assert search.arrays()["learnt"].size == 0  # nothing learnt: a session stores no h
    assert abs(plan.cost - float(octile_to(41 * 60 + 55, 50, 60)[3 * 60 + 4])) < 1e-12
    _assert_same_length(free, plan.cells, 3 * 60 + 4, 41 * 60 + 55)


def test_a_learnt_heuristic_is_raised_and_stays_admissible() -> None:
    """Expanded cells' ``h`` rises above the octile distance, never above the true cost."""
    rng = np.random.default_rng(3)
    free = rng.random((30, 30)) >= 0.2
    free.reshape(-1)[[0, 899]] = True
    search = MPGAAStar(free, 0, 899)
    assert search.plan().found
    raised = search.h > octile_to(899, 30, 30) + 1e-9
    assert raised.any()
    for u in np.flatnonzero(raised)[:40]:
        true, _ = astar_plan(free, int(u), 899)
        assert search.h[u] <= true.cost + 1e-9


def test_freed_cells_lower_the_heuristic() -> None:
    """A wall removed again: ``h`` drops back where the detour is gone, still consistent."""
    free = np.ones((20, 20), dtype=bool)
    cols = 20
    free[2:18, 10] = False
    search = MPGAAStar(free, 10 * cols + 2, 10 * cols + 17)
    first = search.plan()
    wall = np.arange(2, 18) * cols + 10
    free.reshape(-1)[wall] = True
    before = search.h.copy()
    lowered = _mpgaa.lower(
        search.free, search.h, search.nxt, search.heap, search.k1, search.k2, search.pos,
        wall, search.goal, 20, cols, False,
    )  # fmt: skip
    assert lowered >= np.count_nonzero(search.h < before) > 0
    assert (search.pos == -1).all()  # the open list left empty for the next search
    plan = search.repair(wall, 10 * cols + 2)
    assert plan.cost < first.cost - 1
    assert abs(plan.cost - 15.0) < 1e-12
    assert _consistent(search)


def test_no_path_then_a_path_again() -> None:
    """A goal walled off gives no plan; the wall opened, the plan is back and exact."""
    free = np.ones((10, 10), dtype=bool)
    ring = [r * 10 + c for r in range(5, 10) for c in range(5, 10) if r == 5 or c == 5]
    free.reshape(-1)[ring] = False
    search = MPGAAStar(free, 0, 99)
    assert not search.plan().found
    assert not search.path().found
    free.reshape(-1)[55] = True
    plan = search.repair(np.array([55]), 0)
    _assert_same_length(free, plan.cells, 0, 99)


def test_state_round_trip_continues_the_search() -> None:
    """A search rebuilt from its arrays has the same heuristic and pointers, and plans
    exactly as the original would."""
    rng = np.random.default_rng(7)
    free = rng.random((20, 30)) >= 0.25
    free.reshape(-1)[[0, 599]] = True
    one = MPGAAStar(free, 0, 599)
    one.plan()
    two = MPGAAStar(free, 0, 599, state={k: v.copy() for k, v in one.arrays().items()})
    assert len(one.arrays()["learnt"]) > 0  # stored: the cells whose h is not the octile
    assert np.array_equal(two.h, one.h) and np.array_equal(two.nxt, one.nxt)
    free.reshape(-1)[[31, 62, 93]] = False
    changed = np.array([31, 62, 93])
    a, b = one.repair(changed, 0), two.repair(changed, 0)
    assert np.array_equal(a.cells, b.cells) and a.expansions == b.expansions


def test_simulate_with_mpgaa_reaches_the_goal_certified() -> None:
    """The whole loop driven by MPGAA*, A* the oracle at every replan: certified, optimal
    travel on a map with a pocket, and fewer expansions per replan than A*'s."""
    rows = ["." * 40 for _ in range(30)]
    grid = [list(r) for r in rows]
    for i in range(5, 25):
        grid[i][25] = "@"
    for j in range(15, 26):
        grid[5][j] = grid[24][j] = "@"
    truth = occupancy_from_rows(["".join(r) for r in grid], 1.0, (0.0, 0.0), 10**6).blocked
    result = simulate(
        SimulationProblem(
            truth=truth, resolution=1.0, origin=(0.0, 0.0), reach_cells=0.0, start=(15, 2),
            goal=(15, 38), range_cells=4.0, model="rays", planner="mpgaa_star", oracle_every=1,
        )
    )  # fmt: skip
    assert result.status == "reached" and result.certificate.ok
    mpgaa, astar = result.stats
    assert (mpgaa.name, astar.name) == ("mpgaa_star", "astar")
    assert mpgaa.plans == astar.plans > 3
    assert sum(mpgaa.expansions_per_plan[1:]) < sum(astar.expansions_per_plan[1:])


def test_a_search_past_its_deadline_stops_and_the_next_one_is_exact() -> None:
    """A flood of more than one chunk stops at the deadline; the search after it is exact
    (the stopped search left no cell marked open)."""
    free = np.ones((400, 400), dtype=bool)
    cols = 400
    free[395, 395:] = False
    free[395:, 395] = False  # the goal's corner walled off: every other cell is expanded
    goal = 399 * cols + 399
    search = MPGAAStar(free, 0, goal)
    assert free.sum() > 2 * CHUNK
    with pytest.raises(SolverTimeout, match="MPGAA\\* ran out of its time budget"):
        search.plan(deadline=time.perf_counter())
    assert (search.pos == -1).all()
    free[395, 397] = True
    plan = search.repair(np.array([395 * cols + 397]), 0)
    _assert_same_length(free, plan.cells, 0, goal)
