"""Which stored trajectory was retargeted to which: what running streams follow.

The durable record is the ``retargeted_to`` link in the old trajectory's
stored answer (:meth:`service.storage.Storage.link_retarget`); this board is
the in-process copy a stream looks up before every setpoint (a dictionary
read), filled by the retarget route and, when a stream (re)connects, from the
storage along the whole chain.
"""

from __future__ import annotations

import threading

from fastapi import FastAPI

from service.adapters.retarget import retargeted_to
from service.storage import Storage

__all__ = ["RetargetBoard", "board_of"]

#: longest retarget chain a stream resolves on connect
MAX_CHAIN = 1000


class RetargetBoard:
    """``old id -> (new id, at)`` for this process; safe to share between threads."""

    def __init__(self) -> None:
        self._links: dict[str, tuple[str, float]] = {}
        self._lock = threading.Lock()

    def record(self, old_id: str, new_id: str, at: float) -> None:
        """Remember that ``old_id`` was retargeted to ``new_id`` at ``at`` [s]."""
        with self._lock:
            self._links[old_id] = (new_id, at)

    def next(self, trajectory_id: str) -> tuple[str, float] | None:
        """The trajectory ``trajectory_id`` was retargeted to, and when."""
        return self._links.get(trajectory_id)

    def load_chain(self, storage: Storage, trajectory_id: str) -> None:
        """Copy the stored links from ``trajectory_id`` on (after a restart, say)."""
        current = trajectory_id
        for _ in range(MAX_CHAIN):
            body = storage.trajectory_body(current)
            link = None if body is None else retargeted_to(body)
            if link is None:
                return
            self.record(current, *link)
            current = link[0]


_lock = threading.Lock()


def board_of(app: FastAPI) -> RetargetBoard:
    """The application's board (created on first use)."""
    with _lock:
        board: RetargetBoard | None = getattr(app.state, "retargets", None)
        if board is None:
            board = RetargetBoard()
            app.state.retargets = board
        return board
