"""Navigation in unknown maps: D* Lite against A* from scratch in the same loop.

On every Moving AI map in ``../shared/data/movingai`` (``MOVINGAI_DIR``
overrides), unknown at the start, with a disc sensor of range 5 and 20 cells,
for the map's longest scenario: the service's own loop
(:func:`solvers.navigation.simulate.simulate`) senses, plans on what it knows
(unknown cells free), takes one step along D* Lite's path and replans when its
lattice changed. A* from scratch (plain A*, the numba kernel of ``/v1/paths``,
its move mask refreshed outside the timer) is the loop's oracle: it plans at
the same moments, on the same known map, from the same cell, so the travelled
path is one and the same, and the certificate checks that each of its plans is
exactly as long as D* Lite's (counts of straight and diagonal moves).

A* runs at a sample of the replans: the first 16, then every k-th, with k
chosen so that about :data:`SAMPLE` replans are compared (k = 1, every
replan, on every map but the 1-cell maze); every one of them is checked for
length. D* Lite's per-replan columns are over all its replans (exact); A*'s
over the systematic sample (replans ``k, 2k, ...``; all of them when k = 1):
D* Lite's expansions per replan are heavy-tailed (a few repairs of thousands),
so a sample of its own would misstate its mean (every 7th maze replan: 139
against 80.6 over all). Times: A*'s search with its whole path; D* Lite's repair
with the first ``STEER`` cells of its path (the robot's next steps; the whole
path that A* is compared with is extracted after its clock stopped). The
whole-loop columns of A* are its first plan plus its per-replan mean times
the replans (marked ``~``, an estimate, where k > 1).

The second table splits D* Lite's replans by whether the newly seen cells
made the path dearer (:func:`_raising`): those carry most of its expansions;
and it gives the tenth of the replans with the most expansions.
The third (full runs only) runs the same loops with A* from scratch searching
from the goal to the robot, D* Lite's own direction: what D* Lite's reuse
alone saves, where the first compares it with the best replanner from
scratch (forward A*, which meets the robot's new walls first). It has no
targets: the issue's target is against the first. The fourth drives the loop
with MPGAA* (:mod:`solvers.navigation.mpgaa`), A* from scratch its oracle as
in the first, with the same targets; its travelled paths are its own. The
fifth splits MPGAA*'s replans as the second does D* Lite's.

PythonRobotics' D* Lite is not a peer in this module: PythonRobotics is not
published on PyPI (it is a repository of scripts) and its code is not ours to
commit. It was run once outside the tree, on 64 x 64 windows of these maps
(its list-sorted open list and obstacle scans put the 512 x 512 maps out of
its reach); docs/benchmarks.md gives that run and how it was made.
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from bench._report import target
from solvers.navigation import move_counts
from solvers.navigation.known_map import octile_length
from solvers.navigation.simulate import (
    ORACLE_FIRST,
    ORACLE_SAMPLE,
    Simulation,
    SimulationProblem,
    oracle_due,
    simulate,
)
from solvers.paths.world import occupancy_from_rows

DATA = Path(
    os.environ.get(
        "MOVINGAI_DIR", Path(__file__).resolve().parents[1].parent / "shared/data/movingai"
    )
)
MAPS = ["arena2.map", "maze512-1-0.map", "random512-10-0.map", "8room_000.map", "Berlin_0_512.map"]
RANGES = (5.0, 20.0)
#: replans compared with A* per row (about; more when the first 16 already exceed it)
SAMPLE = 1000
QUICK_SAMPLE = 150
#: replans compared with A* from the goal per row (the third table; full runs only)
FROM_GOAL_SAMPLE = 60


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


def _problem(
    truth: NDArray[np.bool_], start: tuple[int, int], goal: tuple[int, int], reach: float,
    every: int, from_goal: bool = False, planner: str = "dstar_lite",
) -> SimulationProblem:  # fmt: skip
    return SimulationProblem(
        truth=truth, resolution=1.0, origin=(0.0, 0.0), reach_cells=0.0, start=start, goal=goal,
        range_cells=reach, model="disc", time_budget=3600.0, oracle_every=every,
        oracle_from_goal=from_goal, planner=planner,
    )  # fmt: skip


def _sampled(result: Simulation, every: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """A*'s expansions and times at the replans of the systematic sample.

    Replans ``r >= 1`` with ``r % every == 0`` (every replan when ``every`` is 1):
    the first 16 replans, which the oracle also checks, are left out of the
    per-replan figures when sampling, as they are early and larger than most.
    """
    astar = result.stats[1]
    keep = [k for k, _ in _kept(result, every)]
    return np.array(astar.expansions_per_plan, dtype=float)[keep], np.array(astar.times)[keep]


def _kept(result: Simulation, every: int) -> list[tuple[int, int]]:
    """The systematic sample: ``(A*'s plan index, replan number)`` pairs (see :func:`_sampled`)."""
    due = [r for r in range(result.stats[0].plans) if oracle_due(r, every)]
    assert len(due) == result.stats[1].plans
    return [(k, r) for k, r in enumerate(due) if r >= 1 and r % every == 0]


def _per_replan(
    result: Simulation, every: int
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """D* Lite's expansions and times at every replan (exact), A*'s at the sample's."""
    dstar = result.stats[0]
    d_e = np.array(dstar.expansions_per_plan[1:], dtype=float)
    return (d_e, np.array(dstar.times[1:]), *_sampled(result, every))


def _raising(result: Simulation) -> NDArray[np.bool_]:
    """For the planner's replans 1, 2, ...: did the newly seen cells make the path dearer?

    A replan raises the cost when its plan costs more than the last plan's
    cost less what the robot walked along it since (seen cells are only ever
    found blocked: a cost never falls).
    """
    dstar = result.stats[0]
    walk = np.asarray(result.travelled_cells)  # (row, col) pairs
    walked = np.array(
        [
            octile_length(move_counts(walk[a : b + 1]), 1.0)
            for a, b in zip(dstar.steps[:-1], dstar.steps[1:], strict=True)
        ]
    )
    costs = np.array(dstar.costs)
    return costs[1:] > costs[:-1] - walked + 1e-6


def _split_row(name: str, reach: float, result: Simulation, every: int) -> str:
    """Per replan, the ones that made the path dearer apart from the others, and the largest.

    The largest: the tenth of the replans with the most expansions by the
    planner, their share of its expansions (over all its replans), and their
    mean against A*'s at the same replans (the tenth of the sampled replans).
    """
    raising = _raising(result)
    d_e, _d_t, a_e, _a_t = _per_replan(result, every)
    kept = [r - 1 for _, r in _kept(result, every)]
    a_raise = raising[kept]
    cells = []
    for mask_d, mask_a in ((raising, a_raise), (~raising, ~a_raise)):
        d = float(np.mean(d_e[mask_d])) if mask_d.any() else 0.0
        a = float(np.mean(a_e[mask_a])) if mask_a.any() else 0.0
        cells.append(f"{d:.1f} | {a:.1f} | {a / max(d, 1e-9):.1f}x")
    share = float(d_e[raising].sum() / max(d_e.sum(), 1.0))
    tenth = max(1, len(d_e) // 10)
    top_share = float(np.sort(d_e)[::-1][:tenth].sum() / max(d_e.sum(), 1.0))
    sampled = d_e[kept]
    top = np.argsort(-sampled, kind="stable")[: max(1, len(sampled) // 10)]
    d_top, a_top = float(np.mean(sampled[top])), float(np.mean(a_e[top]))
    return (
        f"| {name} | {reach:g} | {len(d_e)} | {int(raising.sum())} ({raising.mean():.0%}) "
        f"| {share:.0%} | {cells[0]} | {cells[1]} "
        f"| {top_share:.0%} | {d_top:.1f} | {a_top:.1f} | {a_top / max(d_top, 1e-9):.1f}x |"
    )


def _split_header(label: str) -> list[str]:
    return [
        f"| map | range | replans | path made dearer | share of {label}'s expansions "
        f"| mean exp {label} (dearer) | A* | ratio | mean exp {label} (others) | A* | ratio "
        f"| largest tenth: share of {label}'s expansions | mean exp {label} | A* | ratio |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]


def _goal_row(name: str, reach: float, result: Simulation, every: int) -> str:
    """D* Lite against A* from scratch searching from the goal (no targets: the reuse alone)."""
    d_e, d_t, a_e, a_t = _per_replan(result, every)
    same = "yes" if result.certificate.ok else "NO"
    d_exp, a_exp = float(np.mean(d_e)), float(np.mean(a_e))
    d_mt, a_mt = float(np.median(d_t)), float(np.median(a_t))
    return (
        f"| {name} | {reach:g} | {result.stats[1].plans - 1} ({len(a_e)}) | {same} "
        f"| {d_exp:.1f} | {a_exp:.1f} | {a_exp / max(d_exp, 1e-9):.1f}x "
        f"| {d_mt * 1e6:.0f} | {a_mt * 1e6:.0f} | {a_mt / d_mt:.1f}x |"
    )


def _row(name: str, reach: float, result: Simulation, every: int, label: str = "D* Lite") -> str:
    dstar, astar = result.stats
    d_e, d_t, a_e, a_t = _per_replan(result, every)
    same = "yes" if result.certificate.ok else "NO"
    d_exp, a_exp = float(np.mean(d_e)), float(np.mean(a_e))
    d_med, a_med = float(np.median(d_e)), float(np.median(a_e))
    d_mt, a_mt = float(np.median(d_t)), float(np.median(a_t))
    d_at, a_at = float(np.mean(d_t)), float(np.mean(a_t))
    # the whole loop: D* Lite measured; A* its first plan plus its mean replan x the replans
    replans = dstar.plans - 1
    a_all = astar.expansions_per_plan[0] + a_exp * replans
    a_tt = astar.times[0] + a_at * replans
    est = "" if every <= 1 else "~"
    what = f"{label} vs A* from scratch per replan, {name} range {reach:g}"
    target("navigation", f"{what}: mean expansions ratio", value=a_exp / max(d_exp, 1e-9),
           limit=10.0, unit="x", better="higher")  # fmt: skip
    target("navigation", f"{what}: median time ratio", value=a_mt / d_mt, limit=5.0,
           unit="x", better="higher")  # fmt: skip
    return (
        f"| {name} | {reach:g} | {len(result.travelled_cells) - 1} | {replans} "
        f"| {astar.plans - 1} ({len(a_e)}) | {same} "
        f"| {d_exp:.1f} | {a_exp:.1f} | **{a_exp / max(d_exp, 1e-9):.1f}x** "
        f"| {d_med:.0f} | {a_med:.0f} "
        f"| {d_mt * 1e6:.0f} | {a_mt * 1e6:.0f} | **{a_mt / d_mt:.1f}x** "
        f"| {d_at * 1e6:.0f} | {a_at * 1e6:.0f} | {a_at / d_at:.1f}x "
        f"| {dstar.expansions} | {est}{a_all:.0f} | {est}{a_all / dstar.expansions:.1f}x "
        f"| {dstar.time * 1e3:.0f} | {est}{a_tt * 1e3:.0f} | {est}{a_tt / dstar.time:.1f}x |"
    )


def main(quick: bool = False) -> str:
    """Run the loops and return the Markdown tables."""
    if not DATA.is_dir():
        return f"(Moving AI data folder {DATA} is absent)"
    began = time.perf_counter()
    lines = [_header("D* Lite")]
    sample = QUICK_SAMPLE if quick else SAMPLE
    tiny = np.zeros((3, 3), dtype=bool)
    for planner in ("dstar_lite", "mpgaa_star"):  # compile outside the timers
        simulate(_problem(tiny, (0, 0), (2, 2), 2.0, 1, planner=planner))
    rows = [(m, r) for m in MAPS for r in RANGES]
    if quick:
        rows = [("arena2.map", 5.0), ("arena2.map", 20.0), ("maze512-1-0.map", 5.0)]
    split = [
        "",
        "Where D* Lite's work goes: its replans split by whether the newly seen cells",
        "made the path dearer (A*'s sampled replans split the same way), and the tenth",
        "of its replans with the most expansions:",
        "",
        *_split_header("D* Lite"),
    ]
    m_split = [
        "",
        "Where MPGAA*'s work goes (its own loop), split the same way:",
        "",
        *_split_header("MPGAA*"),
    ]
    from_goal = [
        "",
        "The same loops with A* from scratch searching from the goal to the robot,",
        "D* Lite's own direction (what its reuse alone saves; no targets):",
        "",
        "| map | range | A* replans (sample) | A* lengths = D* Lite's "
        "| mean exp/replan D* Lite | A* from the goal | ratio "
        "| median us/replan D* Lite | A* from the goal | ratio |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    mpgaa = [
        "",
        "MPGAA* (forward A* with a learnt heuristic, reused paths and free octile lines)",
        "driving the same loop, A* from scratch its oracle (its own travelled path):",
        "",
        _header("MPGAA*"),
    ]
    for name, reach in rows:
        truth, scen = _load(name)
        row_s, col_s, row_g, col_g = scen[-1]  # the longest scenario of the file
        start, goal = (row_s, col_s), (row_g, col_g)
        result, every = _sampled_loop(truth, start, goal, reach, sample, "dstar_lite")
        lines.append(_row(name, reach, result, every))
        m_result, m_every = _sampled_loop(truth, start, goal, reach, sample, "mpgaa_star")
        mpgaa.append(_row(name, reach, m_result, m_every, "MPGAA*"))
        m_split.append(_split_row(name, reach, m_result, m_every))
        split.append(_split_row(name, reach, result, every))
        if not quick:  # a search from the goal meets the robot's walls last: thousands of
            # expansions a replan (40 000 on the maze), so it is sampled thinly
            back = max(1, math.ceil((result.replans + 1) / FROM_GOAL_SAMPLE))
            result = simulate(_problem(truth, start, goal, reach, back, from_goal=True))
            from_goal.append(_goal_row(name, reach, result, back))
    lines += [*split, *(from_goal if not quick else []), *mpgaa, *m_split]
    lines += ["", *_simulate_table(quick)]
    lines += ["", f"(navigation module: {time.perf_counter() - began:.0f} s)"]
    return "\n".join(lines)


def _sampled_loop(
    truth: NDArray[np.bool_], start: tuple[int, int], goal: tuple[int, int], reach: float,
    sample: int, planner: str,
) -> tuple[Simulation, int]:  # fmt: skip
    """The loop with A* at about ``sample`` replans: the result and the sampling step k.

    The planner alone first (A* at the first replans only) tells how many
    replans there are; the loop is deterministic, so the second run has as many.
    """
    replans = simulate(_problem(truth, start, goal, reach, 10**9, planner=planner)).replans
    every = max(1, math.ceil((replans + 1) / sample)) if replans + 1 > ORACLE_FIRST else 1
    return simulate(_problem(truth, start, goal, reach, every, planner=planner)), every


def _header(label: str) -> str:
    return (
        f"| map | range | steps | replans | A* replans (sample) | A* lengths = {label}'s "
        f"| mean exp/replan {label} | A* | ratio | median exp/replan {label} | A* "
        f"| median us/replan {label} | A* | ratio | mean us/replan {label} | A* | ratio "
        f"| loop exp {label} | A* | ratio | loop search ms {label} | A* | ratio |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    )


def _simulate_table(quick: bool = False) -> list[str]:
    """The service's whole loop (``simulate``) on maze512: A* at every replan or sampled."""
    truth, scen = _load("maze512-1-0.map")
    row_s, col_s, row_g, col_g = scen[-1]
    rows = [
        "| simulate maze512, range 5 | replans | A* checks | loop s | D* Lite search s "
        "| A* search s | certificate |",
        "|---|---|---|---|---|---|---|",
    ]
    modes = [("compare (A* every replan)", 1), ("sampled A* (default)", ORACLE_SAMPLE)]
    for label, every in modes[1:] if quick else modes:
        problem = _problem(truth, (row_s, col_s), (row_g, col_g), 5.0, every)
        t0 = time.perf_counter()
        result = simulate(problem)
        loop = time.perf_counter() - t0
        dstar, astar = result.stats
        if every == ORACLE_SAMPLE:
            target("navigation", "simulate maze512 range 5 (default sampling): whole loop",
                   value=loop, limit=20.0, unit="s")  # fmt: skip
        rows.append(
            f"| {label} | {result.replans} | {astar.plans} | {loop:.1f} | {dstar.time:.1f} "
            f"| {astar.time:.1f} | {'ok' if result.certificate.ok else 'FAILED'} |"
        )
    return rows


if __name__ == "__main__":
    print(main())
