"""Load test: the service against a trivial FastAPI endpoint, 16 and 64 connections, same run.

Each target runs in its own uvicorn process on loopback (the service with its
planner pool on a fresh SQLite file). For ``duration`` seconds (25; 8 with
``--quick``), ``connections`` clients send requests back to back: for the
service a mix (50% small cubic plans, 20% ``/livez``, 15% small grid paths,
15% stored cubics); for the baseline its one endpoint and ``/livez`` in the
same proportions. Reported: requests per second, p50/p95/p99 latency, errors
(status >= 500 other than 503, and transport errors), and 503 answers with
``Retry-After`` counted apart. The load generator shares the machine's cores
with the servers, so the figures are relative, not absolute.
"""

from __future__ import annotations

import asyncio
import os
import random
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import httpx
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CUBIC = {"method": "cubic", "waypoints": [[0.0, 0.0], [1.0, 0.5]], "times": [0.0, 1.0]}
PATH = {
    "method": "grid",
    "bounds": [0.0, 0.0, 10.0, 10.0],
    "obstacles": [{"type": "box", "center": [5.0, 5.0], "size": [2.0, 6.0], "angle": 0.0}],
    "robot": {"shape": "point"},
    "start": [1.0, 1.0],
    "goal": [9.0, 9.0],
    "resolution": 0.25,
}
SERVICE_MIX = [
    (0.50, "POST", "/v1/trajectories", CUBIC),
    (0.20, "GET", "/livez", None),
    (0.15, "POST", "/v1/paths", PATH),
    (0.15, "POST", "/v1/trajectories?store=true", CUBIC),
]
TRIVIAL_MIX = [(0.80, "POST", "/v1/trajectories", CUBIC), (0.20, "GET", "/livez", None)]


def _port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def start_server(app: str, folder: Path, **env: str) -> tuple[subprocess.Popen[bytes], str]:
    """Serve ``app`` with uvicorn on a free loopback port (``env``: extra variables)."""
    port = _port()
    env = dict(os.environ, WAYPATH_DATABASE_URL=f"sqlite:///{folder}/load.sqlite3", **env)
    command = [sys.executable, "-m", "uvicorn", app, "--host", "127.0.0.1", "--port", str(port)]
    command += ["--log-level", "warning", "--limit-concurrency", "256"]
    command += ["--http", "service.guards_protocol:HeaderTimeoutProtocol"]  # as `make serve`
    log = (folder / f"{app.split(':')[0]}.log").open("ab")
    proc = subprocess.Popen(command, cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT)
    base = f"http://127.0.0.1:{port}"
    for _ in range(600):
        try:
            if httpx.get(f"{base}/readyz" if "service" in app else f"{base}/livez").is_success:
                return proc, base
        except httpx.HTTPError:
            pass
        time.sleep(0.5)
    proc.kill()
    raise RuntimeError(f"{app} did not start")


async def _client(
    base: str, mix: list[tuple[float, str, str, Any]], until: float, seed: int, out: dict[str, Any]
) -> None:
    rng = random.Random(seed)
    weights = [w for w, *_ in mix]
    limits = httpx.Limits(max_connections=1, max_keepalive_connections=1)
    async with httpx.AsyncClient(base_url=base, timeout=60, limits=limits) as client:
        while time.perf_counter() < until:
            _, method, path, body = rng.choices(mix, weights)[0]
            start = time.perf_counter()
            try:
                answer = await client.request(method, path, json=body)
            except httpx.HTTPError:
                out["errors"] += 1
                continue
            out["latency"].append(time.perf_counter() - start)
            if answer.status_code == 503 and "retry-after" in answer.headers:
                out["overloaded"] += 1
            elif answer.status_code >= 500:
                out["errors"] += 1


async def load(base: str, mix: list[Any], connections: int, duration: float) -> dict[str, Any]:
    """``connections`` clients sending ``mix`` back to back for ``duration`` s; their figures."""
    out: dict[str, Any] = {"latency": [], "errors": 0, "overloaded": 0}
    until = time.perf_counter() + duration
    await asyncio.gather(*(_client(base, mix, until, k, out) for k in range(connections)))
    out["rps"] = len(out["latency"]) / duration
    return out


def main(quick: bool = False) -> str:
    """Run both targets at 16 and 64 connections; a Markdown table."""
    duration = 8.0 if quick else 25.0  # 4 rows: the three service modules stay under 2.5 min
    rows = ["| target | connections | req/s | p50 ms | p95 ms | p99 ms | errors | 503 | load |"]
    rows.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        targets: list[tuple[str, str, list[Any]]] = [
            ("bench._trivial_app:app", "trivial FastAPI", TRIVIAL_MIX),
            ("service.app:app", "waypath", SERVICE_MIX),
        ]
        for app, name, mix in targets:
            proc, base = start_server(app, folder)
            try:
                for connections in (16, 64):
                    result = asyncio.run(load(base, mix, connections, duration))
                    p50, p95, p99 = np.percentile(result["latency"], [50, 95, 99]) * 1e3
                    rows.append(
                        f"| {name} | {connections} | {result['rps']:.0f} | {p50:.1f} | "
                        f"{p95:.1f} | {p99:.1f} | {result['errors']} | {result['overloaded']} "
                        f"| {os.getloadavg()[0]:.1f} |"
                    )
            finally:
                proc.terminate()
                proc.wait(timeout=30)
    return "\n".join(rows)


if __name__ == "__main__":
    print(main("--quick" in sys.argv))
