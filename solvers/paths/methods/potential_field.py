"""Potential field: gradient descent on attraction to the goal plus obstacle repulsion.

Configuration ``q`` is ``(x, y)``, or ``(x, y, theta)`` for a turning robot; the
heading is measured in metres of motion through ``reach`` (the robot's largest
radius), so the *motion* of a step is ``|dp| + reach |dtheta|``, a bound on how
far any point of the robot moves.

Potentials (Khatib; the course's local avoidance):

* attraction ``U_att = k/2 |q - q_goal|^2`` near the goal, conic
  (``k d* |q - q_goal|``) beyond ``d* = influence``, so the pull is bounded;
* repulsion of each obstacle ``i`` within the influence radius ``d0``::

      U_i = eta/2 (1/g_i - 1/d0)^2   for g_i < d0,   else 0,

  where ``g_i`` is the gap between the robot's real shape and obstacle ``i``
  minus the clearance, measured by python-fcl (one
  :class:`solvers.paths.collision.FclScene` per nearby obstacle); gradients
  by central differences. ``eta = k d* d0^3 / 4`` balances the largest pull
  at ``g = d0 / 2``.

Descent follows the force ``F = -grad U`` with a bounded step: the motion of a
step is at most ``max_step`` and at most the smallest gap minus a margin (the
certificate's sweep tolerance), so every straight piece keeps the clearance
(distances are 1-Lipschitz in the motion). Within ``d0`` of the goal, a
straight piece to the goal that keeps the clearance by exact distances ends
the descent.

Local minima: no progress towards the goal for ``patience`` steps (or a
vanishing force). Escape: follow the nearest obstacle's boundary (the
gradient turned by 90 degrees, alternately left and right) until closer to
the goal than where it got stuck and the goal pulls away from the wall (for
at most four times the workspace size); at most ``escape_tries`` escapes.
Then, or after ``max_iterations`` steps, a :class:`NoPath` names where it
got stuck. A translating robot whose start and goal lie in different
connected parts of the (polygonal) free space fails fast, before any
descent. The request's time budget bounds everything. The path is finally
shortened greedily where a straight piece keeps the clearance by exact
distances.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry.base import BaseGeometry

from solvers.errors import InvalidInput, NoPath
from solvers.paths._freespace import component_of, no_path_between
from solvers.paths.collision import FclScene
from solvers.paths.cspace import ConfigurationSpace
from solvers.paths.problem import Budget, PathProblem, PlannedPath
from solvers.paths.registry import PATH_METHODS, TURNING_ROBOTS
from solvers.paths.verify import segment_clearances, sweep_tolerance, world_scale
from solvers.paths.world import Robot, World

__all__ = ["FieldSettings", "PotentialField", "descend", "plan_potential_field"]

_FLOAT_OPTIONS = ("influence", "attraction", "max_step")
_INT_OPTIONS = ("max_iterations", "escape_tries", "patience")
_BOOL_OPTIONS = ("simplify",)


@dataclass(frozen=True)
class FieldSettings:
    """Tuning of the field; lengths [m]. Defaults scale with the world's size ``L``.

    ``influence`` (d0, default ``L / 10``), ``attraction`` (k, default 1),
    ``max_step`` (default ``L / 200``), ``max_iterations`` (default 20000),
    ``escape_tries`` (default 6), ``patience`` (steps without progress that
    mark a local minimum, default 40), ``simplify`` (default true).
    """

    influence: float
    attraction: float
    max_step: float
    max_iterations: int
    escape_tries: int
    patience: int
    simplify: bool

    @property
    def repulsion(self) -> float:
        """``eta = k d0^4 / 4`` (``d* = d0``): the repulsion equals the largest pull at d0 / 2."""
        return self.attraction * self.influence**4 / 4.0

    @classmethod
    def from_problem(cls, problem: PathProblem) -> FieldSettings:
        """Read ``problem.options``; unknown names and bad values are :class:`InvalidInput`."""
        scale = world_scale(problem.world)
        options = dict(problem.options)
        known = set(_FLOAT_OPTIONS) | set(_INT_OPTIONS) | set(_BOOL_OPTIONS)
        unknown = sorted(set(options) - known)
        if unknown:
            raise InvalidInput(
                f"options {unknown} are not settings of the potential_field method "
                f"(known: {', '.join(sorted(known))})",
                loc=("options", unknown[0]),
            )
        values: dict[str, float | int | bool] = {
            "influence": scale / 10.0,
            "attraction": 1.0,
            "max_step": scale / 200.0,
            "max_iterations": 20_000,
            "escape_tries": 6,
            "patience": 40,
            "simplify": True,
        }
        limits = {
            "influence": (0.0, 10.0 * scale),
            "attraction": (0.0, 1.0e6),
            "max_step": (0.0, scale),
            "max_iterations": (1, 200_000),
            "escape_tries": (0, 100),
            "patience": (1, 10_000),
        }
        for name, value in options.items():
            if name in _BOOL_OPTIONS:
                if not isinstance(value, bool):
                    raise InvalidInput(
                        f"options.{name} = {value!r} must be true or false", loc=("options", name)
                    )
            elif isinstance(value, bool) or not isinstance(value, int | float):
                raise InvalidInput(
                    f"options.{name} = {value!r} must be a number", loc=("options", name)
                )
            else:
                lo, hi = limits[name]
                integral = name in _INT_OPTIONS
                if integral and not isinstance(value, int):
                    raise InvalidInput(
                        f"options.{name} = {value!r} must be an integer", loc=("options", name)
                    )
                low_ok = value >= lo if integral else value > lo
                if not (low_ok and value <= hi):
                    bound = f">= {lo}" if integral else f"> {lo:g}"
                    raise InvalidInput(
                        f"options.{name} = {value!r} must be {bound} and <= {hi:g}",
                        loc=("options", name),
                    )
            values[name] = value
        return cls(
            influence=float(values["influence"]),
            attraction=float(values["attraction"]),
            max_step=float(values["max_step"]),
            max_iterations=int(values["max_iterations"]),
            escape_tries=int(values["escape_tries"]),
            patience=int(values["patience"]),
            simplify=bool(values["simplify"]),
        )


class PotentialField:
    """Gaps and forces at a configuration (see the module docstring).

    Obstacles near the robot are found with a shapely ``STRtree`` on their
    regions (which contain them); each gets its own FCL scene, built on first
    use, so that its own gap and gradient are measured.
    """

    def __init__(
        self,
        world: World,
        robot: Robot,
        clearance: float,
        goal: NDArray[np.float64],
        settings: FieldSettings,
        turning: bool,
    ) -> None:
        self.world = world
        self.robot = robot
        self.clearance = float(clearance)
        self.goal = np.asarray(goal, dtype=float)
        self.settings = settings
        self.turning = turning
        self.reach = max(robot.reach, 1e-9)
        self.scale = world_scale(world)
        self.obstacles = world.all_obstacles
        self._tree = shapely.STRtree([o.region for o in self.obstacles])
        self._scenes: dict[int, FclScene] = {}
        self._h = min(1e-3 * self.scale, 0.05 * settings.influence)
        self.evaluations = 0

    def shape(self, q: NDArray[np.float64]) -> BaseGeometry:
        """The robot's real shape at ``q`` (a circle robot as its centre)."""
        theta = float(q[2]) if self.turning else None
        return self.robot.footprint(float(q[0]), float(q[1]), theta)

    def motion(self, dq: NDArray[np.float64]) -> float:
        """Largest displacement [m] of a robot point over the straight step ``dq``."""
        planar = math.hypot(float(dq[0]), float(dq[1]))
        return planar + (self.reach * abs(float(dq[2])) if self.turning else 0.0)

    def _scene(self, index: int) -> FclScene:
        if index not in self._scenes:
            self._scenes[index] = FclScene([self.obstacles[index]], half_height=10.0 * self.scale)
        return self._scenes[index]

    def _gap(self, index: int, q: NDArray[np.float64]) -> float:
        self.evaluations += 1
        distance = self._scene(index).signed_distance(self.shape(q), self.robot.inflation)
        return distance - self.clearance

    def nearby(self, q: NDArray[np.float64]) -> NDArray[np.int64]:
        """Obstacles whose region lies within the influence radius of the robot at ``q``."""
        reach = self.settings.influence + self.clearance + self.robot.inflation
        return np.asarray(self._tree.query(self.shape(q), "dwithin", reach), dtype=np.int64)

    def gaps(
        self, q: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
        """Gaps of the nearby obstacles, their gradients (``k x dims``), and the smallest gap.

        With no obstacle nearby the smallest gap is the influence radius (a lower bound).
        """
        dims = q.shape[0]
        idx = self.nearby(q)
        gaps = np.empty(idx.shape[0])
        grads = np.zeros((idx.shape[0], dims))
        steps = [self._h, self._h] + ([self._h / self.reach] if self.turning else [])
        for row, index in enumerate(idx.tolist()):
            gaps[row] = self._gap(index, q)
            for axis in range(dims):
                e = np.zeros(dims)
                e[axis] = steps[axis]
                grads[row, axis] = (self._gap(index, q + e) - self._gap(index, q - e)) / (
                    2 * steps[axis]
                )
        smallest = float(gaps.min()) if gaps.size else self.settings.influence
        return gaps, grads, min(smallest, self.settings.influence)

    def force(
        self, q: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], float, NDArray[np.float64]]:
        """``-grad U`` at ``q``, the smallest gap [m], and the nearest obstacle's gap gradient."""
        s = self.settings
        delta = q - self.goal
        if self.turning:  # the heading in metres of motion; not wrapped (the path's rows aren't)
            delta = delta.copy()
            delta[2] *= self.reach
        dist = float(np.linalg.norm(delta))
        pull = s.attraction * (delta if dist <= s.influence else delta * (s.influence / dist))
        if self.turning:
            pull[2] *= self.reach  # back to the gradient in radians
        force = -pull
        gaps, grads, smallest = self.gaps(q)
        normal = np.zeros(q.shape[0])
        for g, grad in zip(gaps, grads, strict=True):
            if g < s.influence:
                g_safe = max(g, 1e-12 * self.scale)
                force += s.repulsion * (1.0 / g_safe - 1.0 / s.influence) / g_safe**2 * grad
        if gaps.size:
            normal = grads[int(np.argmin(gaps))]
        return force, smallest, normal


@dataclass(frozen=True)
class Descent:
    """Outcome of :func:`descend`: the raw path, counts, and where escapes started."""

    path: NDArray[np.float64]
    iterations: int
    escapes: list[list[float]]
    evaluations: int


def _stuck(
    q: NDArray[np.float64],
    goal: NDArray[np.float64],
    why: str,
    iterations: int,
    escapes: list[list[float]],
) -> NoPath:
    where = ", ".join(f"{v:.6g}" for v in q)
    gap = math.hypot(float(q[0] - goal[0]), float(q[1] - goal[1]))
    return NoPath(
        f"potential_field got stuck at [{where}], {gap:.6g} m from the goal: {why}",
        loc=("goal",),
        extras={
            "stuck_at": [float(v) for v in q],
            "distance_to_goal": gap,
            "iterations": iterations,
            "escapes": escapes,
        },
    )


def _safe_step(
    field: PotentialField, q: NDArray[np.float64], direction: NDArray[np.float64], room: float
) -> NDArray[np.float64] | None:
    """Step along ``direction`` whose motion is at most ``min(max_step, room)``."""
    unit = field.motion(direction)
    length = min(field.settings.max_step, room)
    if unit <= 0.0 or length <= 0.0:
        return None
    return q + direction * (length / unit)


def _goal_in_reach(problem: PathProblem, robot: Robot, q: NDArray[np.float64]) -> bool:
    piece = np.stack([q, problem.goal])
    return bool(segment_clearances(piece, problem.world, robot)[0] >= problem.clearance)


def descend(problem: PathProblem, field: PotentialField, budget: Budget) -> Descent:
    """Gradient descent with local-minimum escapes (see the module docstring)."""
    s = field.settings
    margin = sweep_tolerance(problem.world)
    goal = np.asarray(problem.goal, dtype=float)
    q = np.asarray(problem.start, dtype=float).copy()
    path = [q.copy()]
    best = math.inf
    stall = 0
    escapes: list[list[float]] = []
    following = 0  # 0: descending; +1 / -1: following a wall on that side
    hit = math.inf
    follow_steps = 0
    max_follow = int(4 * field.scale / s.max_step) + 1
    for iteration in range(1, s.max_iterations + 1):
        if iteration % 16 == 0:
            budget.check("potential_field: descent")
        to_goal = math.hypot(float(q[0] - goal[0]), float(q[1] - goal[1]))
        if to_goal <= s.influence and _goal_in_reach(problem, field.robot, q):
            path.append(goal.copy())
            return Descent(np.array(path), iteration, escapes, field.evaluations)
        force, room, normal = field.force(q)
        room -= margin
        if following:
            tangent = np.zeros_like(q)
            tangent[0], tangent[1] = -following * normal[1], following * normal[0]
            target = 0.5 * s.influence
            direction = tangent + 0.5 * (target - room) / target * normal
            if q.shape[0] == 3:
                direction[2] = force[2] / max(float(np.linalg.norm(force)), 1e-300)
            follow_steps += 1
            pull = -(q[:2] - goal[:2])
            if to_goal < hit - 2 * s.max_step and float(np.dot(pull, normal[:2])) > 0.0:
                following, stall, best = 0, 0, to_goal
            elif follow_steps > max_follow:
                following = 0
                stall = s.patience  # the wall never let go: count it as stuck again
        else:
            direction = force
            if to_goal < best - 0.25 * s.max_step:
                best, stall = to_goal, 0
            else:
                stall += 1
        if not following and (stall >= s.patience or float(np.linalg.norm(force)) < 1e-12):
            if len(escapes) >= s.escape_tries:
                raise _stuck(
                    q,
                    goal,
                    f"a local minimum of the field, {len(escapes)} escapes by wall following "
                    f"failed (escape_tries = {s.escape_tries})",
                    iteration,
                    escapes,
                )
            escapes.append([float(v) for v in q])
            following = 1 if len(escapes) % 2 else -1
            hit, follow_steps, stall = to_goal, 0, 0
            continue
        nxt = _safe_step(field, q, direction, room)
        if nxt is None:
            stall += 1
            continue
        q = nxt
        path.append(q.copy())
    raise _stuck(
        q,
        goal,
        f"the goal was not reached within max_iterations = {s.max_iterations}",
        s.max_iterations,
        escapes,
    )


def shorten(problem: PathProblem, robot: Robot, path: NDArray[np.float64]) -> NDArray[np.float64]:
    """Greedy shortcuts: from each kept point, the farthest later point a clear piece reaches.

    A piece is kept only if it keeps the clearance by exact distances
    (:func:`solvers.paths.verify.segment_clearances`); the raw steps remain where
    no shortcut is clear.
    """

    def clear(i: int, j: int) -> bool:
        piece = np.stack([path[i], path[j]])
        return bool(segment_clearances(piece, problem.world, robot)[0] >= problem.clearance)

    out = [path[0]]
    i, n = 0, path.shape[0]
    while i < n - 1:
        reach, span = i + 1, 1
        while i + 2 * span < n and clear(i, i + 2 * span):
            span *= 2
            reach = i + span
        lo, hi = reach, min(i + 2 * span, n - 1)
        if hi > lo and clear(i, hi):
            lo = hi
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if clear(i, mid):
                lo = mid
            else:
                hi = mid
        out.append(path[lo])
        i = lo
    return np.array(out)


def _separated(problem: PathProblem, cspace: ConfigurationSpace) -> None:
    """Fail fast when the start and the goal lie in different parts of the free space."""
    free = cspace.free
    start, goal = problem.start[:2], problem.goal[:2]
    a, b = component_of(free, start), component_of(free, goal)
    if a is not None and b is not None and a != b:
        raise no_path_between(free, start, goal, problem, "potential_field, checked before descent")


@PATH_METHODS.register(
    "potential_field",
    fields={f"options.{name}" for name in (*_FLOAT_OPTIONS, *_INT_OPTIONS, *_BOOL_OPTIONS)},
    flags={TURNING_ROBOTS},
    summary="gradient descent on attractive plus repulsive potentials, wall-following escapes",
)
def plan_potential_field(
    problem: PathProblem, cspace: ConfigurationSpace, budget: Budget
) -> PlannedPath:
    """Descend the potential field from the start to the goal (see the module docstring)."""
    settings = FieldSettings.from_problem(problem)
    t0 = time.perf_counter()
    if not cspace.turning:
        _separated(problem, cspace)
    field = PotentialField(
        problem.world, problem.robot, problem.clearance, problem.goal, settings, cspace.turning
    )
    result = descend(problem, field, budget)
    t1 = time.perf_counter()
    path = result.path
    raw = path.shape[0]
    if settings.simplify:
        path = shorten(problem, problem.robot, path)
        budget.check("potential_field: shortening")
    path[0], path[-1] = problem.start, problem.goal
    t2 = time.perf_counter()
    notes = [
        f"{result.iterations} descent steps, {raw} raw waypoints, {len(result.escapes)} escapes "
        f"by wall following, {result.evaluations} FCL distance queries",
        f"influence {settings.influence:g} m, max_step {settings.max_step:g} m",
    ]
    debug = None
    if problem.debug:
        debug = {"raw_path": result.path.tolist(), "escapes": result.escapes}
    return PlannedPath(
        path=path,
        formulation="attractive (quadratic, then conic) plus repulsive (FCL gaps within the "
        "influence radius) potential; bounded-step gradient descent with wall-following escapes",
        solver="waypath descent on python-fcl distances",
        iterations=result.iterations,
        notes=notes,
        timings={"descent": t1 - t0, "shortening": t2 - t1},
        debug=debug,
    )
