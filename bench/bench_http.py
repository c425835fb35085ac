"""Where an HTTP request's time goes, and the service against a trivial endpoint's same bytes.

Three parts, one service process (uvicorn on loopback, its planner pool):

1. **Phases** of representative requests (a small cubic, a cubic sampled at
   1 kHz, a 6-joint time-optimal, a grid path), sent one at a time: the
   medians of the service's own ``Server-Timing`` phases (receive, parse,
   validate, queue, plan, serialize; see :mod:`service.timing`), the total
   up to the answer's first byte, and what the client waited in all.
2. **Inside ``plan``**, in this process: the planner alone, the certificate,
   the samples and the answer model (the same request's steps), medians.
3. **Target** (issue 11): a cubic request at 16 connections has a median
   latency within 1.5x of a trivial FastAPI endpoint answering the same
   bytes (``bench/_trivial_app.py`` ``POST /v1/answer``), in the same run.
"""

from __future__ import annotations

import asyncio
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import httpx

from bench._report import target
from bench.bench_loadtest import CUBIC, PATH, load, start_server
from schemas.trajectories import TrajectoryRequest
from service.adapters.motion import body_fields
from service.adapters.trajectories import to_spec
from service.timing import parse_server_timing
from solvers.trajectory import plan_trajectory
from solvers.trajectory.result import certify_motion

PHASES = ("receive", "parse", "validate", "queue", "plan", "serialize")
SAMPLED_CUBIC = {
    "method": "cubic",
    "waypoints": [[0.0] * 6, [0.4, -0.3, 0.8, 1.0, -0.6, 0.2]],
    "times": [0.0, 10.0],
    "sample_rate": 1000.0,
}
TIME_OPTIMAL = {
    "method": "time_optimal",
    "waypoints": [[0.0] * 6, [1.0, -0.5, 0.8, 1.2, -0.9, 0.3]],
    "limits": {"velocity": [2.0] * 6, "acceleration": [5.0] * 6, "jerk": [40.0] * 6},
}
REQUESTS: list[tuple[str, str, dict[str, Any]]] = [
    ("cubic, 2 joints", "/v1/trajectories", CUBIC),
    ("cubic, 6 joints, 10 s at 1 kHz", "/v1/trajectories", SAMPLED_CUBIC),
    ("time_optimal, 6 joints", "/v1/trajectories", TIME_OPTIMAL),
    ("grid path, 40 x 40", "/v1/paths", PATH),
]


def _phases(client: httpx.Client, path: str, body: dict[str, Any], runs: int) -> dict[str, float]:
    """Median phases [ms] of ``runs`` requests, with ``client`` (the whole wait) and ``bytes``."""
    rows: list[dict[str, float]] = []
    for _ in range(runs):
        start = time.perf_counter()
        answer = client.post(path, json=body)
        waited = (time.perf_counter() - start) * 1e3
        answer.raise_for_status()
        row = parse_server_timing(answer.headers["server-timing"])
        row["client"] = waited
        row["bytes"] = len(answer.content)
        rows.append(row)
    return {name: statistics.median(row.get(name, 0.0) for row in rows) for name in rows[0]}


def _median_ms(fn: Callable[[], object], runs: int) -> float:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e3


def _inside_plan(body: dict[str, Any], runs: int) -> tuple[float, float, float]:
    """Planner, certificate, samples + answer fields [ms] of one trajectory request."""
    request = TrajectoryRequest.model_validate(body)
    spec = to_spec(request)
    motion = plan_trajectory(spec)
    certified = certify_motion(motion)
    planner = _median_ms(lambda: plan_trajectory(spec), runs)
    certificate = _median_ms(lambda: certify_motion(motion), runs)
    answer = _median_ms(
        lambda: body_fields(certified, request.method, request.sample_rate, 10**7), runs
    )
    return planner, certificate, answer


def _breakdown(base: str, runs: int) -> list[str]:
    head = " | ".join(f"{name} ms" for name in PHASES)
    rows = [
        f"| request | bytes | {head} | total ms | client ms |",
        "| --- | --- | " + "--- | " * len(PHASES) + "--- | --- |",
    ]
    with httpx.Client(base_url=base, timeout=60) as client:
        for name, path, body in REQUESTS:
            _phases(client, path, body, 3)  # warm
            medians = _phases(client, path, body, runs)
            cells = " | ".join(f"{medians.get(phase, 0.0):.2f}" for phase in PHASES)
            rows.append(
                f"| {name} | {medians['bytes']:.0f} | {cells} | {medians['total']:.2f} | "
                f"{medians['client']:.2f} |"
            )
    return rows


def _inside(runs: int) -> list[str]:
    rows = [
        "| request | planner ms | certificate ms | samples + answer fields ms |",
        "| --- | --- | --- | --- |",
    ]
    for name, _, body in REQUESTS:
        if "method" in body and body["method"] != "grid":
            planner, certificate, answer = _inside_plan(body, runs)
            rows.append(f"| {name} | {planner:.3f} | {certificate:.3f} | {answer:.3f} |")
    return rows


def _same_bytes(
    base: str, folder: Path, connections: int, rounds: int, duration: float
) -> list[str]:
    """Cubic at ``connections`` against the trivial endpoint, alternating ``rounds`` times.

    The two take turns (``duration`` s each a round) so that a change of the
    machine's load during the run falls on both alike.
    """
    answer = httpx.post(f"{base}/v1/trajectories", json=CUBIC, timeout=60)
    answer.raise_for_status()
    saved = folder / "cubic-answer.json"
    saved.write_bytes(answer.content)
    ours: dict[str, Any] = {"latency": [], "errors": 0, "rps": 0.0}
    peer: dict[str, Any] = {"latency": [], "errors": 0, "rps": 0.0}
    proc, trivial = start_server("bench._trivial_app:app", folder, WAYPATH_BENCH_ANSWER=str(saved))
    try:
        for _ in range(rounds):
            for out, url, path in ((ours, base, "/v1/trajectories"), (peer, trivial, "/v1/answer")):
                got = asyncio.run(load([url], [(1.0, "POST", path, CUBIC)], connections, duration))
                out["latency"] += got["latency"]
                out["errors"] += got["errors"]
                out["rps"] += got["rps"] / rounds
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    ours_ms = statistics.median(ours["latency"]) * 1e3
    peer_ms = statistics.median(peer["latency"]) * 1e3
    ratio = ours_ms / peer_ms
    target(
        "http",
        f"cubic at {connections} connections: median latency vs a trivial FastAPI endpoint "
        "answering the same bytes",
        value=ratio,
        limit=1.5,
        unit="x",
    )
    return [
        f"| target ({connections} connections, {rounds} x {duration:g} s each, "
        f"{len(answer.content)} bytes an answer) | req/s | p50 ms | answers | errors |",
        "| --- | --- | --- | --- | --- |",
        f"| waypath `POST /v1/trajectories` cubic | {ours['rps']:.1f} | {ours_ms:.2f} | "
        f"{len(ours['latency'])} | {ours['errors']} |",
        f"| trivial FastAPI, same bytes | {peer['rps']:.1f} | {peer_ms:.2f} | "
        f"{len(peer['latency'])} | {peer['errors']} |",
        f"| ratio (target <= 1.5) | | {ratio:.2f}x | | |",
    ]


def main(quick: bool = False) -> str:
    """The three tables (Markdown)."""
    runs = 15 if quick else 30
    rounds, duration = (2, 3.0) if quick else (3, 4.0)  # 24 s of load (--quick: 12 s)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        proc, base = start_server("service.app:app", folder)
        try:
            phases = _breakdown(base, runs)
            ratio = _same_bytes(base, folder, 16, rounds, duration)
        finally:
            proc.terminate()
            proc.wait(timeout=30)
    inside = _inside(runs)
    return "\n".join([*phases, "", *inside, "", *ratio])


if __name__ == "__main__":
    import sys

    print(main("--quick" in sys.argv))
