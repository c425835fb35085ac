"""``/v1/navigation``: sessions on grids discovered while the robot moves, and simulations."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body, Path, Request, Response

from schemas import Problem
from schemas.examples.navigation import (
    NAVIGATION_EXAMPLES,
    OBSERVATION_EXAMPLES,
    SIMULATE_EXAMPLES,
)
from schemas.navigation import (
    NavigationCreate,
    NavigationObservations,
    NavigationResponse,
    NavigationSession,
    SimulationRequest,
    SimulationResponse,
)
from service.adapters.navigation import (
    delete_session,
    observe,
    open_session,
    show_session,
    simulate_request,
)
from service.costs import refuse_costly_simulation
from service.stored import StorageDep

__all__ = ["router"]

router = APIRouter(prefix="/v1/navigation", tags=["navigation"])

SessionId = Annotated[str, Path(description="the `id` of a navigation session", max_length=64)]
RESPONSES: dict[int | str, dict[str, object]] = {
    404: {"model": Problem, "description": "No navigation session with this id (or it expired)"},
    413: {
        "model": Problem,
        "description": "A cap was exceeded (cells, sessions, a simulation's estimated work)",
    },
    422: {
        "model": Problem,
        "description": "Invalid input, start or goal blocked, no path on the known map, "
        "or the time budget (`time_budget`, else `solve_timeout`) ran out: `solver-timeout`",
    },
    503: {"model": Problem, "description": "Overloaded"},
}


@router.post("", status_code=201, summary="Open a navigation session", responses=RESPONSES)
async def create_session(
    request: Request,
    body: Annotated[NavigationCreate, Body(openapi_examples=NAVIGATION_EXAMPLES)],
    storage: StorageDep,
) -> NavigationResponse:
    """Plan on the map known at the start (unknown cells free); the answer carries the `id`."""
    return await request.app.state.pool.run_in_thread(
        open_session, body, request.app.state.settings, storage
    )


@router.post(
    "/simulate",
    summary="Run the sense-plan-move loop on a hidden true map",
    responses=RESPONSES,
)
async def simulate(
    request: Request,
    body: Annotated[SimulationRequest, Body(openapi_examples=SIMULATE_EXAMPLES)],
) -> SimulationResponse:
    """Discover `truth` with the sensor, replanning as cells are seen, until the goal."""
    settings = request.app.state.settings
    refuse_costly_simulation(body, settings.solve_timeout, settings.max_work_per_second)
    return await request.app.state.pool.run(simulate_request, body, settings)


@router.post(
    "/{session_id}/observations",
    summary="Report cells seen and the robot's position; get the repaired path",
    responses=RESPONSES,
)
async def post_observations(
    request: Request,
    session_id: SessionId,
    body: Annotated[NavigationObservations, Body(openapi_examples=OBSERVATION_EXAMPLES)],
    storage: StorageDep,
) -> NavigationResponse:
    """Cells are world cell centres [m]; the repair is incremental (D* Lite)."""
    settings = request.app.state.settings
    return await request.app.state.pool.run_in_thread(observe, session_id, body, settings, storage)


@router.get("/{session_id}", summary="A navigation session", responses=RESPONSES)
async def get_session(
    request: Request, session_id: SessionId, storage: StorageDep
) -> NavigationSession:
    """The current path, the robot's position and the map as known."""
    settings = request.app.state.settings
    return await request.app.state.pool.run_in_thread(show_session, session_id, settings, storage)


@router.delete(
    "/{session_id}", status_code=204, summary="Close a navigation session", responses=RESPONSES
)
async def remove_session(request: Request, session_id: SessionId, storage: StorageDep) -> Response:
    """Forget the session."""
    await request.app.state.pool.run_in_thread(delete_session, session_id, storage)
    return Response(status_code=204)
