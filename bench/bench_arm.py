"""Arm motion among obstacles: the MotionBenchMaker Panda problems, ours vs OMPL.

Every problem of ``../shared/data/mbm`` (7 families x 15) runs through
``plan_arm`` (seeds, SCO, time-optimal timing, clearance proof) and, in the same
run with the same collision model (spheres, FCL, the same bounds) and the same
time budget, through OMPL RRT-Connect + ``PathSimplifier``, whose path is then
timed by the same time-optimal planner and proven by the same proof (the peer's
answers are not refused when the proof fails: its success is "a path found").
Columns per family: success (ours: certified; OMPL: path found), median and
95th-percentile planning time, joint-space path length, trajectory duration,
proven minimum clearance, and *false*: certified answers that the independent
oracle (:mod:`tests.solvers.arm.oracle`: pinocchio's sphere placements,
closed-form sphere-box and sphere-cylinder distances, scipy's evaluation of the
returned polynomial at ten times the proof's checked times) finds closer than
the margin or than the proven bound. VAMP's published figure (699/699, median 99 us, SIMD
C++ on a Ryzen 9 7950X) is quoted for reference, not reproduced.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from bench._report import target
from schemas.scenes import MoveItScene
from service.adapters.scenes import scene_from_spec
from solvers.arm import (
    CollisionModel,
    arm_preset,
    plan_arm,
    prove_clearance,
    rrt_connect,
    time_joint_path,
)
from solvers.errors import WaypathError
from tests.solvers.arm.mbm import DATA, FAMILIES, problem

BUDGET = 2.0


def _length(path: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))


def _ours(
    model: CollisionModel, start: np.ndarray, goal: np.ndarray, limits: dict, world: dict
) -> dict:
    began = time.perf_counter()
    try:
        plan = plan_arm(model, start, goal, limits, margin=0.0, time_budget=BUDGET)
    except WaypathError as exc:
        return {"ok": False, "time": time.perf_counter() - began, "why": type(exc).__name__}
    elapsed = time.perf_counter() - began
    traj = plan.motion.trajectory
    # re-check the claim with code that shares nothing with the planner
    truth = _oracle_min(world, traj, 10 * plan.proof.samples)
    false = plan.proof.ok and (truth < 0.0 or truth < plan.proof.lower_bound - 1e-9)
    return {
        "ok": plan.proof.ok and not false,
        "false": false,
        "time": elapsed,
        "length": _length(plan.path),
        "duration": traj.duration,
        "clearance": plan.proof.lower_bound,
        "oracle": truth,
        "seed": plan.seed,
        "smooth": plan.motion.formulation.startswith("time-optimal through the polyline's"),
    }


def _oracle_min(world: dict, traj: object, count: int) -> float:
    try:
        from tests.solvers.arm.oracle import Oracle
    except ImportError:  # pinocchio missing: nothing to re-check with
        return float("nan")
    return Oracle(world).min_along(traj, count)  # type: ignore[arg-type]


def _ompl(model: CollisionModel, start: np.ndarray, goal: np.ndarray, limits: dict) -> dict:
    began = time.perf_counter()
    rrt = rrt_connect(model, start, goal, 0.0, time_limit=BUDGET, simplify=True)
    elapsed = time.perf_counter() - began
    if rrt.path is None:
        return {"ok": False, "time": elapsed}
    lim = model.arm.robot.limits
    out: dict = {"ok": True, "time": elapsed, "length": _length(rrt.path)}
    try:
        motion = time_joint_path(rrt.path, limits, lim.lower, lim.upper)
        traj = motion.trajectory
        out["duration"] = traj.duration
        out["clearance"] = prove_clearance(
            model, traj.breakpoints, traj.coefficients, 0.0
        ).lower_bound
    except WaypathError:
        pass
    return out


def _stats(rows: list[dict], key: str, agg: Callable[[np.ndarray], float]) -> str:
    values = np.array([r[key] for r in rows if r["ok"] and key in r], dtype=float)
    return "-" if values.size == 0 else f"{agg(values):.3g}"


def _line(name: str, family: str, rows: list[dict]) -> str:
    solved = sum(r["ok"] for r in rows)
    false = str(sum(r.get("false", False) for r in rows)) if name.startswith("ours") else "-"
    times = np.array([r["time"] for r in rows if r["ok"]])
    med = f"{np.median(times) * 1e3:.0f}" if times.size else "-"
    p95 = f"{np.percentile(times, 95) * 1e3:.0f}" if times.size else "-"
    return (
        f"| {family} | {name} | {solved}/{len(rows)} | {med} | {p95} | "
        f"{_stats(rows, 'length', np.median)} | {_stats(rows, 'duration', np.median)} | "
        f"{_stats(rows, 'clearance', np.min)} | {false} |"
    )


def main(quick: bool = False) -> str:
    """Run every problem (``quick``: the first 2 of each family) and return the table."""
    if not DATA.is_dir():
        return f"(MotionBenchMaker data not found at {DATA})"
    arm = arm_preset("panda")
    lim = arm.robot.limits
    limits = {"velocity": lim.velocity, "acceleration": lim.acceleration, "jerk": None}
    lines = [
        f"Budget {BUDGET:g} s per problem and planner; times in ms (planning + timing + proof "
        "for ours; RRT-Connect + simplification for OMPL); length = joint-space path length "
        "[rad]; duration [s]; clearance = smallest proven bound [m]; false = certified "
        "answers the independent oracle refutes (ours).",
        "",
        "| family | planner | solved | median ms | p95 ms | length | duration | min clearance "
        "| false |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    # compile (or load) the kernels and warm the caches on one problem, untimed
    world, start, goal = problem(FAMILIES[0], 1)
    _ours(
        CollisionModel(arm, scene_from_spec(MoveItScene.model_validate(world))),
        start,
        goal,
        limits,
        world,
    )
    everything: dict[str, list[dict]] = {"ours": [], "ompl": []}
    seeds: dict[str, int] = {}
    for family in FAMILIES:
        ours, peer = [], []
        for index in range(1, 3 if quick else 16):
            world, start, goal = problem(family, index)
            model = CollisionModel(arm, scene_from_spec(MoveItScene.model_validate(world)))
            ours.append(_ours(model, start, goal, limits, world))
            peer.append(_ompl(model, start, goal, limits))
            if ours[-1]["ok"]:
                seeds[ours[-1]["seed"]] = seeds.get(ours[-1]["seed"], 0) + 1
        lines += [_line("ours", family, ours), _line("OMPL RRT-Connect", family, peer)]
        everything["ours"] += ours
        everything["ompl"] += peer
    lines += [
        _line("ours", "all", everything["ours"]),
        _line("OMPL RRT-Connect", "all", everything["ompl"]),
        "",
        f"Winning seeds (ours): {seeds}.",
        f"Timed smoothly through the vertices (proven; else rest to rest along each piece): "
        f"{sum(r.get('smooth', False) for r in everything['ours'] if r['ok'])} of "
        f"{sum(r['ok'] for r in everything['ours'])} certified answers.",
        f"Oracle re-check of every certified answer: smallest true clearance "
        f"{_stats(everything['ours'], 'oracle', np.min)} m.",
        "Reference (VAMP README, not reproduced): 699/699 valid problems of the full set, "
        "median 99 us, SIMD C++ RRT-Connect on an AMD Ryzen 9 7950X.",
    ]
    _targets(everything["ours"], everything["ompl"])
    return "\n".join(lines)


def _targets(ours: list[dict], peer: list[dict]) -> None:
    solved = [r for r in ours if r["ok"]]
    target(
        "arm",
        f"MotionBenchMaker Panda problems certified within {BUDGET:g} s",
        value=100.0 * len(solved) / max(len(ours), 1),
        limit=99.0,
        unit="%",
        better="higher",
    )
    times = [r["time"] for r in solved]
    target(
        "arm",
        "median planning time of a certified answer",
        value=1e3 * float(np.median(times)) if times else float("inf"),
        limit=300.0,
        unit="ms",
    )
    mine = [r["length"] for r in solved]
    theirs = [r["length"] for r in peer if r["ok"] and "length" in r]
    target(
        "arm",
        "median joint-space path length vs OMPL RRT-Connect + simplification",
        value=float(np.median(mine)) if mine else float("inf"),
        limit=float(np.median(theirs)) if theirs else float("nan"),
        unit="rad",
    )
    target(
        "arm",
        "certified answers the independent oracle refutes",
        value=float(sum(r.get("false", False) for r in ours)),
        limit=0.0,
        unit="answers",
    )
