"""Start and stop a real uvicorn process serving ``service.app:app`` on loopback."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]

__all__ = ["ROOT", "running_server", "server_process"]


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


@contextmanager
def running_server(db: Path, log: Path, *uvicorn_args: str, **env_overrides: str) -> Iterator[str]:
    """Run uvicorn with its database at ``db`` (and ``WAYPATH_*`` overrides); yield its URL."""
    with server_process(db, log, *uvicorn_args, **env_overrides) as (base, _proc):
        yield base


@contextmanager
def server_process(
    db: Path, log: Path, *uvicorn_args: str, **env_overrides: str
) -> Iterator[tuple[str, subprocess.Popen[bytes]]]:
    """:func:`running_server`, yielding the process too (for the kill tests)."""
    port = _free_port()
    env = {**os.environ, "WAYPATH_DATABASE_URL": f"sqlite:///{db}", **env_overrides}
    with log.open("ab") as out:
        proc = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "uvicorn",
                "service.app:app",
                "--host",
                "127.0.0.1",
                "--port",
                str(port),
                "--log-level",
                "warning",
                "--http",
                "service.guards_protocol:HeaderTimeoutProtocol",  # as `make serve` runs it
                *uvicorn_args,
            ],
            cwd=ROOT,
            env=env,
            stdout=out,
            stderr=subprocess.STDOUT,
        )
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 300  # a cold numba cache: the workers compile first
    while True:
        try:
            if httpx.get(f"{base}/readyz", timeout=1.0).status_code == 200:
                break
        except httpx.HTTPError:
            pass
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            raise RuntimeError(f"uvicorn did not start:\n{log.read_text()}")
        time.sleep(0.2)
    try:
        yield base, proc
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
