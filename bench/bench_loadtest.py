"""Load test: the service against a trivial FastAPI endpoint, 16 and 64 connections, same run.

Three targets, each in uvicorn on loopback: the trivial endpoint, one service
process with its planner pool on a fresh SQLite file, and two service replicas
sharing one fresh PostgreSQL database (created on the server of
``WAYPATH_TEST_DATABASE_URL``, by default 127.0.0.1:5432, and dropped after),
the clients' connections spread over the two round-robin as a load balancer
would. For ``duration`` seconds (30; 4 with ``--quick``), ``connections``
clients send requests back to back: for the service a mix (50% small cubic
plans, 20% ``/livez``, 15% small grid paths, 15% stored cubics); for the
baseline its one endpoint and ``/livez`` in the same proportions. Reported:
requests per second, p50/p95/p99 latency, errors (status >= 500 other than
503, a store not acknowledged, and transport errors), 503 answers with
``Retry-After`` counted apart, and for the replicas every acknowledged store
read back through the other replica and compared with the store's answer.
The load generator shares the machine's cores with the servers, so the
figures are relative, not absolute.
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
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager
from pathlib import Path
from typing import Any

import httpx
import numpy as np

from service.db import LOCAL_POSTGRES as DEFAULT_POSTGRES
from service.db import scratch_postgres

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


@contextmanager
def postgres_database() -> Iterator[str | None]:
    """A fresh PostgreSQL database's URL, dropped after (None when no server answers)."""
    server = os.environ.get("WAYPATH_TEST_DATABASE_URL") or DEFAULT_POSTGRES
    with ExitStack() as stack:
        try:
            url: str | None = stack.enter_context(scratch_postgres(server, prefix="waypath_bench"))
        except Exception:  # no server answers: the replica rows are left out, and say so
            url = None
        yield url


def start_servers(
    app: str, folder: Path, logs: list[str], **env: str
) -> list[tuple[subprocess.Popen[bytes], str]]:
    """Serve ``app`` with uvicorn once per name in ``logs``, each on a free loopback port.

    The processes start together (``env``: extra variables); returned when each is ready.
    """
    env = dict(os.environ, **{"WAYPATH_DATABASE_URL": f"sqlite:///{folder}/load.sqlite3", **env})
    servers = []
    for log_name in logs:
        port = _port()
        command = [sys.executable, "-m", "uvicorn", app, "--host", "127.0.0.1"]
        command += ["--port", str(port), "--log-level", "warning", "--limit-concurrency", "256"]
        command += ["--http", "service.guards_protocol:HeaderTimeoutProtocol"]  # as `make serve`
        log = (folder / f"{log_name}.log").open("ab")
        proc = subprocess.Popen(command, cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT)
        servers.append((proc, f"http://127.0.0.1:{port}"))
    probe = "/readyz" if "service" in app else "/livez"
    waiting = [base for _, base in servers]
    for _ in range(600):
        for base in list(waiting):
            try:
                if httpx.get(f"{base}{probe}").is_success:
                    waiting.remove(base)
            except httpx.HTTPError:
                pass
        if not waiting:
            return servers
        time.sleep(0.5)
    _stop([proc for proc, _ in servers])
    raise RuntimeError(f"{app} did not start")


def start_server(app: str, folder: Path, **env: str) -> tuple[subprocess.Popen[bytes], str]:
    """Serve ``app`` with uvicorn on a free loopback port (``env``: extra variables)."""
    return start_servers(app, folder, [app.split(":")[0]], **env)[0]


def _stop(procs: list[subprocess.Popen[bytes]]) -> None:
    for proc in procs:
        proc.terminate()
    for proc in procs:
        proc.wait(timeout=30)


async def _client(
    base: str, mix: list[tuple[float, str, str, Any]], until: float, seed: int, out: dict[str, Any]
) -> None:
    """One connection to ``base``; acknowledged stores kept in ``out["stored"]`` by replica."""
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
            elif "store=true" in path:
                if answer.is_success and "id" in (stored := answer.json()):
                    out["stored"].setdefault(base, []).append(stored)
                else:  # a store that is not acknowledged (no 5xx) is an error here too
                    out["errors"] += 1


async def load(
    bases: list[str], mix: list[Any], connections: int, duration: float
) -> dict[str, Any]:
    """``connections`` clients sending ``mix`` for ``duration`` s, spread over ``bases``."""
    out: dict[str, Any] = {"latency": [], "errors": 0, "overloaded": 0, "stored": {}}
    until = time.perf_counter() + duration
    clients = (_client(bases[k % len(bases)], mix, until, k, out) for k in range(connections))
    await asyncio.gather(*clients)
    out["rps"] = len(out["latency"]) / duration
    return out


async def read_back(bases: list[str], stored: dict[str, list[Any]]) -> tuple[int, int]:
    """Every acknowledged store read through the other replica: (identical, acknowledged)."""
    pending = [
        (bases[(bases.index(base) + 1) % len(bases)], answer)
        for base, answers in stored.items()
        for answer in answers
    ]
    total = len(pending)
    same = 0

    async def reader() -> None:
        nonlocal same
        async with httpx.AsyncClient(timeout=60) as client:
            while pending:
                other, answer = pending.pop()
                read = await client.get(f"{other}/v1/trajectories/{answer['id']}")
                same += read.status_code == 200 and read.json() == answer

    await asyncio.gather(*(reader() for _ in range(8)))
    return same, total


def _row(name: str, connections: int, result: dict[str, Any], check: str) -> str:
    p50, p95, p99 = np.percentile(result["latency"], [50, 95, 99]) * 1e3
    return (
        f"| {name} | {connections} | {result['rps']:.0f} | {p50:.1f} | {p95:.1f} | {p99:.1f} "
        f"| {result['errors']} | {result['overloaded']} | {check} | {os.getloadavg()[0]:.1f} |"
    )


def main(quick: bool = False) -> str:
    """Run the three targets at 16 and 64 connections; a Markdown table."""
    duration = 4.0 if quick else 30.0  # 6 rows: the module about 3.3 min in all (--quick ~40 s)
    rows = [
        "| target | connections | req/s | p50 ms | p95 ms | p99 ms | errors | 503 "
        "| stores read through the other replica | load |"
    ]
    rows.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    began = time.monotonic()
    with tempfile.TemporaryDirectory() as tmp, postgres_database() as url:
        folder = Path(tmp)
        targets: list[tuple[str, str, list[Any], dict[str, str]]] = [
            ("bench._trivial_app:app", "trivial FastAPI", TRIVIAL_MIX, {}),
            ("service.app:app", "waypath, SQLite", SERVICE_MIX, {}),
        ]
        if url is not None:  # one planner process each: the same two as the one service
            shared = {"WAYPATH_DATABASE_URL": url, "WAYPATH_PLANNER_WORKERS": "1"}
            targets.append(
                ("service.app:app", "2 waypath replicas, PostgreSQL", SERVICE_MIX, shared)
            )
        for app, name, mix, env in targets:
            replicas = 2 if "replicas" in name else 1
            logs = [f"{name.split(',')[0].replace(' ', '-')}-{k}" for k in range(replicas)]
            servers = start_servers(app, folder, logs, **env)
            bases = [base for _, base in servers]
            try:
                for connections in (16, 64):
                    result = asyncio.run(load(bases, mix, connections, duration))
                    check = "-"
                    if replicas > 1:
                        same, total = asyncio.run(read_back(bases, result["stored"]))
                        check = f"{same} of {total}"
                    rows.append(_row(name, connections, result, check))
                    seconds = time.monotonic() - began
                    print(f"loadtest: {rows[-1]} at {seconds:.0f} s", file=sys.stderr)
            finally:
                _stop([proc for proc, _ in servers])
    if url is None:
        rows.append("\n(no PostgreSQL server answered: the two-replica rows were not run)")
    return "\n".join(rows)


if __name__ == "__main__":
    print(main("--quick" in sys.argv))
