"""Collision-free arm motion: seeds, shortcuts, sequential convex optimization, timing, proof.

1. Start and goal must clear ``margin`` (else :class:`StartInCollision` /
   :class:`GoalInCollision` naming the link, the object and the depth).
2. The straight line in joint space, when its polyline is proven clear
   (:func:`polyline_proof`: the same bound as the certificate, on the
   piecewise-linear path), is the answer's path.
3. Otherwise OMPL RRT-Connect with our compiled collision test (restarted with
   new seeds while the budget lasts), whose path is shortened by random
   shortcuts that keep the polyline proven clear.
4. Timing on a proven polyline: ``time_optimal`` rest to rest along each straight
   piece (``sync = "phase"``: the motion stays on the line), so the timed
   motion is the proven polyline itself; the proof is then run on the returned
   polynomial, as for any answer.
5. When no polyline is proven (a seed grazes an obstacle), the seeds (the RRT
   path, the straight line, two detours) are repaired by :func:`optimize_path`
   (sequential convex optimization) to clear ``margin + safety``, timed by
   ``time_optimal`` through the waypoints (the smooth spline), proven, and
   densified when the proof misses ``margin``.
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
from solvers.arm._tree import tree_connect
from solvers.certificate import BoundaryCondition, Promises
from solvers.errors import (
    GoalInCollision,
    NoPath,
    SolverFailed,
    SolverTimeout,
    StartInCollision,
    WaypathError,
)
from solvers.trajectory import MotionResult, PiecewisePolynomial, TrajectorySpec, plan_trajectory
from solvers.trajectory.time_optimal import JointLimits, State, time_optimal_two_state

__all__ = ["ArmPlan", "check_endpoint", "plan_arm", "polyline_proof", "shortcut", "time_joint_path"]

FloatArray = NDArray[np.float64]

#: Extra clearance [m] the optimizer aims for beyond the margin, room for the timed spline.
SAFETY = 0.01
#: Joint-space spacing [rad] of optimizer waypoints.
WAYPOINT_SPACING = 0.15
#: Clearance [m] the sampling planner's states keep beyond the margin.
RRT_INFLATION = 0.002
#: Share of the remaining budget the compiled RRT-Connect may take before OMPL's turn.
TREE_SHARE = 0.6
#: Share of the remaining budget the shortcuts may take.
SHORTCUT_SHARE = 0.3
#: Proven clearance [m] a polyline keeps beyond the margin (room for rounding in the timing).
POLYLINE_SLACK = 1e-5
#: Share of the budget that must be left to try the smooth timing of a proven polyline.
SMOOTH_SHARE = 0.25
#: Clearance [m] beyond the margin at every point a shortcut's proof checks: a chord
#: that only grazes an obstacle needs deep bisection in its proof and in the certificate.
SHORTCUT_GAP = 5e-4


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


def polyline_proof(model: CollisionModel, path: FloatArray, margin: float) -> ClearanceProof:
    """The clearance proof of the piecewise-linear joint path ``path`` (a unit of time a piece)."""
    h = np.arange(path.shape[0], dtype=float)
    coefficients = np.stack([path[:-1], np.diff(path, axis=0)], axis=2)
    return prove_clearance(model, h, coefficients, margin)


def _polyline_clear(
    model: CollisionModel, path: FloatArray, margin: float, gap: float = POLYLINE_SLACK
) -> bool:
    """Every piece proven clear of ``margin + POLYLINE_SLACK`` by the compiled segment test.

    ``gap``: what every point the proof checks clears beyond the margin.
    """
    threshold = margin + POLYLINE_SLACK
    sample = margin + max(gap, POLYLINE_SLACK)
    return all(model.fast.segment(a, b, threshold, sample) for a, b in itertools.pairwise(path))


def shortcut(
    model: CollisionModel,
    path: FloatArray,
    margin: float,
    *,
    deadline: float,
    attempts: int = 20,
    seed: int = 7,
) -> FloatArray:
    """Shorten a proven-clear polyline by random shortcuts whose pieces are proven clear.

    First drop every vertex whose neighbours see each other (one pass), then try
    ``attempts`` random chords between points on two pieces (OMPL's
    ``shortcutPath`` idea); a chord is kept when it is proven clear and shorter.
    """
    rng = np.random.default_rng(seed)
    path = np.array(path, dtype=float)
    now = time.perf_counter()
    deadline = min(deadline, now + SHORTCUT_SHARE * max(deadline - now, 0.0))
    k = 1
    while k < path.shape[0] - 1 and time.perf_counter() < deadline:
        if _polyline_clear(model, path[[k - 1, k + 1]], margin, SHORTCUT_GAP):
            path = np.delete(path, k, axis=0)
        else:
            k += 1
    for _ in range(attempts):
        if path.shape[0] < 3 or time.perf_counter() > deadline:
            break
        i, j = np.sort(rng.choice(path.shape[0] - 1, size=2, replace=False))
        if j - i < 1:
            continue
        a = path[i] + rng.uniform() * (path[i + 1] - path[i])
        b = path[j] + rng.uniform() * (path[j + 1] - path[j])
        old = np.vstack([a, path[i + 1 : j + 1], b])
        if _length(np.stack([a, b])) >= _length(old) - 1e-9:
            continue
        if _polyline_clear(model, np.stack([a, b]), margin, SHORTCUT_GAP):
            path = np.vstack([path[: i + 1], a, b, path[j + 1 :]])
            keep = [0] + [
                m for m in range(1, path.shape[0]) if np.abs(path[m] - path[m - 1]).max() > 1e-9
            ]
            path = path[keep]
    return path


def _length(path: FloatArray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))


def _time_polyline(
    path: FloatArray, limits: dict[str, FloatArray | None], lower: FloatArray, upper: FloatArray
) -> MotionResult:
    """Time-optimal rest to rest along each straight piece (phase-synchronized: on the line)."""
    dof = path.shape[1]
    jerk = limits.get("jerk")
    joint_limits = JointLimits(
        np.asarray(limits["velocity"], dtype=float),
        np.asarray(limits["acceleration"], dtype=float),
        np.full(dof, math.inf) if jerk is None else np.asarray(jerk, dtype=float),
    )
    t0 = 0.0
    pieces = []
    boundary: list[BoundaryCondition] = []
    for a, b in itertools.pairwise(path):
        piece = time_optimal_two_state(
            State.at_rest(a), State.at_rest(b), joint_limits, sync="phase", t0=t0
        )
        if not piece.formulation.endswith("sync = phase"):
            raise SolverFailed("a straight piece could not be timed along its line", loc=())
        pieces.append(piece)
        boundary += piece.promises.boundary
        t0 = piece.trajectory.end_time
    first = pieces[0].promises
    promises = Promises(
        boundary=boundary,
        continuity_order=min(p.promises.continuity_order for p in pieces),
        limits=first.limits,
        position_bounds=(lower, upper),
    )
    return MotionResult(
        trajectory=PiecewisePolynomial.concatenate([p.trajectory for p in pieces]),
        promises=promises,
        formulation=(
            f"time-optimal rest to rest along each of {len(pieces)} straight joint-space "
            f"piece(s), sync = phase ({pieces[0].formulation})"
        ),
        solver=pieces[0].solver,
        timings={"solve": sum(p.timings.get("solve", 0.0) for p in pieces)},
    )


def _timeout(time_budget: float, tried: list[str]) -> SolverTimeout:
    return SolverTimeout(
        f"no certified motion within time_budget = {time_budget:g} s (tried: "
        f"{'; '.join(tried) or 'nothing'})",
        loc=("time_budget",),
        extras={"tried": tried},
    )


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
    state = _Search(model, limits, margin, deadline, began)
    line = np.stack([start, goal])
    t0 = time.perf_counter()
    if _polyline_clear(model, line, margin):
        state.timings["straight_line"] = time.perf_counter() - t0
        plan = state.finish_polyline("straight_line", line)
        if plan is not None:
            return plan
    else:
        state.timings["straight_line"] = time.perf_counter() - t0
        state.tried.append("straight_line (not proven clear)")
    repair: list[tuple[str, FloatArray]] = []
    inflation = margin + min(RRT_INFLATION, 0.5 * (ends - margin))
    lim = model.arm.robot.limits
    now = time.perf_counter()
    tree = tree_connect(
        model.fast,
        start,
        goal,
        lim.lower,
        lim.upper,
        margin + POLYLINE_SLACK,
        inflation,
        deadline=now + TREE_SHARE * (deadline - now),
    )
    state.timings["rrt_connect (compiled)"] = tree.seconds
    if tree.path is not None:
        t0 = time.perf_counter()
        path = shortcut(model, tree.path, margin, deadline=deadline)
        state.timings["shortcut"] = time.perf_counter() - t0
        plan = state.finish_polyline("rrt_connect (compiled, proven edges)", path)
        if plan is not None:
            return plan
    else:
        state.tried.append(
            f"rrt_connect (compiled; no path in {tree.seconds:.3g} s, {tree.nodes} nodes)"
        )
    now = time.perf_counter()
    if now < deadline - 0.05 * time_budget:
        name = "rrt_connect (OMPL)"
        rrt = rrt_connect(
            model, start, goal, inflation, time_limit=0.8 * (deadline - now), simplify=False
        )
        state.timings[name] = rrt.seconds
        if rrt.path is None:
            state.tried.append(f"{name} (no path in {rrt.seconds:.3g} s, {rrt.checks} checks)")
        elif _polyline_clear(model, rrt.path, margin):
            t0 = time.perf_counter()
            path = shortcut(model, rrt.path, margin, deadline=deadline)
            state.timings["shortcut"] = time.perf_counter() - t0
            plan = state.finish_polyline(name, path)
            if plan is not None:
                return plan
        else:
            state.tried.append(f"{name} (its polyline is not proven clear: repair)")
            repair.append((name, rrt.path))
    seeds = _seeds(start, goal, model)
    repair += [(n, sd) for n, sd in seeds]
    for name, seed in repair:
        # a repair (SCO, timing, proof) does not fit in the last 5 % of the budget
        if time.perf_counter() > deadline - 0.05 * time_budget:
            raise _timeout(time_budget, state.tried)
        plan = state.repair(name, _resample(seed, WAYPOINT_SPACING), target)
        if plan is not None:
            return plan
    if time.perf_counter() > deadline:
        raise _timeout(time_budget, state.tried)
    raise NoPath(
        f"no collision-free motion found clearing margin = {margin:g} m; tried: "
        f"{'; '.join(state.tried)}",
        loc=("goal",),
        extras={"tried": state.tried},
    )


class _Search:
    """What one planning call has tried, its timings, and the two ways to finish."""

    def __init__(
        self,
        model: CollisionModel,
        limits: dict[str, FloatArray | None],
        margin: float,
        deadline: float,
        began: float,
    ) -> None:
        self.model = model
        self.limits = limits
        self.margin = margin
        self.deadline = deadline
        self.began = began
        self.tried: list[str] = []
        self.timings: dict[str, float] = {}
        self.iterations = 0

    def _plan(self, name: str, found: tuple[MotionResult, FloatArray, ClearanceProof]) -> ArmPlan:
        motion, waypoints, proof = found
        self.tried.append(f"{name} (certified)")
        self.timings["total"] = time.perf_counter() - self.began
        return ArmPlan(motion, waypoints, proof, name, self.tried, self.timings, self.iterations)

    def finish_polyline(self, name: str, path: FloatArray) -> ArmPlan | None:
        """Time a proven polyline and prove the timed motion.

        Rest to rest along each piece (the motion is the proven polyline); but
        first, while at least ``SMOOTH_SHARE`` of the budget is left, the smooth
        time-optimal timing through the polyline's vertices when it is faster:
        it leaves the polyline at the corners, so it is kept only when its own
        proof holds (else the rest-to-rest motion is proven and returned).
        """
        lim = self.model.arm.robot.limits
        t0 = time.perf_counter()
        try:
            motion = _time_polyline(path, self.limits, lim.lower, lim.upper)
        except WaypathError:
            self.tried.append(f"{name} (timing failed)")
            return None
        self.timings["time"] = self.timings.get("time", 0.0) + time.perf_counter() - t0
        left = self.deadline - time.perf_counter()
        if path.shape[0] > 2 and left > SMOOTH_SHARE * (self.deadline - self.began):
            smooth = self._smooth(path, motion.trajectory.duration)
            if smooth is not None:
                return self._plan(name, (smooth[0], path, smooth[1]))
        proof = self._prove(motion)
        if proof is None:
            self.tried.append(f"{name} (timed motion not proven clear)")
            return None
        return self._plan(name, (motion, path, proof))

    def _prove(self, motion: MotionResult, give_up: bool = False) -> ClearanceProof | None:
        """The clearance proof of a timed motion, if it holds and stays within the joint limits.

        ``give_up``: stop at the first checked time closer than the margin.
        """
        lim = self.model.arm.robot.limits
        traj = motion.trajectory
        t0 = time.perf_counter()
        proof = prove_clearance(
            self.model,
            traj.breakpoints,
            traj.coefficients,
            self.margin,
            deadline=self.deadline,
            give_up=give_up,
        )
        self.timings["prove"] = self.timings.get("prove", 0.0) + time.perf_counter() - t0
        if proof.ok and _within_limits(traj, lim.lower, lim.upper):
            return proof
        return None

    def _smooth(
        self, path: FloatArray, duration: float
    ) -> tuple[MotionResult, ClearanceProof] | None:
        """The smooth timing through the vertices, when shorter than ``duration`` and proven."""
        lim = self.model.arm.robot.limits
        t0 = time.perf_counter()
        try:
            motion = time_joint_path(path, self.limits, lim.lower, lim.upper)
        except WaypathError:
            return None
        self.timings["time"] = self.timings.get("time", 0.0) + time.perf_counter() - t0
        if motion.trajectory.duration >= duration:
            return None
        proof = self._prove(motion, give_up=True)
        if proof is None:
            self.tried.append("smooth timing through the vertices (not proven clear: rest to rest)")
            return None
        motion = replace(
            motion,
            formulation=(
                "time-optimal through the polyline's vertices (it leaves the polyline at "
                f"the corners; proven clear in its own right): {motion.formulation}"
            ),
        )
        return motion, proof

    def repair(self, name: str, seed: FloatArray, target: float) -> ArmPlan | None:
        """Optimize a seed by SCO, time it through its waypoints and prove it."""
        model = self.model
        t0 = time.perf_counter()
        if _dense_ok(model, seed, target):
            path, clear = seed, True
        else:
            result = optimize_path(model, seed, target, deadline=self.deadline)
            self.iterations += result.iterations
            path = result.path
            clear = result.clear and _dense_ok(
                model, path, self.margin + (target - self.margin) / 2
            )
        self.timings[f"optimize {name}"] = time.perf_counter() - t0
        if not clear:
            self.tried.append(f"{name} (optimizer left a clearance violation)")
            return None
        found = _timed_and_proven(
            model, path, self.limits, self.margin, self.deadline, self.timings
        )
        if found is None:
            self.tried.append(f"{name} (optimized, timed motion not proven clear)")
            return None
        return self._plan(f"{name} (optimized)", found)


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
        proof = prove_clearance(
            model, traj.breakpoints, traj.coefficients, margin, deadline=deadline
        )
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
