"""Service endpoints over real HTTP."""

from __future__ import annotations

import httpx
import pytest

pytestmark = pytest.mark.http


def test_livez_and_readyz(http: httpx.Client) -> None:
    assert http.get("/livez").json()["status"] == "ok"
    assert http.get("/readyz").json()["status"] == "ok"


def test_solvers_lists_versions(http: httpx.Client) -> None:
    solvers = {s["name"]: s for s in http.get("/v1/solvers").json()["solvers"]}
    for name in ("osqp", "qpsolvers", "casadi", "python-fcl"):
        assert solvers[name]["available"] is True
        assert solvers[name]["version"]


def test_unknown_route_is_a_problem(http: httpx.Client) -> None:
    r = http.get("/v1/nowhere")
    assert r.status_code == 404
    assert r.headers["content-type"].startswith("application/problem+json")
    assert r.json()["type"] == "/problems/not-found"
