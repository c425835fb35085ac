"""Server-Sent Events of setpoints, paced in real time or as fast as the client reads.

Each setpoint is one event (``id: k`` and a JSON ``data`` line with ``t``,
``position``, ``velocity``, ``acceleration``); a final ``event: end`` says how
many were sent. Paced, event ``k`` leaves at ``start + (t_k - t_0)`` wall-clock,
that is ``start + k / rate``; events already due go out together in one write.
Unpaced, events go out in chunks and the server's flow control holds the
generator back while the client is slow. Starlette cancels the generator when
the client disconnects; a comment line every :data:`KEEPALIVE` seconds keeps
idle connections open at low rates.

The events of a chunk are computed (evaluated and formatted) in a worker
thread, so a long unpaced stream never holds the event loop: between chunks
the loop serves other requests and notices a client that went away (the
stream then ends at once). :class:`StreamLimit` caps the streams served at
once (``max_streams``), per host when the processes share a slots folder:
one more gets a 503 ``overloaded`` problem with ``Retry-After``. Every
stream logs one ``stream-ended`` line (setpoint events sent, whether it
completed or its client went away).

Following a retarget: before every setpoint the stream asks ``follow`` whether
its trajectory was retargeted; if so it sends ``event: retarget`` (``data:
{"id", "at", "from_index"}``, no ``id:`` line) and takes the setpoints from
``from_index`` on from the new trajectory. Event ids are setpoint indices on
the grid ``t_0 + k / rate`` that old and new trajectory share, so a client that
reconnects with ``Last-Event-ID: k`` gets ``k + 1`` on, from whichever
trajectory is current: no gap, no repeat.
"""

from __future__ import annotations

import asyncio
import fcntl
import json
import os
import threading
import weakref
from collections.abc import AsyncIterator, Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from service.errors import Overloaded
from service.logs import get_logger
from solvers.trajectory import PiecewisePolynomial

__all__ = [
    "CHUNK",
    "KEEPALIVE",
    "HostSlots",
    "StreamLimit",
    "Switch",
    "host_slots_folder",
    "setpoint_events",
]

_log = get_logger("waypath.streams")

#: Setpoints evaluated (and, unpaced, sent) together.
CHUNK = 256
#: Longest silence on a paced stream [s] before a keep-alive comment.
KEEPALIVE = 15.0


def _event(
    index: int, t: float, position: list[float], velocity: list[float], acceleration: list[float]
) -> str:
    data = json.dumps(
        {"t": t, "position": position, "velocity": velocity, "acceleration": acceleration},
        allow_nan=False,
    )
    return f"id: {index}\ndata: {data}\n\n"


async def _wait_until(loop: asyncio.AbstractEventLoop, due: float) -> AsyncIterator[str]:
    """Sleep until ``due`` (loop time), yielding a keep-alive comment in long waits."""
    while (remaining := due - loop.time()) > 0:
        if remaining > KEEPALIVE:
            await asyncio.sleep(KEEPALIVE)
            yield ": keep-alive\n\n"
        else:
            await asyncio.sleep(remaining)


@dataclass(frozen=True)
class Switch:
    """A retarget the stream follows: the new trajectory and its setpoint times."""

    id: str
    at: float
    trajectory: PiecewisePolynomial
    times: np.ndarray


def _retarget_event(switch: Switch, index: int) -> str:
    data = json.dumps({"id": switch.id, "at": switch.at, "from_index": index})
    return f"event: retarget\ndata: {data}\n\n"


def _chunk_events(
    trajectory: PiecewisePolynomial, chunk: np.ndarray, first: int
) -> list[tuple[float, str]]:
    """``(t, event text)`` of the setpoints at ``chunk`` (indices from ``first``)."""
    rows = zip(
        chunk.tolist(),
        trajectory.evaluate(chunk, 0).tolist(),
        trajectory.evaluate(chunk, 1).tolist(),
        trajectory.evaluate(chunk, 2).tolist(),
        strict=True,
    )
    return [(row[0], _event(first + i, *row)) for i, row in enumerate(rows)]


class _Ticket:
    """One admitted stream (weakly held by its :class:`StreamLimit`); ``slot``: its host slot."""

    def __init__(self, slot: int | None = None) -> None:
        self.slot = slot
        self.finalizer: weakref.finalize[Any, Any] | None = None


class HostSlots:
    """``count`` stream slots shared by every process on this host: one lock file each.

    A slot is held by an exclusive ``flock`` on ``stream-<k>.lock`` in
    ``folder``, taken without waiting. The kernel drops a process's locks when
    it exits, so a worker that crashes or is killed never leaves a slot taken.
    A process opens each slot file once; a slot it holds itself is not tried
    again (a second ``flock`` on its own descriptor would succeed).
    """

    def __init__(self, folder: str, count: int) -> None:
        os.makedirs(folder, exist_ok=True)
        self.folder = folder
        self.count = count
        self._files: dict[int, int] = {}
        self._held: set[int] = set()

    def _file(self, slot: int) -> int:
        fd = self._files.get(slot)
        if fd is None:
            path = os.path.join(self.folder, f"stream-{slot}.lock")
            fd = self._files[slot] = os.open(path, os.O_RDWR | os.O_CREAT, 0o600)
        return fd

    def take(self) -> int | None:
        """A free slot, now held by this process, or None when every slot is taken."""
        for slot in range(self.count):
            if slot in self._held:
                continue
            try:
                fcntl.flock(self._file(slot), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                continue
            self._held.add(slot)
            return slot
        return None

    def give_back(self, slot: int) -> None:
        """Release ``slot`` (taken by :meth:`take`)."""
        if slot in self._held:
            self._held.discard(slot)
            fcntl.flock(self._files[slot], fcntl.LOCK_UN)


def host_slots_folder(configured: str | None) -> str | None:
    """Where the host's stream slots live: the setting, else beside the multiprocess metrics.

    ``PROMETHEUS_MULTIPROC_DIR`` is what ``uvicorn --workers N`` needs for right
    metrics (docs/service.md), so with it the slots are shared by the workers
    of that server; with neither, each process counts its own streams.
    """
    if configured:
        return configured
    metrics = os.environ.get("PROMETHEUS_MULTIPROC_DIR")
    return os.path.join(metrics, "streams") if metrics else None


class StreamLimit:
    """At most ``max_streams`` streams at once; one more is a 503.

    With ``slots_folder`` (see :func:`host_slots_folder`) the limit holds for
    every process on the host that shares the folder (several uvicorn
    workers); without, for this process. A stream's ticket is released when
    its events end, are cut, or (never started) are garbage collected: the
    limit holds its tickets weakly.
    """

    def __init__(self, max_streams: int, slots_folder: str | None = None) -> None:
        self.max_streams = max_streams
        self._live: weakref.WeakSet[_Ticket] = weakref.WeakSet()
        # routes may admit from worker threads; re-entrant: a finalizer may run inside admit
        self._lock = threading.RLock()
        self._host = None if slots_folder is None else HostSlots(slots_folder, max_streams)

    @property
    def active(self) -> int:
        """Streams of this process running (or admitted and not yet started) now."""
        return len(self._live)

    @property
    def scope(self) -> str:
        """What the limit counts: ``host`` (shared slots) or ``process``."""
        return "process" if self._host is None else "host"

    def admit(self, events: AsyncIterator[str]) -> AsyncIterator[str]:
        """``events`` counted against the limit, or :class:`Overloaded` when it is full."""
        with self._lock:
            if self._host is None:
                full = len(self._live) >= self.max_streams
                ticket = _Ticket()
            else:
                slot = self._host.take()
                full = slot is None
                ticket = _Ticket(slot)
                if slot is not None:  # a ticket dropped unstarted gives its slot back
                    ticket.finalizer = weakref.finalize(ticket, self._release_slot, slot)
            if full:
                raise Overloaded(
                    f"{self.max_streams} streams are running on this {self.scope}, the limit "
                    f"(max_streams = {self.max_streams}); retry later",
                    extras={"retry_after": 1, "limit": self.max_streams},
                )
            self._live.add(ticket)
        return self._guarded(ticket, events)

    def _release_slot(self, slot: int | None) -> None:
        assert self._host is not None and slot is not None
        with self._lock:
            self._host.give_back(slot)

    async def _guarded(self, ticket: _Ticket, events: AsyncIterator[str]) -> AsyncIterator[str]:
        sent = 0
        completed = False
        try:
            async for text in events:
                sent += text.count("\n\n")
                yield text
            completed = True
        finally:
            with self._lock:
                self._live.discard(ticket)
                if ticket.finalizer is not None and ticket.finalizer.detach() is not None:
                    self._release_slot(ticket.slot)
            _log.info("stream-ended", events=sent, completed=completed, client_gone=not completed)


async def setpoint_events(
    trajectory: PiecewisePolynomial,
    times: np.ndarray,
    realtime: bool,
    first: int = 0,
    follow: Callable[[], Switch | None] | None = None,
) -> AsyncIterator[str]:
    """The SSE text of every setpoint at ``times`` from index ``first``, then ``event: end``.

    Paced, setpoint ``k`` leaves ``t_k - t_first`` after the stream starts.
    """
    loop = asyncio.get_running_loop()
    start = loop.time()
    origin = float(times[min(first, times.size - 1)])
    pending: list[str] = []
    k = first
    while k < times.size:
        events = await asyncio.to_thread(_chunk_events, trajectory, times[k : k + CHUNK], k)
        switched = False
        for t, text in events:
            if realtime and start + (t - origin) > loop.time():
                if pending:
                    yield "".join(pending)
                    pending.clear()
                async for comment in _wait_until(loop, start + (t - origin)):
                    yield comment
            while follow is not None and (switch := follow()) is not None:
                pending.append(_retarget_event(switch, k))
                trajectory, times, switched = switch.trajectory, switch.times, True
            if switched:
                break
            pending.append(text)
            k += 1
        if not realtime or switched:
            yield "".join(pending)
            pending.clear()
    pending.append(f"event: end\ndata: {json.dumps({'setpoints': int(times.size)})}\n\n")
    yield "".join(pending)
