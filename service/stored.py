"""Wiring of :class:`service.storage.Storage` into the app, and ``?store=true``.

Any motion endpoint keeps its answer with one line::

    return await keep_if_asked(request, answer, store)

where ``store: StoreQuery = False`` is a parameter of the route. The answer then
carries an ``id`` under which ``GET /v1/trajectories/{id}`` (and its table and
stream) find it again.
"""

from __future__ import annotations

import threading
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Annotated, TypeVar

from fastapi import Depends, FastAPI, Query, Request
from starlette.concurrency import run_in_threadpool

from schemas.trajectories import TrajectoryBody
from service.storage import Storage

__all__ = ["StorageDep", "StoreQuery", "get_storage", "keep_if_asked", "storage_lifespan"]

BodyT = TypeVar("BodyT", bound=TrajectoryBody)

StoreQuery = Annotated[
    bool,
    Query(
        description="keep the answer: it then carries an `id` for "
        "`GET /v1/trajectories/{id}`, its `/table` and its `/stream`"
    ),
]

_open_lock = threading.Lock()


def _storage_of(app: FastAPI) -> Storage:
    """The app's storage, opened (and its schema created) on first use."""
    with _open_lock:
        storage: Storage | None = getattr(app.state, "storage", None)
        if storage is None:
            storage = Storage(app.state.settings.database_url)
            app.state.storage = storage
        return storage


@asynccontextmanager
async def storage_lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Open the database on start-up (creating its schema), close it on shutdown."""
    _storage_of(app)
    try:
        yield
    finally:
        with _open_lock:
            storage: Storage | None = getattr(app.state, "storage", None)
            app.state.storage = None
        if storage is not None:
            storage.close()


def get_storage(request: Request) -> Storage:
    """Dependency: the application's storage."""
    return _storage_of(request.app)


StorageDep = Annotated[Storage, Depends(get_storage)]


def _save(storage: Storage, answer: BodyT) -> BodyT:
    new_id = storage.save_trajectory(answer.model_dump(mode="json"))
    return answer.model_copy(update={"id": new_id})


async def keep_if_asked(request: Request, answer: BodyT, store: bool) -> BodyT:
    """Store ``answer`` when ``store`` is set and return it with its ``id``."""
    if not store:
        return answer
    return await run_in_threadpool(_save, _storage_of(request.app), answer)
