"""Access control and request safety over HTTP: keys and scopes, Host, JSON shape, headers."""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from service.auth import bind_host, required_scopes
from service.settings import Settings
from tests._server import ROOT, running_server

pytestmark = pytest.mark.http

CUBIC = {"method": "cubic", "waypoints": [[0.0], [1.0]], "times": [0.0, 1.0]}
KEYS = {
    "planner-key": ["plan"],
    "cell-key": ["plan", "store"],
    "ops-key": ["plan", "store", "admin"],
}


def _secret(name: str) -> bytes:
    return f"s3cret-{name}".encode()


def _h(name: str, bearer: bool = False) -> dict[str, str]:
    key = _secret(name).decode()
    return {"Authorization": f"Bearer {key}"} if bearer else {"X-API-Key": key}


def _keys_json() -> str:
    return json.dumps(
        [
            {"name": name, "sha256": hashlib.sha256(_secret(name)).hexdigest(), "scopes": scopes}
            for name, scopes in KEYS.items()
        ]
    )


@pytest.fixture(scope="module")
def keyed(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    folder = tmp_path_factory.mktemp("keyed")
    env = {
        "WAYPATH_API_KEYS": _keys_json(),
        "WAYPATH_PLANNER_WORKERS": "1",
        "WAYPATH_CORS_ORIGINS": '["https://cell.example"]',
    }
    with running_server(folder / "k.sqlite3", folder / "k.log", **env) as base:
        yield base


def test_keys_and_scopes(keyed: str) -> None:
    with httpx.Client(base_url=keyed, timeout=60) as client:
        assert client.get("/livez").status_code == 200
        assert client.get("/readyz").status_code == 200
        none = client.post("/v1/trajectories", json=CUBIC)
        assert none.status_code == 401
        assert none.headers["content-type"] == "application/problem+json"
        assert none.json()["type"] == "/problems/unauthorized"
        assert none.headers["www-authenticate"].startswith("Bearer")
        wrong = client.post("/v1/trajectories", json=CUBIC, headers={"X-API-Key": "guess"})
        assert wrong.status_code == 401
        bearer = _h("planner-key", bearer=True)
        assert client.post("/v1/trajectories", json=CUBIC, headers=bearer).status_code == 200
        store = client.post("/v1/trajectories?store=true", json=CUBIC, headers=bearer)
        assert store.status_code == 403 and store.json()["type"] == "/problems/forbidden"
        assert client.get("/metrics", headers=bearer).status_code == 403
        assert client.get("/metrics", headers=_h("ops-key")).status_code == 200
        cell = _h("cell-key")
        stored = client.post("/v1/trajectories?store=true", json=CUBIC, headers=cell).json()
        assert client.get(f"/v1/trajectories/{stored['id']}", headers=bearer).status_code == 403
        assert client.get(f"/v1/trajectories/{stored['id']}", headers=cell).status_code == 200
        assert client.post("/v1/programs", json={"name": "p", "dof": 1}, headers=cell).is_success


def test_deleting_another_keys_data_needs_admin(keyed: str) -> None:
    with httpx.Client(base_url=keyed, timeout=60) as client:
        ops = _h("ops-key")
        stored = client.post("/v1/trajectories?store=true", json=CUBIC, headers=ops).json()
        cell = client.delete(f"/v1/trajectories/{stored['id']}", headers=_h("cell-key"))
        assert cell.status_code == 403
        mine = client.post("/v1/trajectories?store=true", json=CUBIC, headers=_h("cell-key")).json()
        assert client.delete(f"/v1/trajectories/{mine['id']}", headers=ops).status_code == 204


def test_keys_are_never_logged(keyed: str, tmp_path_factory: pytest.TempPathFactory) -> None:
    log = next(Path(tmp_path_factory.getbasetemp()).glob("keyed*/k.log")).read_text()
    assert "request" in log
    for name in KEYS:
        assert _secret(name).decode() not in log
    assert "Bearer" not in log


def test_cors_and_security_headers(keyed: str) -> None:
    with httpx.Client(base_url=keyed, timeout=60) as client:
        answer = client.get("/livez", headers={"Origin": "https://cell.example"})
        assert answer.headers["access-control-allow-origin"] == "https://cell.example"
        other = client.get("/livez", headers={"Origin": "https://evil.example"})
        assert "access-control-allow-origin" not in other.headers
        assert answer.headers["x-content-type-options"] == "nosniff"
        assert answer.headers["x-frame-options"] == "DENY"
        assert answer.headers["referrer-policy"] == "no-referrer"


def test_open_service_refuses_foreign_hosts_duplicate_keys_and_deep_json(
    http: httpx.Client,
) -> None:
    assert (
        "access-control-allow-origin"
        not in http.get("/livez", headers={"Origin": "https://x.example"}).headers
    )
    rebinding = http.get("/v1/solvers", headers={"Host": "evil.example:8000"})
    assert rebinding.status_code == 400 and rebinding.json()["type"] == "/problems/invalid-host"
    assert http.get("/v1/solvers", headers={"Host": "localhost:1234"}).status_code == 200
    assert http.get("/livez", headers={"Host": "10.1.2.3:8000"}).status_code == 200  # probes
    body = '{"method": "cubic", "method": "linear", "waypoints": [[0.0], [1.0]], "times": [0, 1]}'
    dup = http.post("/v1/trajectories", content=body, headers={"Content-Type": "application/json"})
    assert dup.status_code == 422 and "twice" in dup.json()["detail"]
    deep = http.post("/v1/trajectories", content="[" * 5000 + "]" * 5000)
    assert deep.status_code == 422 and "max_json_depth" in deep.json()["detail"]


def test_scope_rules() -> None:
    assert required_scopes("GET", "/livez", "") == frozenset()
    assert required_scopes("POST", "/v1/paths", "") == {"plan"}
    assert required_scopes("POST", "/v1/trajectories/cartesian", "store=true") == {"plan", "store"}
    assert required_scopes("GET", "/v1/trajectories/abc/table", "rate=10") == {"store"}
    assert required_scopes("POST", "/v1/programs/abc/points", "") == {"store"}
    assert required_scopes("GET", "/metrics", "") == {"admin"}
    settings = Settings()
    assert bind_host(settings, ["/v/uvicorn/__main__.py", "a:b", "--host", "0.0.0.0"]) == "0.0.0.0"
    assert bind_host(settings, ["/x/bin/uvicorn", "a:b"]) == "127.0.0.1"
    assert bind_host(settings, ["pytest"]) is None


def test_no_keys_beyond_loopback_refuses_to_start(tmp_path: Path) -> None:
    env = {"WAYPATH_DATABASE_URL": f"sqlite:///{tmp_path}/r.sqlite3", "PATH": "/usr/bin:/bin"}
    command = [
        sys.executable,
        "-m",
        "uvicorn",
        "service.app:app",
        "--host",
        "0.0.0.0",
        "--port",
        "0",
    ]
    done = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode != 0
    assert "WAYPATH_API_KEYS" in done.stderr and "WAYPATH_AUTH=none" in done.stderr
