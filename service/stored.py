"""Wiring of :class:`service.storage.Storage` into the app, and ``?store=true``.

Any motion endpoint keeps its answer with one line::

    return await keep_if_asked(request, answer, store)

where ``store: StoreQuery = False`` is a parameter of the route. The answer then
carries an ``id`` under which ``GET /v1/trajectories/{id}`` (and its table and
stream) find it again.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import AsyncIterator, Mapping
from contextlib import asynccontextmanager
from typing import Annotated, Any, TypeVar

from fastapi import Depends, FastAPI, Query, Request
from starlette.concurrency import run_in_threadpool

from schemas.trajectories import TrajectoryBody
from service.answers import plain_answer
from service.auth import current_owner
from service.settings import Settings
from service.storage import Storage
from solvers.errors import InvalidInput, TooLarge

__all__ = [
    "IDEMPOTENCY_HEADER",
    "StorageDep",
    "StoreQuery",
    "get_storage",
    "idempotency_key",
    "keep_if_asked",
    "storage_lifespan",
]

BodyT = TypeVar("BodyT", bound=TrajectoryBody)

IDEMPOTENCY_HEADER = "Idempotency-Key"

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


def _save(
    storage: Storage,
    settings: Settings,
    answer: BodyT,
    key: str | None,
    keep: Mapping[str, Any] | None = None,
) -> BodyT:
    body = plain_answer(answer)
    if keep:
        body.update(keep)
    size = len(json.dumps(body, separators=(",", ":")))
    if size > settings.max_stored_answer_bytes:
        raise TooLarge(
            f"the answer is {size} bytes of JSON, over the limit of "
            f"{settings.max_stored_answer_bytes} bytes for a stored answer "
            "(max_stored_answer_bytes); ask for fewer samples or do not store",
            loc=("query", "store"),
            extras={"limit": settings.max_stored_answer_bytes, "size": size},
        )
    if settings.retention_days > 0:
        storage.expire_trajectories(time.time() - settings.retention_days * 86_400.0)
    if key is None or storage.trajectory_for_key(key) is None:
        count = storage.trajectory_count()
        if count >= settings.max_stored_trajectories:
            raise TooLarge(
                f"the store holds {count} answers, the limit (max_stored_trajectories = "
                f"{settings.max_stored_trajectories}); delete some first",
                loc=("query", "store"),
                extras={"limit": settings.max_stored_trajectories},
            )
    new_id = storage.save_trajectory(body, owner=current_owner(), idempotency_key=key)
    return answer.model_copy(update={"id": new_id})


def idempotency_key(request: Request) -> str | None:
    """The request's ``Idempotency-Key`` (1 to 256 characters), or None."""
    key = request.headers.get(IDEMPOTENCY_HEADER)
    if key is not None and not 1 <= len(key) <= 256:
        raise InvalidInput(
            f"{IDEMPOTENCY_HEADER} is {len(key)} characters long; 1 to 256 are accepted",
            loc=("header", IDEMPOTENCY_HEADER.lower()),
        )
    return key


async def keep_if_asked(
    request: Request, answer: BodyT, store: bool, keep: Mapping[str, Any] | None = None
) -> BodyT:
    """Store ``answer`` when ``store`` is set and return it with its ``id``.

    ``keep``: members stored with the answer that the request fixed (the
    ``limits`` a later retarget defaults to); ``GET`` shows them too.

    A request with an ``Idempotency-Key`` header that was stored before gets
    the earlier ``id`` and stores nothing new (a client's retry is safe).
    """
    if not store:
        return answer
    key = idempotency_key(request)
    storage = _storage_of(request.app)
    settings = request.app.state.settings
    return await run_in_threadpool(_save, storage, settings, answer, key, keep)
