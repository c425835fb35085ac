"""Server-Sent Events of setpoints, paced in real time or as fast as the client reads.

Each setpoint is one event (``id: k`` and a JSON ``data`` line with ``t``,
``position``, ``velocity``, ``acceleration``); a final ``event: end`` says how
many were sent. Paced, event ``k`` leaves at ``start + (t_k - t_0)`` wall-clock,
that is ``start + k / rate``; events already due go out together in one write.
Unpaced, events go out in chunks and the server's flow control holds the
generator back while the client is slow. Starlette cancels the generator when
the client disconnects; a comment line every :data:`KEEPALIVE` seconds keeps
idle connections open at low rates.
"""

from __future__ import annotations

import asyncio
import json
from collections.abc import AsyncIterator

import numpy as np

from solvers.trajectory import PiecewisePolynomial

__all__ = ["CHUNK", "KEEPALIVE", "setpoint_events"]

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


async def setpoint_events(
    trajectory: PiecewisePolynomial, times: np.ndarray, realtime: bool
) -> AsyncIterator[str]:
    """The SSE text of every setpoint at ``times``, then ``event: end``."""
    loop = asyncio.get_running_loop()
    start = loop.time()
    t0 = trajectory.start_time
    pending: list[str] = []
    for first in range(0, times.size, CHUNK):
        chunk = times[first : first + CHUNK]
        rows = zip(
            chunk.tolist(),
            trajectory.evaluate(chunk, 0).tolist(),
            trajectory.evaluate(chunk, 1).tolist(),
            trajectory.evaluate(chunk, 2).tolist(),
            strict=True,
        )
        for offset, (t, position, velocity, acceleration) in enumerate(rows):
            if realtime and start + (t - t0) > loop.time():
                if pending:
                    yield "".join(pending)
                    pending.clear()
                async for comment in _wait_until(loop, start + (t - t0)):
                    yield comment
            pending.append(_event(first + offset, t, position, velocity, acceleration))
        if not realtime:
            yield "".join(pending)
            pending.clear()
    pending.append(f"event: end\ndata: {json.dumps({'setpoints': int(times.size)})}\n\n")
    yield "".join(pending)
