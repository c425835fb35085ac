"""``DELETE /v1/trajectories/{id}``: remove a stored answer (its table and stream go with it)."""

from __future__ import annotations

from fastapi import APIRouter, Response

from schemas import Problem
from service.auth import current_owner, current_scopes
from service.errors import NotFound, problem
from service.routes.stored_trajectories import RESPONSES, TrajectoryId
from service.stored import StorageDep

__all__ = ["router"]

router = APIRouter(prefix="/v1/trajectories", tags=["stored trajectories"])


@router.delete(
    "/{trajectory_id}",
    summary="Delete a stored trajectory",
    status_code=204,
    response_class=Response,
    responses={
        403: {"model": Problem, "description": "Stored by another key (needs admin)"},
        404: RESPONSES[404],
    },
)
def delete_trajectory(trajectory_id: TrajectoryId, storage: StorageDep) -> Response:
    """Delete the answer stored under `id` (another key's needs `admin`); again: a 404."""
    exists, owner = storage.trajectory_owner(trajectory_id)
    if not exists:
        raise NotFound("trajectory", trajectory_id)
    caller = current_owner()
    if owner is not None and owner != caller and "admin" not in current_scopes():
        detail = f"trajectory {trajectory_id!r} was stored by another key; deleting it needs admin"
        return problem("forbidden", 403, "Forbidden", detail, [(["path", "trajectory_id"], detail)])
    if not storage.delete_trajectory(trajectory_id):
        raise NotFound("trajectory", trajectory_id)
    return Response(status_code=204)
