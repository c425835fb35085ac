"""Navigation in unknown maps: D* Lite against A* from scratch in the same loop.

On every Moving AI map in ``../shared/data/movingai`` (``MOVINGAI_DIR``
overrides), unknown at the start, with a disc sensor of range 5 and 20 cells,
for the map's longest scenarios: the robot senses, plans on what it knows
(unknown cells free), takes one step along D* Lite's path and replans when
its lattice changed. The same sequence of observations is replayed with A*
from scratch (``solvers.paths._astar``, plain A*, its move mask built outside
the timer): both plan on identical known maps from identical cells, so the
travelled path is one and the same, and every A* plan must be exactly as long
as the D* Lite plan of that moment (counts of straight and diagonal moves).

Columns: replans; expansions per replan (mean and median, the first plan
excluded); search time per replan (median [us]); whole loop (every plan, the
first included): expansions and search time; ratios A* / D* Lite.

PythonRobotics' D* Lite is not a peer here: PythonRobotics is not published
on PyPI (it is a repository of scripts), so it cannot be installed with pip.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from solvers.navigation import UNKNOWN, DStarLite, KnownMap, move_counts
from solvers.navigation.planners import astar_plan
from solvers.navigation.sensor import sense
from solvers.navigation.simulate import SimulationProblem, simulate
from solvers.paths.world import occupancy_from_rows

DATA = Path(
    os.environ.get(
        "MOVINGAI_DIR", Path(__file__).resolve().parents[1].parent / "shared/data/movingai"
    )
)
MAPS = ["arena2.map", "maze512-1-0.map", "random512-10-0.map", "8room_000.map", "Berlin_0_512.map"]
RANGES = (5.0, 20.0)


@dataclass
class Run:
    """One planner over one loop: expansions and search times [s] per plan."""

    expansions: list[int] = field(default_factory=list)
    times: list[float] = field(default_factory=list)
    counts: list[tuple[int, int]] = field(default_factory=list)


def _load(name: str) -> tuple[NDArray[np.bool_], list[tuple[int, int, int, int]]]:
    lines = (DATA / name).read_bytes().decode("ascii").split("\n")
    height = int(lines[1].split()[1])
    blocked = occupancy_from_rows(lines[4 : 4 + height], 1.0, (0.0, 0.0), 10**8).blocked
    scen = []
    for line in (DATA / f"{name}.scen").read_text().splitlines()[1:]:
        f = line.split("\t")
        if len(f) >= 9:
            scen.append((int(f[5]), int(f[4]), int(f[7]), int(f[6])))  # row, col, row, col
    return blocked, scen


def _counts(cells: NDArray[np.int64], cols: int) -> tuple[int, int]:
    return move_counts(np.column_stack([cells // cols, cells % cols]))


def _dstar_loop(
    truth: NDArray[np.bool_], start: int, goal: int, reach: float
) -> tuple[Run, list[tuple[NDArray[np.int64], NDArray[np.int64], int, bool]], list[int]]:
    """The D* Lite loop; the observations (blocked, free, robot, replanned) and the walk."""
    cols = truth.shape[1]
    known = KnownMap(np.full(truth.shape, UNKNOWN, dtype=np.uint8), 1.0, (0.0, 0.0), 0.0)
    run, events, walk = Run(), [], [start]
    robot = start
    search = DStarLite(known.free, start, goal)
    plan = None
    while robot != goal:
        blocked, free = sense(truth, divmod(robot, cols), reach, "disc")
        changed = known.observe(blocked, free)
        replan = plan is None or changed.size > 0
        events.append((blocked, free, robot, replan))
        if replan:
            t0 = time.perf_counter()
            expanded = search.update(changed, robot)
            run.times.append(time.perf_counter() - t0)
            plan = search.path(expanded)
            run.expansions.append(expanded)
            run.counts.append(_counts(plan.cells, cols))
            step = 0
        assert plan is not None and plan.found, "the true map has a path"
        step += 1
        robot = int(plan.cells[step])
        walk.append(robot)
    return run, events, walk


def _astar_replay(
    truth: NDArray[np.bool_],
    goal: int,
    events: list[tuple[NDArray[np.int64], NDArray[np.int64], int, bool]],
) -> Run:
    """A* from scratch at the same moments, on the same known maps."""
    cols = truth.shape[1]
    known = KnownMap(np.full(truth.shape, UNKNOWN, dtype=np.uint8), 1.0, (0.0, 0.0), 0.0)
    run = Run()
    for blocked, free, robot, replan in events:
        known.observe(blocked, free)
        if replan:
            plan, elapsed = astar_plan(known.free, robot, goal)
            run.times.append(elapsed)
            run.expansions.append(plan.expansions)
            run.counts.append(_counts(plan.cells, cols))
    return run


def _row(name: str, reach: float, dstar: Run, astar: Run, walk: int) -> str:
    same = "yes" if dstar.counts == astar.counts else "NO"
    d_exp, a_exp = float(np.mean(dstar.expansions[1:])), float(np.mean(astar.expansions[1:]))
    d_med, a_med = float(np.median(dstar.expansions[1:])), float(np.median(astar.expansions[1:]))
    d_t, a_t = float(np.median(dstar.times[1:])), float(np.median(astar.times[1:]))
    d_mt, a_mt = float(np.mean(dstar.times[1:])), float(np.mean(astar.times[1:]))
    d_all, a_all = sum(dstar.expansions), sum(astar.expansions)
    d_tt, a_tt = sum(dstar.times), sum(astar.times)
    return (
        f"| {name} | {reach:g} | {walk} | {len(dstar.expansions) - 1} | {same} "
        f"| {d_exp:.1f} | {a_exp:.1f} | **{a_exp / max(d_exp, 1e-9):.1f}x** "
        f"| {d_med:.0f} | {a_med:.0f} "
        f"| {d_t * 1e6:.0f} | {a_t * 1e6:.0f} | **{a_t / d_t:.1f}x** "
        f"| {d_mt * 1e6:.0f} | {a_mt * 1e6:.0f} | {a_mt / d_mt:.1f}x "
        f"| {d_all} | {a_all} | {a_all / d_all:.1f}x "
        f"| {d_tt * 1e3:.0f} | {a_tt * 1e3:.0f} | {a_tt / d_tt:.1f}x |"
    )


def main(quick: bool = False) -> str:
    """Run the loops and return the Markdown table."""
    if not DATA.is_dir():
        return f"(Moving AI data folder {DATA} is absent)"
    header = (
        "| map | range | steps | replans | A* lengths = D* Lite's | mean exp/replan D* Lite | A* "
        "| ratio | median exp/replan D* Lite | A* | median us/replan D* Lite | A* | ratio "
        "| mean us/replan D* Lite | A* | ratio "
        "| loop exp D* Lite | A* | ratio | loop search ms D* Lite | A* | ratio |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    )
    lines = [header]
    DStarLite(np.ones((2, 2), dtype=bool), 0, 3).plan()  # compile outside the timers
    astar_plan(np.ones((2, 2), dtype=bool), 0, 3)
    for name in MAPS[:2] if quick else MAPS:
        truth, scen = _load(name)
        cols = truth.shape[1]
        for row_s, col_s, row_g, col_g in scen[-1:]:  # the longest scenario of the file
            start, goal = row_s * cols + col_s, row_g * cols + col_g
            for reach in RANGES:
                dstar, events, walk = _dstar_loop(truth, start, goal, reach)
                astar = _astar_replay(truth, goal, events)
                lines.append(_row(name, reach, dstar, astar, len(walk) - 1))
    return "\n".join([*lines, "", *_simulate_table()])


def _simulate_table() -> list[str]:
    """The service's whole loop (``simulate``) on maze512: A* at every replan or sampled."""
    truth, scen = _load("maze512-1-0.map")
    row_s, col_s, row_g, col_g = scen[-1]
    rows = [
        "| simulate maze512, range 5 | replans | A* checks | loop s | D* Lite search s "
        "| A* search s | certificate |",
        "|---|---|---|---|---|---|---|",
    ]
    for label, every in (("compare (A* every replan)", 1), ("sampled A* (default)", 16)):
        problem = SimulationProblem(
            truth=truth,
            resolution=1.0,
            origin=(0.0, 0.0),
            reach_cells=0.0,
            start=(row_s, col_s),
            goal=(row_g, col_g),
            range_cells=5.0,
            model="disc",
            time_budget=3600.0,
            oracle_every=every,
        )
        t0 = time.perf_counter()
        result = simulate(problem)
        loop = time.perf_counter() - t0
        dstar, astar = result.stats
        rows.append(
            f"| {label} | {result.replans} | {astar.plans} | {loop:.1f} | {dstar.time:.1f} "
            f"| {astar.time:.1f} | {'ok' if result.certificate.ok else 'FAILED'} |"
        )
    return rows


if __name__ == "__main__":
    print(main())
