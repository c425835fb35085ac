"""``DELETE /v1/trajectories/{id}``: remove a stored answer (its table and stream go with it)."""

from __future__ import annotations

from fastapi import APIRouter, Response

from service.errors import NotFound
from service.routes.stored_trajectories import RESPONSES, TrajectoryId
from service.stored import StorageDep

__all__ = ["router"]

router = APIRouter(prefix="/v1/trajectories", tags=["stored trajectories"])


@router.delete(
    "/{trajectory_id}",
    summary="Delete a stored trajectory",
    status_code=204,
    response_class=Response,
    responses={404: RESPONSES[404]},
)
def delete_trajectory(trajectory_id: TrajectoryId, storage: StorageDep) -> Response:
    """Delete the answer stored under `id`; a second delete is a 404."""
    if not storage.delete_trajectory(trajectory_id):
        raise NotFound("trajectory", trajectory_id)
    return Response(status_code=204)
