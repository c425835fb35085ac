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
stream then ends at once). :class:`StreamLimit` caps the streams one process
serves at once (``max_streams``): one more gets a 503 ``overloaded`` problem
with ``Retry-After``. Every stream logs one ``stream-ended`` line (setpoint
events sent, whether it completed or its client went away).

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
import json
import threading
import weakref
from collections.abc import AsyncIterator, Callable
from dataclasses import dataclass

import numpy as np

from service.errors import Overloaded
from service.logs import get_logger
from solvers.trajectory import PiecewisePolynomial

__all__ = ["CHUNK", "KEEPALIVE", "StreamLimit", "Switch", "setpoint_events"]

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
    """One admitted stream (weakly held by its :class:`StreamLimit`)."""


class StreamLimit:
    """At most ``max_streams`` streams at once in this process; one more is a 503.

    A stream's ticket is released when its events end, are cut, or (never
    started) are garbage collected: the limit holds its tickets weakly.
    """

    def __init__(self, max_streams: int) -> None:
        self.max_streams = max_streams
        self._live: weakref.WeakSet[_Ticket] = weakref.WeakSet()
        self._lock = threading.Lock()  # routes may admit from worker threads

    @property
    def active(self) -> int:
        """Streams running (or admitted and not yet started) now."""
        return len(self._live)

    def admit(self, events: AsyncIterator[str]) -> AsyncIterator[str]:
        """``events`` counted against the limit, or :class:`Overloaded` when it is full."""
        ticket = _Ticket()
        with self._lock:
            if len(self._live) >= self.max_streams:
                raise Overloaded(
                    f"{len(self._live)} streams are running, the limit of this process "
                    f"(max_streams = {self.max_streams}); retry later",
                    extras={"retry_after": 1, "limit": self.max_streams},
                )
            self._live.add(ticket)
        return self._guarded(ticket, events)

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
