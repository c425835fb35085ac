"""``GET /viewer`` (the browser page), the list of stored trajectories, the CSV table."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Path, Query, Request
from fastapi.responses import FileResponse, PlainTextResponse

from schemas.plots import MAX_TRAJECTORY_PAGE, TrajectoryList, TrajectorySummary
from schemas.setpoints import MAX_SETPOINT_RATE
from service.docs import STATIC_DIR
from service.errors import NotFound
from service.setpoints import csv_table, setpoints
from service.stored import StorageDep

__all__ = ["router"]

router = APIRouter()


@router.get("/viewer", include_in_schema=False)
def viewer() -> FileResponse:
    """The viewer: one page, every asset served from ``/static/viewer``."""
    return FileResponse(STATIC_DIR / "viewer" / "index.html", media_type="text/html")


@router.get(
    "/v1/trajectories",
    summary="The stored trajectories, newest first (one page)",
    tags=["stored trajectories"],
)
def list_trajectories(
    storage: StorageDep,
    limit: Annotated[int, Query(ge=1, le=MAX_TRAJECTORY_PAGE)] = 50,
    offset: Annotated[int, Query(ge=0, le=10**9)] = 0,
) -> TrajectoryList:
    """Ids, methods, joint counts and durations of stored answers."""
    total, records = storage.trajectories(limit, offset)
    return TrajectoryList(
        total=total,
        trajectories=[
            TrajectorySummary(
                id=r.id, method=r.method, dof=r.dof, duration=r.duration, created_at=r.created_at
            )
            for r in records
        ],
    )


@router.get(
    "/v1/trajectories/{trajectory_id}/table.csv",
    summary="The setpoint table as CSV (the same as `/table?format=csv`)",
    tags=["stored trajectories"],
    response_class=PlainTextResponse,
    responses={200: {"content": {"text/csv": {"schema": {"type": "string"}}}}},
)
def get_table_csv(
    request: Request,
    trajectory_id: Annotated[str, Path(max_length=64)],
    storage: StorageDep,
    rate: Annotated[float, Query(gt=0.0, le=MAX_SETPOINT_RATE, allow_inf_nan=False)],
) -> PlainTextResponse:
    """``t,q0..,qd0..,qdd0..`` with a header row, one row a setpoint."""
    stored = storage.trajectory_motion(trajectory_id)
    if stored is None:
        raise NotFound("trajectory", trajectory_id)
    samples = setpoints(stored, rate, request.app.state.settings.max_samples)
    return PlainTextResponse(csv_table(samples), media_type="text/csv")
