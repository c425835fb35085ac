"""Server-Sent Events of setpoints, paced in real time or as fast as the client reads.

Each setpoint is one event (``id: k`` and a JSON ``data`` line with ``t``,
``position``, ``velocity``, ``acceleration``); a final ``event: end`` says how
many were sent. Paced, event ``k`` leaves at ``start + (t_k - t_0)`` wall-clock,
that is ``start + k / rate``; events already due go out together in one write.
Unpaced, events go out in chunks and the server's flow control holds the
generator back while the client is slow. Starlette cancels the generator when
the client disconnects; a comment line every :data:`KEEPALIVE` seconds keeps
idle connections open at low rates.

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
from collections.abc import AsyncIterator, Callable
from dataclasses import dataclass

import numpy as np

from solvers.trajectory import PiecewisePolynomial

__all__ = ["CHUNK", "KEEPALIVE", "Switch", "setpoint_events"]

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
        chunk = times[k : k + CHUNK]
        rows = zip(
            chunk.tolist(),
            trajectory.evaluate(chunk, 0).tolist(),
            trajectory.evaluate(chunk, 1).tolist(),
            trajectory.evaluate(chunk, 2).tolist(),
            strict=True,
        )
        switched = False
        for t, position, velocity, acceleration in rows:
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
            pending.append(_event(k, t, position, velocity, acceleration))
            k += 1
        if not realtime or switched:
            yield "".join(pending)
            pending.clear()
    pending.append(f"event: end\ndata: {json.dumps({'setpoints': int(times.size)})}\n\n")
    yield "".join(pending)
