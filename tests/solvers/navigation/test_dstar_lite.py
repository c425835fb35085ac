"""D* Lite against A* from scratch: every repaired path is exactly as long (octile moves)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solvers.navigation import (
    BLOCKED,
    FREE,
    UNKNOWN,
    DStarLite,
    KnownMap,
    _dstar,
    dilate,
    move_counts,
)
from solvers.navigation.mpgaa import MPGAAStar
from solvers.navigation.planners import astar_plan
from solvers.navigation.sensor import sense
from solvers.paths.world import occupancy_from_rows
from tests.solvers.paths.movingai import read_map, require_data


def _counts(cells: np.ndarray, cols: int) -> tuple[int, int]:
    return move_counts(np.column_stack([cells // cols, cells % cols]))


def _assert_same_length(free: np.ndarray, plan_cells: np.ndarray, start: int, goal: int) -> None:
    """The plan is a valid walk on ``free`` and as long as A* from scratch (exactly)."""
    cols = free.shape[1]
    oracle, _ = astar_plan(free, start, goal, jump_points=False)
    assert (len(plan_cells) > 0) == oracle.found
    if not oracle.found:
        return
    assert plan_cells[0] == start and plan_cells[-1] == goal
    flat = free.reshape(-1)
    assert flat[plan_cells].all()
    i, j = plan_cells // cols, plan_cells % cols
    di, dj = np.diff(i), np.diff(j)
    assert np.all(np.maximum(np.abs(di), np.abs(dj)) == 1)
    diag = (di != 0) & (dj != 0)
    # no corner cutting: both side cells of a diagonal free
    assert flat[(i[:-1] + di)[diag] * cols + j[:-1][diag]].all()
    assert flat[i[:-1][diag] * cols + (j[:-1] + dj)[diag]].all()
    assert _counts(plan_cells, cols) == _counts(oracle.cells, cols)


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    rows=st.integers(2, 24),
    cols=st.integers(2, 24),
    density=st.floats(0.0, 0.45),
)
def test_random_changes_match_astar(seed: int, rows: int, cols: int, density: float) -> None:
    """Cells flip both ways while the robot walks the plan; each repair matches A*."""
    rng = np.random.default_rng(seed)
    free = rng.random((rows, cols)) >= density
    start, goal = (int(v) for v in rng.integers(0, rows * cols, 2))
    free.reshape(-1)[[start, goal]] = True
    search = DStarLite(free, start, goal)
    plan = search.plan()
    _assert_same_length(free, plan.cells, start, goal)
    for _ in range(6):
        before = free.copy()
        flips = rng.integers(0, rows * cols, int(rng.integers(1, 6)))
        free.reshape(-1)[flips] = ~free.reshape(-1)[flips]
        if plan.found and len(plan.cells) > 1:
            start = int(plan.cells[1])
        free.reshape(-1)[[start, goal]] = True
        changed = np.flatnonzero(before.reshape(-1) != free.reshape(-1))
        plan = search.repair(changed, start)
        _assert_same_length(free, plan.cells, start, goal)


def test_state_round_trip_continues_the_search() -> None:
    """A search rebuilt from its arrays repairs exactly as the original would."""
    rng = np.random.default_rng(7)
    free = rng.random((20, 30)) >= 0.25
    free.reshape(-1)[[0, 599]] = True
    one = DStarLite(free, 0, 599)
    one.plan()
    two = DStarLite(free, 0, 599, state={k: v.copy() for k, v in one.arrays().items()})
    free.reshape(-1)[[31, 62, 93]] = False
    changed = np.array([31, 62, 93])
    a, b = one.repair(changed, 0), two.repair(changed, 0)
    assert np.array_equal(a.cells, b.cells) and a.expansions == b.expansions


def test_span_is_above_every_path_cost_and_rounds_below_the_tie() -> None:
    """``SPAN``'s promises: above any path cost on a 4096-cell side, its ulp below ``TIE``."""
    longest = 4096 * 4096 * np.sqrt(2.0)  # every cell once, each move diagonal
    assert _dstar.SPAN - longest > longest
    assert np.spacing(_dstar.SPAN) < _dstar.TIE / 2


def _key_before(a: tuple[float, float], b: tuple[float, float]) -> bool:
    tie = _dstar.TIE
    return a[0] < b[0] - tie or (abs(a[0] - b[0]) <= tie and a[1] < b[1] - tie)


def test_state_of_the_papers_tie_rule_is_reordered_on_load() -> None:
    """A state stored with ``k2 = min(g, rhs)`` (order 1) loads as a heap and repairs right."""
    rng = np.random.default_rng(11)
    free = rng.random((30, 40)) >= 0.2
    start, goal = 0, 30 * 40 - 1
    free.reshape(-1)[[start, goal]] = True
    one = DStarLite(free, start, goal)
    plan = one.plan()
    free.reshape(-1)[plan.cells[3:6]] = False
    one.repair(plan.cells[3:6].copy(), int(plan.cells[1]))
    old = {k: v.copy() for k, v in one.arrays().items() if k != "key_order"}
    size = int(old["scalars"][2])
    nodes = old["heap"][:size]
    k1 = old["k1"][:size]
    k2 = np.minimum(old["g"][nodes], old["rhs"][nodes])  # the paper's second component
    order = np.lexsort((k2, k1))  # a sorted array is a heap under the old order
    old["heap"][:size], old["k1"][:size], old["k2"][:size] = nodes[order], k1[order], k2[order]
    old["pos"][old["heap"][:size]] = np.arange(size)
    two = DStarLite(free, int(plan.cells[1]), goal, state=old)
    h, a1, a2 = two.heap[:size], two.k1[:size], two.k2[:size]
    assert np.array_equal(two.pos[h], np.arange(size))
    for child in range(1, size):
        parent = (child - 1) // 2
        assert not _key_before((a1[child], a2[child]), (a1[parent], a2[parent]))
    assert not np.array_equal(two.k2[:size], k2[order])  # it was re-keyed
    changed = np.flatnonzero(rng.random(free.size) < 0.05)
    free.reshape(-1)[changed] = False
    robot = int(plan.cells[2])
    free.reshape(-1)[[robot, goal]] = True
    a, b = one.repair(changed, robot), two.repair(changed, robot)
    _assert_same_length(free, b.cells, robot, goal)
    assert a.cost == pytest.approx(b.cost, abs=1e-9)


def _pops(search: DStarLite) -> list[int]:
    """The cells ComputeShortestPath takes off its queue, one call per pop."""
    taken = []
    while search.size:
        taken.append(int(search.heap[0]))
        search.size, _expanded, done = _dstar.compute(
            search.free, search.g, search.rhs, search.heap, search.k1, search.k2, search.pos,
            search.size, search.goal, search.start, search.km, search.rows, search.cols,
            search.corner_cutting, 1,
        )  # fmt: skip
        if done:
            break
    return taken


OPEN_CASES = [(60, 90, 0, 60 * 90 - 1), (40, 120, 2400, 2519), (70, 70, 353, 4250)]


@pytest.mark.parametrize(("rows", "cols", "start", "goal"), OPEN_CASES)
def test_first_plan_in_open_space_expands_its_path_alone(
    rows: int, cols: int, start: int, goal: int
) -> None:
    """Ties go to the cell nearest the robot: no band of equal keys is expanded (as A*)."""
    free = np.ones((rows, cols), dtype=bool)
    plan = DStarLite(free, start, goal).plan()
    _assert_same_length(free, plan.cells, start, goal)
    assert plan.expansions == len(plan.cells) - 1  # every cell of the path but the robot's


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_no_cell_is_expanded_twice_for_an_ulp(seed: int) -> None:
    """A cost reached again in another order of sums (an ulp apart) is no change."""
    rng = np.random.default_rng(seed)
    free = rng.random((80, 80)) >= 0.2
    free.reshape(-1)[[0, 80 * 80 - 1]] = True
    search = DStarLite(free, 80 * 80 - 1, 0)
    taken = _pops(search)
    assert len(taken) == len(set(taken))
    _assert_same_length(free, search.path().cells, 80 * 80 - 1, 0)


@pytest.mark.parametrize("reach", [0.0, 0.3, 0.7, 2.3, 7.5, 60.0])
def test_incremental_dilation_equals_whole_map(reach: float) -> None:
    """The known map's cell-by-cell lattice update equals dilating the whole map again.

    Cells turn blocked and free again (both ways), some reported both ways in
    one observation; the changed cells are exactly those that differ, in
    row-major order. 60 cells is wider than the map: everything stays blocked.
    """
    rng = np.random.default_rng(3)
    state = rng.choice(
        np.array([UNKNOWN, FREE, BLOCKED], dtype=np.uint8), (40, 50), p=[0.6, 0.3, 0.1]
    )
    known = KnownMap(state, 1.0, (0.0, 0.0), reach)
    assert np.array_equal(known.free, ~dilate(known.state == BLOCKED, reach))
    for _ in range(40):
        blocked = rng.integers(0, state.size, int(rng.integers(0, 6)))
        free = np.concatenate([rng.integers(0, state.size, 4), blocked[:1]])
        before = known.free.copy()
        changed = known.observe(blocked.astype(np.int64), free.astype(np.int64))
        assert (known.state.reshape(-1)[blocked] == BLOCKED).all()
        whole = ~dilate(known.state == BLOCKED, reach)
        assert np.array_equal(known.free, whole)
        assert changed.tolist() == np.flatnonzero(before != whole).tolist()


def test_rays_stop_at_the_first_blocked_cell() -> None:
    """A wall hides the cells behind it from rays, not from the disc."""
    truth = np.zeros((11, 11), dtype=bool)
    truth[:, 7] = True
    blocked, free = sense(truth, (5, 5), 5.0, "rays")
    seen = set(blocked.tolist()) | set(free.tolist())
    assert 5 * 11 + 7 in blocked.tolist() and 5 * 11 + 8 not in seen
    blocked_d, free_d = sense(truth, (5, 5), 5.0, "disc")
    assert 5 * 11 + 8 in free_d.tolist() and 5 * 11 + 10 in free_d.tolist()
    assert seen < set(blocked_d.tolist()) | set(free_d.tolist())
    # everything within range and nothing beyond it
    assert all((c // 11 - 5) ** 2 + (c % 11 - 5) ** 2 <= 25 for c in free_d.tolist())


@pytest.mark.parametrize("search_type", [DStarLite, MPGAAStar])
def test_movingai_map_discovered_cell_by_cell(search_type: type[DStarLite | MPGAAStar]) -> None:
    """On a Moving AI map, unknown at start, every repair while walking matches A* (D* Lite's
    repairs and MPGAA*'s searches alike)."""
    require_data()
    truth = occupancy_from_rows(read_map("arena2.map"), 1.0, (0.0, 0.0), 10**7).blocked
    cols = truth.shape[1]
    known = KnownMap(np.full(truth.shape, UNKNOWN, dtype=np.uint8), 1.0, (0.0, 0.0), 0.0)
    start, goal = 112 * cols + 5, 181 * cols + 275  # the last scenario of arena2.map.scen
    assert not truth.reshape(-1)[[start, goal]].any()
    known.observe(*sense(truth, divmod(start, cols), 5.0, "rays"))
    search = search_type(known.free, start, goal)
    plan = search.plan()
    robot, repairs = start, 0
    while robot != goal and repairs < 40:
        robot = int(plan.cells[1])
        changed = known.observe(*sense(truth, divmod(robot, cols), 5.0, "rays"))
        if changed.size:
            plan = search.repair(changed, robot)
            _assert_same_length(known.free, plan.cells, robot, goal)
            repairs += 1
        else:
            plan.cells = plan.cells[1:]
    assert repairs > 10


def test_astar_planner_mask_refresh_equals_a_fresh_lattice() -> None:
    """The A* planner's windowed move-mask refresh gives A* on a freshly built lattice."""
    from solvers.navigation.planners import AStarPlanner
    from solvers.paths._astar import move_mask

    rng = np.random.default_rng(11)
    free = np.ones((30, 40), dtype=bool)
    planner = AStarPlanner(free, 30 * 40 - 1, corner_cutting=False)
    planner.replan(np.zeros(0, dtype=np.int64), 0)
    for _ in range(30):
        before = free.copy()
        flips = rng.integers(1, free.size - 1, int(rng.integers(1, 8)))
        free.reshape(-1)[flips] = ~free.reshape(-1)[flips]
        changed = np.flatnonzero(before.reshape(-1) != free.reshape(-1))
        plan, _ = planner.replan(changed, 0)
        assert planner.lattice is not None
        assert np.array_equal(
            planner.lattice.flat_mask, move_mask(free[None], True, False).reshape(-1)
        )
        oracle, _ = astar_plan(free, 0, free.size - 1)
        assert plan.found == oracle.found and (not plan.found or plan.cost == oracle.cost)
