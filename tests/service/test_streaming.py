"""The SSE generator on its own: event text, keep-alive comments, the end event."""

from __future__ import annotations

import asyncio
import json

import numpy as np
import pytest

from service import streaming
from solvers.trajectory import PiecewisePolynomial
from solvers.trajectory.sampling import sample_times

LINE = PiecewisePolynomial(np.array([1.0, 1.2]), np.array([[[0.5, 2.0]]]))  # q = 0.5 + 2 (t - 1)


def _collect(realtime: bool, rate: float) -> list[str]:
    async def run() -> list[str]:
        times = sample_times(LINE.start_time, LINE.end_time, rate, 1000)
        return [chunk async for chunk in streaming.setpoint_events(LINE, times, realtime)]

    return asyncio.run(run())


def _data_events(text: str) -> list[dict[str, object]]:
    return [json.loads(line[6:]) for line in text.splitlines() if line.startswith('data: {"t"')]


def test_unpaced_events_are_the_samples_then_end() -> None:
    text = "".join(_collect(realtime=False, rate=10))
    events = _data_events(text)
    assert [e["t"] for e in events] == pytest.approx([1.0, 1.1, 1.2])
    assert [e["position"] for e in events] == [[0.5], pytest.approx([0.7]), pytest.approx([0.9])]
    assert all(e["velocity"] == [2.0] and e["acceleration"] == [0.0] for e in events)
    assert text.startswith("id: 0\ndata: ")
    assert text.endswith('event: end\ndata: {"setpoints": 3}\n\n')
    assert ": keep-alive" not in text


def test_a_long_wait_sends_keep_alive_comments(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(streaming, "KEEPALIVE", 0.01)  # the gaps are 0.1 s
    chunks = _collect(realtime=True, rate=10)
    assert ": keep-alive\n\n" in chunks
    # Paced: each setpoint leaves in its own write, the last one together with the end.
    events = [c for c in chunks if c.startswith("id: ")]
    assert [c.split("\n", 1)[0] for c in events] == ["id: 0", "id: 1", "id: 2"]
    assert events[-1].endswith('event: end\ndata: {"setpoints": 3}\n\n')
    assert _data_events("".join(chunks)) == _data_events("".join(_collect(False, 10)))
