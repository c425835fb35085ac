"""The navigation planners keep to their time budget: past it they stop with solver-timeout.

No clock is asserted: every deadline here is already past when the search
starts, and the searches are too large for one chunk of
:data:`solvers.navigation.dstar_lite.CHUNK` queue pops, so a planner that
looked at its clock only at the end (or never) would answer instead.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from solvers.errors import SolverTimeout
from solvers.navigation import UNKNOWN, DStarLite, KnownMap, move_counts
from solvers.navigation.dstar_lite import CHUNK
from solvers.navigation.planners import astar_plan
from solvers.navigation.session import NavigationSession
from solvers.navigation.simulate import SimulationProblem, simulate

N = 300


def _long_detour() -> np.ndarray:
    """An N x N lattice with a wall across it, open only at its far end: a large search."""
    free = np.ones((N, N), dtype=np.bool_)
    free[N // 2, : N - 2] = False
    return free


def _counts(cells: np.ndarray) -> tuple[int, int]:
    return move_counts(np.column_stack([cells // N, cells % N]))


def test_first_plan_past_its_deadline_stops_and_can_resume() -> None:
    free = _long_detour()
    start, goal = 0, (N - 1) * N
    search = DStarLite(free, start, goal)
    with pytest.raises(SolverTimeout) as caught:
        search.plan(deadline=time.perf_counter() - 1.0)
    assert caught.value.loc == ("time_budget",)
    # the state was left consistent: the same search, continued, is A*'s length
    plan = search.plan()
    oracle, _ = astar_plan(free, start, goal)
    assert plan.found and _counts(plan.cells) == _counts(oracle.cells)
    assert plan.expansions > 0
    fresh = DStarLite(free, start, goal).plan()
    assert fresh.expansions > CHUNK  # the search is larger than one chunk: the clock was read


def test_repair_past_its_deadline_stops() -> None:
    free = np.ones((N, N), dtype=np.bool_)
    start, goal = 0, (N - 1) * N
    search = DStarLite(free, start, goal)
    assert search.plan().found
    free[N // 2, : N - 2] = False
    changed = np.arange(N // 2 * N, N // 2 * N + N - 2, dtype=np.int64)
    with pytest.raises(SolverTimeout):
        search.repair(changed, start, deadline=time.perf_counter() - 1.0)
    plan = search.repair(np.zeros(0, dtype=np.int64), start)  # continued without a deadline
    oracle, _ = astar_plan(free, start, goal)
    assert _counts(plan.cells) == _counts(oracle.cells)


def test_repair_larger_than_a_chunk_continues_to_the_optimum() -> None:
    """Without a deadline, a repair of several chunks goes on to A*'s length."""
    free = np.ones((N, N), dtype=np.bool_)
    start, goal = 0, (N - 1) * N
    search = DStarLite(free, start, goal)
    search.plan()
    free[N // 2, : N - 2] = False
    changed = np.arange(N // 2 * N, N // 2 * N + N - 2, dtype=np.int64)
    plan = search.repair(changed, start)
    assert plan.expansions > 2 * CHUNK
    oracle, _ = astar_plan(free, start, goal)
    assert _counts(plan.cells) == _counts(oracle.cells)


def test_session_open_and_observe_keep_to_the_deadline() -> None:
    state = np.full((N, N), UNKNOWN, dtype=np.uint8)
    known = KnownMap(state, 1.0, (0.0, 0.0), 0.0)
    known.state[N // 2, : N - 2] = 2  # BLOCKED
    known.free[N // 2, : N - 2] = False
    with pytest.raises(SolverTimeout):
        NavigationSession.open(known, (0, 0), (N - 1, 0), False, {}, time.perf_counter() - 1.0)
    open_map = KnownMap(np.full((N, N), UNKNOWN, dtype=np.uint8), 1.0, (0.0, 0.0), 0.0)
    session, plan = NavigationSession.open(open_map, (0, 0), (N - 1, 0), False, {})
    assert plan.found
    wall = np.arange(N // 2 * N, N // 2 * N + N - 2, dtype=np.int64)
    with pytest.raises(SolverTimeout):
        session.observe(wall, np.zeros(0, dtype=np.int64), None, time.perf_counter() - 1.0)


def test_simulate_past_its_budget_stops() -> None:
    truth = np.zeros((40, 40), dtype=np.bool_)
    truth[20, :38] = True
    problem = SimulationProblem(
        truth=truth, resolution=1.0, origin=(0.0, 0.0), reach_cells=0.0, start=(0, 0),
        goal=(39, 0), range_cells=3.0, model="disc", time_budget=1e-6,
    )  # fmt: skip
    with pytest.raises(SolverTimeout) as caught:
        simulate(problem)
    assert "time budget" in caught.value.detail
    done = simulate(SimulationProblem(**{**problem.__dict__, "time_budget": 3600.0}))
    assert done.status == "reached" and done.certificate.ok
