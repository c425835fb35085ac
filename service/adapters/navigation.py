"""``/v1/navigation``: request models -> known maps and sessions -> response models.

Sessions are stored as one blob each (:meth:`NavigationSession.to_bytes`) in
:class:`service.storage.Storage`; a per-id lock serialises concurrent
observations of one session within the process.
"""

from __future__ import annotations

import math
import threading
import time
import uuid
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np
from numpy.typing import NDArray

from schemas import Diagnostics
from schemas.navigation import (
    NavigationCreate,
    NavigationDiagnostics,
    NavigationGrid,
    NavigationObservations,
    NavigationResponse,
    NavigationRobot,
    NavigationSession,
    PlannerRun,
    SimulationRequest,
    SimulationResponse,
)
from schemas.ros import OccupancyGrid
from service.adapters.motion import verification_model
from service.adapters.ros import as_occupancy
from service.costs import sensed_range_cells
from service.errors import NotFound
from service.settings import Settings
from service.storage import Storage
from solvers.certificate import refuse_unless_ok
from solvers.errors import InvalidInput, NoPath, TooLarge
from solvers.navigation import UNKNOWN, KnownMap, Plan
from solvers.navigation.known_map import BLOCKED, grid_states
from solvers.navigation.planners import LABELS
from solvers.navigation.session import NavigationSession as Session
from solvers.navigation.simulate import ORACLE_SAMPLE, PlannerStats, SimulationProblem, simulate

__all__ = ["delete_session", "observe", "open_session", "show_session", "simulate_request"]

_locks: dict[str, threading.Lock] = {}
_locks_guard = threading.Lock()


@contextmanager
def _session_lock(session_id: str) -> Iterator[None]:
    with _locks_guard:
        lock = _locks.setdefault(session_id, threading.Lock())
    with lock:
        yield


def _known(
    spec: NavigationGrid | OccupancyGrid, robot: NavigationRobot, max_cells: int, field: str
) -> KnownMap:
    grid = _as_navigation_grid(spec, field)
    state = grid_states(grid.rows, grid.cols, grid.unknown, max_cells, (field, "rows"))
    reach = robot.radius / grid.resolution if robot.shape != "point" else 0.0
    origin = (float(grid.origin[0]), float(grid.origin[1]))
    return KnownMap(state, float(grid.resolution), origin, reach)


def _as_navigation_grid(spec: NavigationGrid | OccupancyGrid, field: str) -> NavigationGrid:
    """A ROS grid in rows (``-1`` stays unknown: ``?``); a rows grid as it is."""
    if isinstance(spec, NavigationGrid):
        return spec
    rows = as_occupancy(spec, field=field).rows
    origin = spec.info.origin.position
    return NavigationGrid(rows=rows, resolution=spec.info.resolution, origin=[origin.x, origin.y])


def _cells(known: KnownMap, points: list[list[float]], field: str) -> NDArray[np.int64]:
    cols = known.shape[1]
    out = [known.cell_of((p[0], p[1]), (field, k)) for k, p in enumerate(points)]
    return np.array([i * cols + j for i, j in out], dtype=np.int64)


def _path_points(known: KnownMap, plan: Plan) -> list[list[float]]:
    cols = known.shape[1]
    cells = np.column_stack([plan.cells // cols, plan.cells % cols])
    return known.centres(cells).tolist()


def _robot(session: Session) -> list[int]:
    """The robot's cell ``[row, col]``."""
    return list(divmod(session.search.start, session.known.shape[1]))


def _position(session: Session) -> list[float]:
    """The robot's cell centre [m]."""
    return session.known.centres(np.array([_robot(session)]))[0].tolist()


def _answer(
    session_id: str, session: Session, plan: Plan, elapsed: float, kept: bool = True
) -> NavigationResponse:
    known = session.known
    if not plan.found:
        raise NoPath(
            f"no path from the robot's cell {_robot(session)} to the goal on the map known "
            + (f"now (session {session_id} is kept)" if kept else "at the start (no session)"),
            loc=("goal",),
            extras={"id": session_id if kept else None, "expansions": plan.expansions},
        )
    certificate = session.certificate(plan)
    refuse_unless_ok(certificate, what="the navigation answer")
    return NavigationResponse(
        id=session_id,
        path=_path_points(known, plan),
        length=plan.cost * known.resolution,
        position=_position(session),
        verification=verification_model(certificate),
        diagnostics=NavigationDiagnostics(
            formulation="shortest path on the known 8-connected grid, octile costs, unknown "
            "cells free (freespace assumption)",
            solver=f"waypath {session.label} (numba)",
            status="found",
            timings={"search": elapsed},
            iterations=plan.expansions,
            expansions=plan.expansions,
        ),
    )


def open_session(
    body: NavigationCreate, settings: Settings, storage: Storage
) -> NavigationResponse:
    """Open a session: the first plan on the map known at the start."""
    now = time.time()
    storage.expire_navigation(now - settings.navigation_idle_timeout)
    count = storage.count_navigation()
    if count >= settings.navigation_max_sessions:
        raise TooLarge(
            f"{count} navigation sessions are open; the limit is "
            f"{settings.navigation_max_sessions} (navigation_max_sessions): delete one, or wait "
            f"for idle ones to expire after {settings.navigation_idle_timeout:g} s",
            loc=("body",),
            extras={"limit": settings.navigation_max_sessions},
        )
    known = _known(body.occupancy, body.robot, settings.navigation_max_cells, "occupancy")
    start = known.cell_of((body.start[0], body.start[1]), ("start",))
    goal = known.cell_of((body.goal[0], body.goal[1]), ("goal",))
    meta = {"sensor": body.sensor.model_dump(), "created_at": now, "planner": body.planner}
    t0 = time.perf_counter()
    deadline = t0 + settings.solve_timeout
    session, plan = Session.open(known, start, goal, body.corner_cutting, meta, deadline)
    elapsed = time.perf_counter() - t0
    session_id = uuid.uuid4().hex
    answer = _answer(session_id, session, plan, elapsed, kept=False)
    storage.put_navigation(session_id, session.to_bytes(), now)
    return answer


def _load(session_id: str, settings: Settings, storage: Storage) -> tuple[Session, float]:
    found = storage.get_navigation(session_id)
    if found is None or found[1] < time.time() - settings.navigation_idle_timeout:
        if found is not None:
            storage.delete_navigation(session_id)
        raise NotFound("navigation", session_id)
    return Session.from_bytes(found[0]), found[1]


def observe(
    session_id: str, body: NavigationObservations, settings: Settings, storage: Storage
) -> NavigationResponse:
    """Record what the robot saw (and where it is), repair the path, store the session."""
    with _session_lock(session_id):
        session, _ = _load(session_id, settings, storage)
        known = session.known
        blocked = _cells(known, body.blocked, "blocked")
        free = _cells(known, body.free, "free")
        position = None
        if body.position is not None:
            position = known.cell_of((body.position[0], body.position[1]), ("position",))
        t0 = time.perf_counter()
        plan = session.observe(blocked, free, position, t0 + settings.solve_timeout)
        elapsed = time.perf_counter() - t0
        storage.put_navigation(session_id, session.to_bytes(), time.time())
        return _answer(session_id, session, plan, elapsed)


def _known_rows(known: KnownMap) -> list[str]:
    chars = np.array([ord("?"), ord("."), ord("@")], dtype=np.uint8)[known.state]
    return [row.tobytes().decode("ascii") for row in chars]


def show_session(session_id: str, settings: Settings, storage: Storage) -> NavigationSession:
    """The session as stored: the current path and the map as known."""
    session, updated_at = _load(session_id, settings, storage)
    plan = session.path()
    known = session.known
    return NavigationSession(
        id=session_id,
        path=_path_points(known, plan),
        length=plan.cost * known.resolution if plan.found else None,
        position=_position(session),
        verification=verification_model(session.certificate(plan)),
        status="found" if plan.found else "no-path",
        known=_known_rows(known),
        observations=int(session.meta.get("observations", 0)),
        updated_at=updated_at,
    )


def delete_session(session_id: str, storage: Storage) -> None:
    """Forget a session (404 when there is none); waits for an observation in progress."""
    with _session_lock(session_id):
        deleted = storage.delete_navigation(session_id)
    with _locks_guard:
        _locks.pop(session_id, None)
    if not deleted:
        raise NotFound("navigation", session_id)


def _run(stats: PlannerStats) -> PlannerRun:
    replans = stats.expansions_per_plan[1:]
    return PlannerRun(
        planner=stats.name,
        plans=stats.plans,
        expansions=stats.expansions,
        expansions_per_replan=float(np.mean(replans)) if replans else 0.0,
        time=stats.time,
    )


def simulate_request(body: SimulationRequest, settings: Settings) -> SimulationResponse:
    """Run the sense-plan-move loop on the hidden ``truth``."""
    truth = _known(body.truth, body.robot, settings.navigation_max_cells, "truth")
    if np.any(truth.state == UNKNOWN):
        raise InvalidInput(
            "truth has unknown cells ('?' or unknown: true); the true map must be complete",
            loc=("truth", "rows"),
        )
    r = truth.resolution
    range_cells = body.sensor.range / r
    least = truth.reach_cells + 2.0 * math.sqrt(2.0) if truth.reach_cells > 0 else math.sqrt(2.0)
    if range_cells < least - 1e-9:
        raise InvalidInput(
            f"sensor.range = {body.sensor.range:g} m is {range_cells:g} cells; the robot must "
            f"see every cell its next step can touch: at least {least:.4g} cells "
            f"({least * r:.4g} m) for this robot",
            loc=("sensor", "range"),
        )
    # every cell centre is within the grid's diagonal of every other: a longer range sees
    # nothing more, and its sensor disc (made once, (2 range + 1)^2 offsets) is capped
    range_cells = min(range_cells, sensed_range_cells(*truth.state.shape))
    budget = (
        settings.solve_timeout
        if body.time_budget is None
        else min(settings.solve_timeout, body.time_budget)
    )
    problem = SimulationProblem(
        truth=truth.state == BLOCKED,
        resolution=r,
        origin=truth.origin,
        reach_cells=truth.reach_cells,
        start=truth.cell_of((body.start[0], body.start[1]), ("start",)),
        goal=truth.cell_of((body.goal[0], body.goal[1]), ("goal",)),
        range_cells=range_cells,
        model=body.sensor.model,
        planner=body.planner,
        corner_cutting=body.corner_cutting,
        time_budget=budget,
        oracle_every=1 if body.compare else ORACLE_SAMPLE,
    )
    t0 = time.perf_counter()
    result = simulate(problem)
    stats = list(result.stats)
    if body.compare and body.planner == "potential_field":
        left = max(budget - (time.perf_counter() - t0), 1e-9)  # one budget for both loops
        stats.append(
            simulate(
                problem.__class__(**{**problem.__dict__, "planner": "astar", "time_budget": left})
            ).stats[0]
        )
    elapsed = time.perf_counter() - t0
    refuse_unless_ok(result.certificate, what="the navigation answer")
    ratio = 1.0 if result.optimal_length == 0 else result.length / result.optimal_length
    return SimulationResponse(
        status=result.status,
        planner=body.planner,
        travelled=result.travelled.tolist(),
        length=result.length,
        optimal_length=result.optimal_length,
        ratio=ratio,
        replans=result.replans,
        expansions=result.expansions,
        comparison=[_run(s) for s in stats] if body.compare else None,
        verification=verification_model(result.certificate),
        diagnostics=Diagnostics(
            formulation="sense, plan on the known map (unknown cells free), take one step; "
            "replan when the known lattice changes",
            solver=(
                f"waypath {LABELS[body.planner]} (numba)"
                if body.planner in LABELS
                else "waypath reactive potential field"
            ),
            status=result.status,
            timings={"loop": elapsed, "search": sum(s.time for s in result.stats[:1])},
            iterations=result.expansions,
            notes=result.notes,
        ),
    )
