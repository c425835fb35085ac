"""Hardening over real HTTP: bad bodies, oversize bodies, floods, concurrency. Never a 5xx."""

from __future__ import annotations

import json
import socket
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from urllib.parse import urlsplit

import httpx
import pytest

from tests._problems import assert_problem

pytestmark = pytest.mark.http

GOOD = {"method": "cubic", "waypoints": [[0.0, 1.0], [1.0, 0.0]], "times": [0.0, 2.0]}
GOOD_TEXT = json.dumps(GOOD)
LIMIT = 4 * 1024 * 1024  # settings.max_body_bytes default


def _post_raw(
    http: httpx.Client, body: bytes, content_type: str = "application/json"
) -> httpx.Response:
    return http.post("/v1/trajectories", content=body, headers={"content-type": content_type})


@pytest.mark.parametrize("cut", [1, 10, len(GOOD_TEXT) // 2, len(GOOD_TEXT) - 1])
def test_truncated_json_is_a_validation_problem(http: httpx.Client, cut: int) -> None:
    r = _post_raw(http, GOOD_TEXT[:cut].encode())
    problem = assert_problem(r, 422, "validation")
    assert "JSON" in str(problem["detail"])


@pytest.mark.parametrize("body", [b"", b"null", b"[]", b"42", b'"cubic"', b"\xff\xfe", b"{,}"])
def test_bodies_that_are_not_a_request_object(http: httpx.Client, body: bytes) -> None:
    assert_problem(_post_raw(http, body), 422, "validation")


def test_body_over_the_limit_with_a_length_is_a_413_problem(http: httpx.Client) -> None:
    body = b'{"method": "cubic", "pad": "' + b"x" * LIMIT + b'"}'
    problem = assert_problem(_post_raw(http, body), 413, "too-large")
    assert problem["limit"] == LIMIT
    assert str(LIMIT) in str(problem["detail"]) and "max_body_bytes" in str(problem["detail"])


def test_body_over_the_limit_without_a_length_is_a_413_problem(http: httpx.Client) -> None:
    def chunks() -> Iterator[bytes]:
        yield b'{"method": "cubic", "pad": "'
        for _ in range(5):
            yield b"x" * (1024 * 1024)
        yield b'"}'

    r = http.post(
        "/v1/trajectories", content=chunks(), headers={"content-type": "application/json"}
    )
    assert "content-length" not in r.request.headers
    problem = assert_problem(r, 413, "too-large")
    assert problem["limit"] == LIMIT


def test_a_body_just_under_the_limit_is_read(http: httpx.Client) -> None:
    pad = LIMIT - len(GOOD_TEXT) - 20
    body = GOOD_TEXT[:-1] + ', "pad": "' + "x" * pad + '"}'
    assert len(body) <= LIMIT
    problem = assert_problem(_post_raw(http, body.encode()), 422, "validation")
    assert problem["errors"][0]["loc"] == ["body", "pad"]  # read, parsed, unknown key


@pytest.mark.parametrize(
    "content_type", ["text/plain", "application/x-www-form-urlencoded", "application/xml"]
)
def test_a_body_that_is_not_json_is_a_415_problem(http: httpx.Client, content_type: str) -> None:
    problem = assert_problem(
        _post_raw(http, GOOD_TEXT.encode(), content_type), 415, "unsupported-media-type"
    )
    assert content_type in str(problem["detail"])


def test_json_with_a_charset_is_accepted(http: httpx.Client) -> None:
    r = _post_raw(http, GOOD_TEXT.encode(), "application/json; charset=utf-8")
    assert r.status_code == 200


def test_fifty_bad_requests_then_a_good_one(http: httpx.Client) -> None:
    bad = [
        b'{"method": "cubic"',
        b'{"method": "cubic", "waypoints": [[NaN], [1.0]], "times": [0, 1]}',
        b'{"method": "cubic", "waypoints": [[0.0], [1.0]], "times": [0, 0]}',
        b'{"method": "cubic", "waypoints": [[0.0], [1.0, 2.0]], "times": [0, 1]}',
        b'{"method": "cubic", "waypoints": "many", "times": [0, 1]}',
    ]
    for k in range(50):
        r = _post_raw(http, bad[k % len(bad)])
        assert 400 <= r.status_code < 500, r.text
    assert http.post("/v1/trajectories", json=GOOD).status_code == 200


def test_a_client_that_hangs_up_mid_body_does_not_hurt_the_server(live_server: str) -> None:
    url = urlsplit(live_server)
    with socket.create_connection((url.hostname, url.port), timeout=10) as sock:
        sock.sendall(
            b"POST /v1/trajectories HTTP/1.1\r\nHost: x\r\n"
            b"Content-Type: application/json\r\nContent-Length: 1000\r\n\r\n"
            + GOOD_TEXT.encode()[:40]
        )
    assert httpx.post(f"{live_server}/v1/trajectories", json=GOOD, timeout=60).status_code == 200


def test_concurrent_requests_are_all_answered(live_server: str) -> None:
    bodies = [
        {**GOOD, "waypoints": [[0.0, 1.0], [1.0 + k * 0.1, 0.0]], "sample_rate": 50}
        if k % 4
        else {"method": "cubic", "waypoints": [[0.0], [1.0]], "times": [0, 0]}
        for k in range(20)
    ]

    def send(body: dict[str, object]) -> int:
        with httpx.Client(base_url=live_server, timeout=60) as client:
            return client.post("/v1/trajectories", json=body).status_code

    with ThreadPoolExecutor(max_workers=20) as executor:
        statuses = list(executor.map(send, bodies))
    assert statuses == [422 if k % 4 == 0 else 200 for k in range(20)]


def test_concurrent_stores_are_all_kept(live_server: str) -> None:
    def store(k: int) -> tuple[str, list[list[list[float]]]]:
        body = {**GOOD, "waypoints": [[0.0, 1.0], [1.0 + k, 0.0]]}
        with httpx.Client(base_url=live_server, timeout=60) as client:
            r = client.post("/v1/trajectories", params={"store": "true"}, json=body)
            assert r.status_code == 200, r.text
            return r.json()["id"], r.json()["coefficients"]

    with ThreadPoolExecutor(max_workers=20) as executor:
        stored = list(executor.map(store, range(20)))
    assert len({trajectory_id for trajectory_id, _ in stored}) == 20
    with httpx.Client(base_url=live_server, timeout=60) as client:
        for trajectory_id, coefficients in stored:
            assert client.get(f"/v1/trajectories/{trajectory_id}").json()["coefficients"] == (
                coefficients
            )
