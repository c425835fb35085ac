"""The SSE generator on its own: event text, keep-alive comments, the end event."""

from __future__ import annotations

import asyncio
import gc
import json
import subprocess
import sys
import textwrap
from collections.abc import AsyncIterator
from pathlib import Path

import numpy as np
import pytest

from service import streaming
from service.errors import Overloaded
from solvers.trajectory import PiecewisePolynomial
from solvers.trajectory.sampling import sample_times

ROOT = Path(__file__).resolve().parents[2]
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


# -- the stream cap, per process or per host ------------------------------------------


async def _nothing() -> AsyncIterator[str]:
    yield "x\n\n"


def _drain(events: AsyncIterator[str]) -> None:
    async def run() -> None:
        async for _ in events:
            pass

    asyncio.run(run())


def test_without_a_folder_the_cap_counts_this_process() -> None:
    limit = streaming.StreamLimit(2)
    held = [limit.admit(_nothing()) for _ in range(2)]
    with pytest.raises(Overloaded, match="this process"):
        limit.admit(_nothing())
    _drain(held[0])
    _drain(limit.admit(_nothing()))
    assert limit.scope == "process"


def test_limits_sharing_a_folder_share_the_cap(tmp_path: Path) -> None:
    # two limits, as two workers would have: flock descriptions conflict even in one process
    first = streaming.StreamLimit(2, str(tmp_path))
    second = streaming.StreamLimit(2, str(tmp_path))
    held = first.admit(_nothing())
    other = second.admit(_nothing())
    with pytest.raises(Overloaded, match="on this host") as caught:
        first.admit(_nothing())
    assert caught.value.extras["limit"] == 2
    with pytest.raises(Overloaded):
        second.admit(_nothing())
    _drain(held)  # an ended stream gives its slot back
    again = second.admit(_nothing())
    del other  # a stream dropped before it started gives its slot back too
    gc.collect()
    _drain(first.admit(_nothing()))
    _drain(again)
    assert first.scope == "host"


def test_a_killed_process_never_keeps_a_slot(tmp_path: Path) -> None:
    holder = textwrap.dedent(
        f"""
        import sys, time
        from service.streaming import HostSlots
        slots = HostSlots({str(tmp_path)!r}, 1)
        print(slots.take(), flush=True)
        time.sleep(60)
        """
    )
    with subprocess.Popen(
        [sys.executable, "-c", holder], stdout=subprocess.PIPE, text=True, cwd=ROOT
    ) as child:
        try:
            assert child.stdout is not None
            assert child.stdout.readline().strip() == "0"  # the child holds the only slot
            slots = streaming.HostSlots(str(tmp_path), 1)
            assert slots.take() is None
        finally:
            child.kill()
            child.wait(timeout=10)
    assert slots.take() == 0  # the kernel dropped the dead process's lock
    slots.give_back(0)


def test_the_folder_defaults_beside_the_multiprocess_metrics(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.delenv("PROMETHEUS_MULTIPROC_DIR", raising=False)
    assert streaming.host_slots_folder(None) is None
    assert streaming.host_slots_folder("/run/waypath") == "/run/waypath"
    monkeypatch.setenv("PROMETHEUS_MULTIPROC_DIR", str(tmp_path))
    assert streaming.host_slots_folder(None) == str(tmp_path / "streams")
