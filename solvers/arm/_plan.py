"""Collision-free arm motion: seeds, sequential convex optimization, timing, proof.

1. Start and goal must clear ``margin`` (else :class:`StartInCollision` /
   :class:`GoalInCollision` naming the link, the object and the depth).
2. Seeds in order: the straight line in joint space; two detours (the line's
   midpoint pushed along fixed random directions); OMPL RRT-Connect with our
   collision model. Each is optimized by :func:`optimize_path` to clear
   ``margin + safety``; the first that does, and whose dense polyline check
   passes, is timed.
3. Timing: ``time_optimal`` through the waypoints (:func:`plan_trajectory`),
   onto the velocity/acceleration (and jerk) limits.
4. Proof: :func:`prove_clearance` on the returned polynomial; when its bound
   misses ``margin`` the waypoints are densified (the timed spline hugs the
   polyline closer) and the motion is timed and proven again.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray

from solvers.arm._certify import ClearanceProof, prove_clearance
from solvers.arm._collision import CollisionModel
from solvers.arm._rrt import rrt_connect
from solvers.arm._sco import optimize_path
from solvers.errors import GoalInCollision, NoPath, SolverTimeout, StartInCollision, WaypathError
from solvers.trajectory import MotionResult, TrajectorySpec, plan_trajectory

__all__ = ["ArmPlan", "check_endpoint", "plan_arm", "time_joint_path"]

FloatArray = NDArray[np.float64]

#: Extra clearance [m] the optimizer aims for beyond the margin, room for the timed spline.
SAFETY = 0.01
#: Joint-space spacing [rad] of optimizer waypoints.
WAYPOINT_SPACING = 0.15


@dataclass
class ArmPlan:
    """A certified-to-be arm motion: the timed motion, its waypoints and its clearance proof."""

    motion: MotionResult
    path: FloatArray
    proof: ClearanceProof
    seed: str
    tried: list[str] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    iterations: int = 0


def check_endpoint(model: CollisionModel, q: FloatArray, margin: float, which: str) -> float:
    """Refuse a start or goal closer than ``margin`` to anything, naming the pair.

    Returns the endpoint's clearance [m] (inf when there is nothing to check).
    """
    contact = model.nearest(model.arm.shape_poses(q)[0])
    if contact is None:
        return math.inf
    if contact.distance >= margin:
        return contact.distance
    link, other = model.names(contact)
    true = model.true_distance(contact)
    kind = "object" if contact.obj is not None else "link"
    error = StartInCollision if which == "start" else GoalInCollision
    limit = margin if contact.obj is not None else 0.0
    what = "penetrates" if true < 0 else f"is within the margin {limit:g} m of"
    raise error(
        f"{which}: link {link!r} {what} {kind} {other!r} (signed distance "
        f"{true:.6g} m, depth {max(-true, 0.0):.6g} m)",
        loc=(which,),
        extras={"link": link, "object": other, "distance": true, "depth": max(-true, 0.0)},
    )


def _resample(path: FloatArray, spacing: float) -> FloatArray:
    """Waypoints along the polyline ``path`` no more than ``spacing`` apart (inf-norm)."""
    out = [path[0]]
    for a, b in itertools.pairwise(path):
        n = max(1, math.ceil(float(np.abs(b - a).max()) / spacing))
        out.extend(a + (b - a) * k / n for k in range(1, n + 1))
    return np.array(out)


def _dense_ok(model: CollisionModel, path: FloatArray, threshold: float) -> bool:
    """Check the polyline at steps that move no point more than 5 mm."""
    pts = [path[0]]
    for a, b in itertools.pairwise(path):
        n = max(1, math.ceil(float(np.abs(b - a) @ model.arm.lever) / 0.005))
        pts.extend(a + (b - a) * k / n for k in range(1, n + 1))
    return all(model.fast(p, threshold) for p in pts)


def time_joint_path(
    path: FloatArray, limits: dict[str, FloatArray | None], lower: FloatArray, upper: FloatArray
) -> MotionResult:
    """Time a joint path (time-optimal through its distinct rows) within the joint bounds [rad]."""
    keep = [0] + [k for k in range(1, len(path)) if np.abs(path[k] - path[k - 1]).max() > 1e-9]
    waypoints = path[keep]
    if waypoints.shape[0] < 2:
        waypoints = np.stack([path[0], path[-1]])
    spec = TrajectorySpec(
        "time_optimal",
        waypoints,
        max_velocity=limits["velocity"],
        max_acceleration=limits["acceleration"],
        max_jerk=limits.get("jerk"),
    )
    motion = plan_trajectory(spec)
    promises = replace(motion.promises, position_bounds=(lower, upper))
    return replace(motion, promises=promises)


def _seeds(
    start: FloatArray, goal: FloatArray, model: CollisionModel
) -> list[tuple[str, FloatArray]]:
    lim = model.arm.robot.limits
    line = _resample(np.stack([start, goal]), WAYPOINT_SPACING)
    rng = np.random.default_rng(20261217)
    out = [("straight_line", line)]
    for k in range(2):
        direction = rng.normal(size=start.size)
        mid = np.clip(
            0.5 * (start + goal) + 0.6 * direction / np.linalg.norm(direction), lim.lower, lim.upper
        )
        out.append((f"detour_{k + 1}", _resample(np.stack([start, mid, goal]), WAYPOINT_SPACING)))
    return out


def plan_arm(
    model: CollisionModel,
    start: FloatArray,
    goal: FloatArray,
    limits: dict[str, FloatArray | None],
    *,
    margin: float = 0.0,
    time_budget: float = 2.0,
) -> ArmPlan:
    """Plan, time and prove a collision-free motion from ``start`` to ``goal`` (joints)."""
    began = time.perf_counter()
    deadline = began + time_budget
    ends = min(
        check_endpoint(model, start, margin, "start"), check_endpoint(model, goal, margin, "goal")
    )
    # the ends are fixed: aim between the margin and what the ends themselves clear
    target = min(margin + SAFETY, margin + 0.9 * (ends - margin))
    tried: list[str] = []
    timings: dict[str, float] = {}
    iterations = 0
    seeds = _seeds(start, goal, model)
    stages: list[tuple[str, FloatArray | None, float]] = [
        (seeds[0][0], seeds[0][1], 0.2),
        ("rrt_connect", None, 0.85),
        (seeds[1][0], seeds[1][1], 0.5),
        (seeds[2][0], seeds[2][1], 1.0),
    ]
    for name, seed, share in stages:
        now = time.perf_counter()
        if now > deadline:
            raise SolverTimeout(
                f"no certified motion within time_budget = {time_budget:g} s (tried: "
                f"{'; '.join(tried) or 'nothing'})",
                loc=("time_budget",),
                extras={"tried": tried},
            )
        stage_deadline = now + share * (deadline - now)
        if seed is None:
            loose = margin + 0.25 * (target - margin)  # narrow passages: the optimizer widens
            rrt = rrt_connect(model, start, goal, loose, time_limit=0.7 * (stage_deadline - now))
            timings["rrt_connect"] = rrt.seconds
            if rrt.path is None:
                tried.append(f"rrt_connect (no path in {rrt.seconds:.3g} s, {rrt.checks} checks)")
                continue
            seed = _resample(rrt.path, WAYPOINT_SPACING)
        t0 = time.perf_counter()
        if _dense_ok(model, seed, target) and name != "rrt_connect":
            path, clear = seed, True
        else:
            result = optimize_path(model, seed, target, deadline=stage_deadline)
            iterations += result.iterations
            path = result.path
            clear = result.clear and _dense_ok(model, path, margin + (target - margin) / 2)
            if not clear and name == "rrt_connect":
                path, clear, name = seed, True, "rrt_connect (unsmoothed)"
        timings[f"optimize {name}"] = time.perf_counter() - t0
        if not clear:
            tried.append(f"{name} (optimizer left a clearance violation)")
            continue
        plan = _timed_and_proven(model, path, limits, margin, deadline, timings)
        if plan is None and name.startswith("rrt_connect") and path is not seed:
            name, plan = (
                "rrt_connect (unsmoothed)",
                _timed_and_proven(model, seed, limits, margin, deadline, timings),
            )
        if plan is None:
            tried.append(f"{name} (timed motion not proven clear)")
            continue
        motion, waypoints, proof = plan
        tried.append(f"{name} (certified)")
        timings["total"] = time.perf_counter() - began
        return ArmPlan(motion, waypoints, proof, name, tried, timings, iterations)
    raise NoPath(
        f"no collision-free motion found clearing margin = {margin:g} m; tried: {'; '.join(tried)}",
        loc=("goal",),
        extras={"tried": tried},
    )


def _timed_and_proven(
    model: CollisionModel,
    path: FloatArray,
    limits: dict[str, FloatArray | None],
    margin: float,
    deadline: float,
    timings: dict[str, float],
) -> tuple[MotionResult, FloatArray, ClearanceProof] | None:
    lim = model.arm.robot.limits
    waypoints = path
    for _ in range(3):
        t0 = time.perf_counter()
        try:
            motion = time_joint_path(waypoints, limits, lim.lower, lim.upper)
        except WaypathError:
            return None
        t1 = time.perf_counter()
        traj = motion.trajectory
        proof = prove_clearance(model, traj.breakpoints, traj.coefficients, margin)
        timings["time"] = timings.get("time", 0.0) + t1 - t0
        timings["prove"] = timings.get("prove", 0.0) + time.perf_counter() - t1
        if proof.ok and _within_limits(traj, lim.lower, lim.upper):
            return motion, waypoints, proof
        if time.perf_counter() > deadline:
            return None
        waypoints = _resample(waypoints, float(np.abs(np.diff(waypoints, axis=0)).max()) / 2.0)
    return None


def _within_limits(traj: object, lower: FloatArray, upper: FloatArray) -> bool:
    """Sampled pre-check (the certificate checks the extrema exactly)."""
    t = np.linspace(traj.breakpoints[0], traj.breakpoints[-1], 400)  # type: ignore[attr-defined]
    q = traj.evaluate(t)  # type: ignore[attr-defined]
    return bool(np.all(q >= lower - 1e-9) and np.all(q <= upper + 1e-9))
