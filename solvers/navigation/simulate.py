"""The sense-plan-move loop on a hidden true map, and its certificate.

The robot starts with every cell unknown, senses (:mod:`.sensor`), plans on
what it knows (unknown cells free), takes one lattice step along the plan,
senses again, and replans whenever its lattice changed, until it reaches
the goal, the known map has no path, or (potential field) it is stuck.
``dstar_lite``, ``mpgaa_star`` and ``astar`` plans are cross-checked (A* is the
oracle of the first two, D* Lite of A*): the other planner runs
in the same loop on the same known map from the same cell and is the oracle
of the plan's length (compared exactly, as counts of straight and diagonal
moves), at every replan with ``oracle_every = 1`` (``compare``), else on a
documented sample (:func:`oracle_due`: the first ``ORACLE_FIRST`` replans,
then every ``oracle_every``-th), the oracle fed every change in between.
The certificate also replays every step on the true lattice: both cells
free and, for a diagonal, both side cells.

The steps between two replans (move, sense, update the known map) are one
compiled call (:func:`._step.walk`) into arrays made once per simulation, so
the Python side runs once per replan; the time budget is checked at every
replan and, within a long search, between D* Lite's chunks.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import Certificate, CheckResult, combine
from solvers.errors import (
    GoalInCollision,
    InvalidInput,
    NoPath,
    SolverTimeout,
    StartInCollision,
)
from solvers.navigation._step import look, walk
from solvers.navigation.checks import goal_check, length_check, length_excess, steps_check
from solvers.navigation.dstar_lite import Plan
from solvers.navigation.known_map import UNKNOWN, KnownMap, dilate, move_counts, octile_length
from solvers.navigation.planners import (
    STEER,
    AStarPlanner,
    DStarPlanner,
    MPGAAPlanner,
    astar_plan,
)
from solvers.navigation.potential import PotentialStepper
from solvers.navigation.sensor import disc_offsets, sense

__all__ = [
    "ORACLE_FIRST",
    "ORACLE_SAMPLE",
    "PlannerStats",
    "Simulation",
    "SimulationProblem",
    "oracle_due",
    "simulate",
]

PLANNERS = ("dstar_lite", "mpgaa_star", "astar", "potential_field")

#: without ``compare`` the oracle checks the first replans, then every ORACLE_SAMPLE-th
ORACLE_FIRST, ORACLE_SAMPLE = 16, 16

#: cells of a plan extracted when no oracle compares it (the robot walks few before a change)
PREFIX = STEER


def oracle_due(replan: int, every: int) -> bool:
    """Whether replan ``replan`` (0 = the first plan) is checked against the oracle."""
    return every <= 1 or replan < ORACLE_FIRST or replan % every == 0


@dataclass(frozen=True)
class SimulationProblem:
    """A hidden map, the robot and its sensor, in cells (see :class:`KnownMap`)."""

    truth: NDArray[np.bool_]
    resolution: float
    origin: tuple[float, float]
    reach_cells: float
    start: tuple[int, int]
    goal: tuple[int, int]
    range_cells: float
    model: str
    planner: str = "dstar_lite"
    corner_cutting: bool = False
    time_budget: float = 20.0
    oracle_every: int = ORACLE_SAMPLE  #: 1: the oracle at every replan (``compare``)
    #: the A* oracle of a D* Lite loop searches from the goal to the robot, D* Lite's own
    #: direction (the bench's second baseline; moves are symmetric, so lengths are the same)
    oracle_from_goal: bool = False


@dataclass
class PlannerStats:
    """What one planner did over the loop; times [s] of its searches alone."""

    name: str
    plans: int = 0
    expansions: int = 0
    time: float = 0.0
    expansions_per_plan: list[int] = field(default_factory=list)
    times: list[float] = field(default_factory=list)
    #: each plan's cost [cells] (inf: none) and where the robot was: an index of the travelled cells
    costs: list[float] = field(default_factory=list)
    steps: list[int] = field(default_factory=list)

    def add(self, plan: Plan, elapsed: float, step: int) -> None:
        """Count one plan, made at the travelled path's cell ``step``."""
        self.plans += 1
        self.expansions += plan.expansions
        self.time += elapsed
        self.expansions_per_plan.append(plan.expansions)
        self.times.append(elapsed)
        self.costs.append(plan.cost)
        self.steps.append(step)


@dataclass
class Simulation:
    """The loop's outcome: ``status`` is ``reached``, ``no-path`` or ``stuck``."""

    status: str
    travelled: NDArray[np.float64]
    travelled_cells: NDArray[np.int64]
    length: float
    optimal_length: float
    replans: int
    expansions: int
    stats: list[PlannerStats]
    certificate: Certificate
    notes: list[str]


def _lattice(problem: SimulationProblem) -> tuple[NDArray[np.bool_], int, int]:
    truth_free = ~dilate(problem.truth, problem.reach_cells)
    cols = problem.truth.shape[1]
    start = problem.start[0] * cols + problem.start[1]
    goal = problem.goal[0] * cols + problem.goal[1]
    if not truth_free.reshape(-1)[start]:
        raise StartInCollision(f"start cell {list(problem.start)} is blocked", loc=("start",))
    if not truth_free.reshape(-1)[goal]:
        raise GoalInCollision(f"goal cell {list(problem.goal)} is blocked", loc=("goal",))
    return truth_free, start, goal


def simulate(problem: SimulationProblem) -> Simulation:
    """Run the loop (see the module docstring)."""
    if problem.planner not in PLANNERS:
        raise InvalidInput(
            f"planner = {problem.planner!r} is not one of {PLANNERS}", loc=("planner",)
        )
    deadline = time.perf_counter() + problem.time_budget
    truth_free, start, goal = _lattice(problem)
    _rows, cols = problem.truth.shape
    optimal, _ = astar_plan(
        truth_free,
        start,
        goal,
        corner_cutting=problem.corner_cutting,
        jump_points=not problem.corner_cutting,
    )
    if not optimal.found:
        raise NoPath(
            f"the true map has no path from start {list(problem.start)} "
            f"to goal {list(problem.goal)}",
            loc=("goal",),
        )
    known = KnownMap(
        np.full(problem.truth.shape, UNKNOWN, dtype=np.uint8),
        problem.resolution,
        problem.origin,
        problem.reach_cells,
    )
    if problem.planner == "potential_field":
        return _reactive(problem, known, truth_free, start, goal, optimal, deadline)
    driver_type: type[DStarPlanner | AStarPlanner] = DStarPlanner
    oracle_type: type[DStarPlanner | AStarPlanner] = AStarPlanner
    if problem.planner == "astar":
        driver_type, oracle_type = AStarPlanner, DStarPlanner
    elif problem.planner == "mpgaa_star":
        driver_type = MPGAAPlanner
    driver = driver_type(known.free, goal, problem.corner_cutting)
    oracle: DStarPlanner | AStarPlanner = (
        AStarPlanner(known.free, goal, problem.corner_cutting, from_goal=True)
        if problem.oracle_from_goal and oracle_type is AStarPlanner
        else oracle_type(known.free, goal, problem.corner_cutting)
    )
    stats = [PlannerStats(driver.name), PlannerStats(oracle.name)]
    worst_excess = 0.0
    # the compiled steps' arrays, made once (nothing is allocated per step)
    truth = np.ascontiguousarray(problem.truth, dtype=np.bool_)
    lattice = known.kernel_args()
    changed = lattice[7]
    si, sj = disc_offsets(problem.range_cells)
    sensor = (si, sj, problem.model == "rays", np.empty_like(si), np.empty(len(si), dtype=bool))
    pending = np.empty(truth.size, dtype=np.int64)  # changes the oracle has not seen yet
    pending_mark = np.zeros(truth.size, dtype=np.bool_)
    n_pending = 0
    travelled = np.empty(4096, dtype=np.int64)
    travelled[0] = robot = start
    count = 1
    n_changed = look(truth, start, lattice, sensor)
    plan = None
    replans = -1
    status = "reached"
    step = 0
    while robot != goal:
        _check_time(deadline)
        if plan is None or n_changed:
            due = oracle_due(replans + 1, problem.oracle_every)
            plan, elapsed = driver.replan(
                changed[:n_changed], robot, None if due else PREFIX, deadline
            )
            stats[0].add(plan, elapsed, count - 1)
            replans += 1
            if due:
                check, elapsed = oracle.replan(pending[:n_pending], robot, None, deadline)
                stats[1].add(check, elapsed, count - 1)
                pending_mark[pending[:n_pending]] = False
                n_pending = 0
                excess = length_excess(plan, check, cols, problem.resolution)
                worst_excess = max(worst_excess, excess)
            step = 0
        if not plan.found:
            status = "no-path"
            break
        if step + 1 == len(plan.cells):  # the end of a prefix, short of the goal: extend it
            t0 = time.perf_counter()
            plan, step = driver.extend(robot, PREFIX), 0
            stats[0].time += time.perf_counter() - t0  # the planner's time, not a plan
        if count == len(travelled):
            travelled = np.concatenate([travelled, np.empty_like(travelled)])
        step, count, n_changed, n_pending = walk(
            truth, plan.cells, step, lattice, sensor, travelled, count,
            (pending, pending_mark, n_pending), goal,
        )  # fmt: skip
        robot = int(travelled[count - 1])
    walked = travelled[:count].tolist()
    checks = [
        steps_check(truth_free, walked, cols, problem.corner_cutting),
        length_check(worst_excess, stats[1].plans, stats[0].name, stats[1].name, stats[0].plans),
    ]
    if status == "reached":
        checks.append(goal_check(walked, goal, cols, problem.resolution))
    return _result(problem, known, status, walked, optimal, max(replans, 0), stats, checks)


def _check_time(deadline: float) -> None:
    if time.perf_counter() > deadline:
        raise SolverTimeout("the navigation loop ran out of its time budget", loc=("time_budget",))


def _reactive(
    problem: SimulationProblem,
    known: KnownMap,
    truth_free: NDArray[np.bool_],
    start: int,
    goal: int,
    optimal: Plan,
    deadline: float,
) -> Simulation:
    cols = problem.truth.shape[1]
    stepper = PotentialStepper(known, goal, problem.corner_cutting)
    robot = start
    travelled = [robot]
    known.observe(*sense(problem.truth, problem.start, problem.range_cells, problem.model))
    status = "reached"
    while robot != goal:
        _check_time(deadline)
        nxt = stepper.step(robot)
        if nxt is None:
            status = "stuck"
            break
        robot = nxt
        travelled.append(robot)
        known.observe(
            *sense(problem.truth, (robot // cols, robot % cols), problem.range_cells, problem.model)
        )
    checks = [steps_check(truth_free, travelled, cols, problem.corner_cutting)]
    if status == "reached":
        checks.append(goal_check(travelled, goal, cols, problem.resolution))
    stats = PlannerStats(
        "potential_field", plans=len(travelled) - 1, expansions=stepper.evaluations
    )
    return _result(problem, known, status, travelled, optimal, 0, [stats], checks, stepper.note)


def _result(
    problem: SimulationProblem,
    known: KnownMap,
    status: str,
    travelled: list[int],
    optimal: Plan,
    replans: int,
    stats: list[PlannerStats],
    checks: list[CheckResult],
    note: str | None = None,
) -> Simulation:
    cols = problem.truth.shape[1]
    cells = np.array(travelled, dtype=np.int64)
    pairs = np.column_stack([cells // cols, cells % cols])
    opt = np.column_stack([optimal.cells // cols, optimal.cells % cols])
    notes = [f"{int(np.count_nonzero(known.state != UNKNOWN))} of {known.state.size} cells seen"]
    if note:
        notes.append(note)
    return Simulation(
        status=status,
        travelled=known.centres(pairs),
        travelled_cells=pairs,
        length=octile_length(move_counts(pairs), problem.resolution),
        optimal_length=octile_length(move_counts(opt), problem.resolution),
        replans=replans,
        expansions=stats[0].expansions,
        stats=stats,
        certificate=combine(0.0, checks),
        notes=notes,
    )
