"""Random bodies over real HTTP: never a 5xx, always a problem document or a true answer."""

from __future__ import annotations

import json
from typing import Any

import httpx
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from solvers.trajectory import TRAJECTORY_METHODS

pytestmark = pytest.mark.http

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=5),
)
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=4), max_leaves=20)
methods = st.sampled_from([*TRAJECTORY_METHODS.names(), "bogus"])
fields = st.sampled_from(
    [
        "waypoints",
        "times",
        "durations",
        "velocities",
        "accelerations",
        "via_velocities",
        "blend_acceleration",
        "limits",
        "sync",
        "pass_through",
        "sample_rate",
        "strict",
        "extra",
    ]
)


def _check(r: httpx.Response) -> None:
    assert r.status_code < 500, r.text
    if r.status_code >= 400:
        assert r.headers["content-type"].startswith("application/problem+json")
        body = r.json()
        assert body["type"].startswith("/problems/") and body["detail"]
    else:
        assert r.json()["verification"]["ok"] is True


@settings(max_examples=80, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(methods, st.dictionaries(fields, values, max_size=5))
def test_random_bodies_never_break_the_server(
    http: httpx.Client, method: str, patch: dict[str, Any]
) -> None:
    body: dict[str, Any] = {
        "method": method,
        "waypoints": [[0.0, 1.0], [1.0, -1.0]],
        "times": [0.0, 2.0],
        **patch,
    }
    text = json.dumps(body, allow_nan=True)
    _check(
        http.post(
            "/v1/trajectories", content=text.encode(), headers={"content-type": "application/json"}
        )
    )


@settings(max_examples=40, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    st.lists(st.lists(st.floats(-10, 10), min_size=1, max_size=3), min_size=2, max_size=5),
    st.lists(st.floats(-5, 20), min_size=2, max_size=5),
    st.sampled_from(["cubic", "quintic"]),
)
def test_random_numbers_give_answers_or_clean_refusals(
    http: httpx.Client, waypoints: list[list[float]], times: list[float], method: str
) -> None:
    _check(
        http.post(
            "/v1/trajectories", json={"method": method, "waypoints": waypoints, "times": times}
        )
    )
