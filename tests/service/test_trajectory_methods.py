"""The method registry drives the wire Literal, the per-method field checks, examples and docs."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, get_args

import httpx
import numpy as np
import pytest

from schemas.examples.trajectories import TRAJECTORY_EXAMPLES
from schemas.programs import ReplayRequest
from schemas.trajectories import TrajectoryMethod, TrajectoryRequest
from service.adapters.programs import replay_request
from service.adapters.trajectories import plan_request
from service.storage import ProgramPointRecord, ProgramRecord
from solvers.errors import InvalidInput
from solvers.registry import Registry
from solvers.trajectory import (
    COMMON_FIELDS,
    LIMIT_DRIVEN,
    METHOD_FIELDS,
    TRAJECTORY_METHODS,
    TrajectorySpec,
    plan_trajectory,
)

ROOT = Path(__file__).resolve().parents[2]
METHODS = TRAJECTORY_METHODS.names()


def test_wire_literal_is_the_registry() -> None:
    assert set(get_args(TrajectoryMethod)) == set(METHODS)
    assert set(get_args(ReplayRequest.model_fields["method"].annotation)) == set(METHODS)


def test_request_fields_are_the_common_and_the_method_fields() -> None:
    assert set(TrajectoryRequest.model_fields) == COMMON_FIELDS | METHOD_FIELDS
    assert not COMMON_FIELDS & METHOD_FIELDS
    for info in TRAJECTORY_METHODS:
        assert info.fields <= METHOD_FIELDS, info.name
        assert set(info.hints) <= METHOD_FIELDS - info.fields, info.name
        assert info.summary, info.name


def test_limit_driven_methods() -> None:
    driven = {info.name for info in TRAJECTORY_METHODS if info.has(LIMIT_DRIVEN)}
    assert driven == {"ptp", "time_optimal", "min_jerk"}


def _example(method: str) -> dict[str, Any]:
    for example in TRAJECTORY_EXAMPLES.values():
        if example["value"]["method"] == method:
            return dict(example["value"])
    raise AssertionError(f"no example for {method}")


def _valid_value(field: str, n: int, dof: int) -> object:
    """A value of ``field`` that passes the wire schema and the shape checks."""
    return {
        "times": [float(i) for i in range(n)],
        "durations": [1.0] * (n - 1),
        "velocities": [[0.0] * dof] * n,
        "accelerations": [[0.0] * dof] * n,
        "via_velocities": "heuristic",
        "robot": {"preset": "planar_2r"},
        "tool_velocities": [[0.0, 0.0]] * n,
        "blend_acceleration": [100.0] * dof,
        "sync": "time",
        "objective": "jerk",
        "min_snap": False,
        "pass_through": False,
    }[field]


UNUSED = [
    (m, f) for m in METHODS for f in sorted(METHOD_FIELDS - TRAJECTORY_METHODS.info(m).fields)
]


@pytest.mark.parametrize(("method", "field"), UNUSED)
def test_a_field_the_method_does_not_read_is_refused(method: str, field: str) -> None:
    body = _example(method)
    body.pop("times" if field == "durations" else "durations", None)
    n, dof = len(body["waypoints"]), len(body["waypoints"][0])
    body[field] = _valid_value(field, n, dof)
    request = TrajectoryRequest.model_validate(body)
    with pytest.raises(InvalidInput) as info:
        plan_request(request, 10_000)
    assert info.value.loc == (field,)
    assert f"{field} is not used by method {method!r}" in info.value.detail
    assert info.value.extras["unused_fields"] == [field]


@pytest.mark.parametrize("method", METHODS)
def test_an_example_of_every_method_plans_and_certifies(method: str) -> None:
    answer = plan_request(TrajectoryRequest.model_validate(_example(method)), 10_000)
    assert answer.method == method and answer.verification.ok


@pytest.mark.parametrize("method", METHODS)
def test_every_method_has_a_docs_section(method: str) -> None:
    headings = [
        line
        for doc in ("methods.md", "limits.md")
        for line in (ROOT / "docs" / doc).read_text().splitlines()
        if line.startswith("## ")
    ]
    assert any(line[3:].split()[0].strip("`") == method for line in headings), method


def test_the_docs_field_table_is_the_registry() -> None:
    text = (ROOT / "docs" / "methods.md").read_text()
    rows = dict(re.findall(r"^\| `(\w+)` \| ([^|]*) \|", text, flags=re.MULTILINE))
    assert set(rows) == set(METHODS)
    for info in TRAJECTORY_METHODS:
        listed = set(re.findall(r"`(\w+)`", rows[info.name]))
        assert listed == set(info.fields), info.name


def test_python_callers_get_the_same_refusal() -> None:
    spec = TrajectorySpec(
        "cubic",
        np.array([[0.0], [1.0]]),
        times=np.array([0.0, 1.0]),
        blend_acceleration=np.array([1.0]),
    )
    with pytest.raises(InvalidInput, match="blend_acceleration is not used by method 'cubic'"):
        plan_trajectory(spec)


def test_unknown_method_names_the_choices() -> None:
    with pytest.raises(InvalidInput) as info:
        TRAJECTORY_METHODS.info("spline")
    assert info.value.loc == ("method",)
    assert info.value.extras["allowed"] == list(METHODS)


def test_a_registry_refuses_a_second_plan_for_one_name() -> None:
    registry: Registry[Any] = Registry("test", "tests.solvers")

    def first() -> None:
        """First."""

    def second() -> None:
        """Second."""

    registry.register("a", fields={"x"})(first)
    with pytest.raises(ValueError, match="registered twice"):
        registry.register("a")(second)


CUBIC = {"method": "cubic", "waypoints": [[15.0], [75.0]], "times": [0.0, 3.0]}


@pytest.mark.http
@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("blend_acceleration", [50.0]),
        ("sync", "none"),
        ("objective", "snap"),
        ("pass_through", True),
    ],
)
def test_cubic_refuses_what_it_would_ignore(http: httpx.Client, field: str, value: object) -> None:
    r = http.post("/v1/trajectories", json={**CUBIC, field: value})
    assert r.status_code == 422, r.text
    problem = r.json()
    assert r.headers["content-type"].startswith("application/problem+json")
    assert problem["type"] == "/problems/validation"
    assert problem["errors"][0]["loc"] == ["body", field]
    assert f"{field} is not used by method 'cubic'" in problem["detail"]
    assert problem["method"] == "cubic" and problem["unused_fields"] == [field]


@pytest.mark.http
def test_null_means_not_given(http: httpx.Client) -> None:
    r = http.post("/v1/trajectories", json={**CUBIC, "blend_acceleration": None, "min_snap": None})
    assert r.status_code == 200, r.text


@pytest.mark.http
@pytest.mark.parametrize("method", METHODS)
def test_every_method_has_a_named_example_that_works_over_http(
    http: httpx.Client, method: str
) -> None:
    body = http.get("/openapi.json").json()["paths"]["/v1/trajectories"]["post"]["requestBody"]
    content = body["content"]["application/json"]
    examples = [e for e in content["examples"].values() if e["value"]["method"] == method]
    assert examples, f"no named example for {method}"
    fields = ", ".join(f"`{f}`" for f in sorted(TRAJECTORY_METHODS.info(method).fields))
    assert all(fields in e["description"] for e in examples)
    assert f"| `{method}` |" in content["schema"]["description"]
    r = http.post("/v1/trajectories", json=examples[0]["value"])
    assert r.status_code == 200, r.text
    assert r.json()["verification"]["ok"] is True


def test_a_replay_sets_only_what_its_method_reads() -> None:
    points = [ProgramPointRecord(i, [float(i), 0.0], None) for i in range(3)]
    program = ProgramRecord("p", 0.0, "pick", 2, 1.0, {"velocity": [1.0, 1.0]}, points)
    for method in METHODS:
        replay = ReplayRequest.model_validate({"method": method})
        request = replay_request(program, replay)
        assert "via_velocities" not in request.model_fields_set
        limit_driven = TRAJECTORY_METHODS.info(method).has(LIMIT_DRIVEN)
        assert ("times" in request.model_fields_set) is not limit_driven, method


@pytest.mark.parametrize(
    ("body", "why"),
    [
        ({"method": "lspb", "times": [0.0, 1.0], "blend_acceleration": [10.0]}, "with times"),
        (
            {"method": "time_optimal", "waypoints": [[0.0], [1.0], [0.5]]},
            "through more than two waypoints",
        ),
    ],
)
def test_sync_is_refused_where_the_method_ignores_it(body: dict[str, Any], why: str) -> None:
    request = TrajectoryRequest.model_validate(
        {
            "waypoints": [[0.0], [1.0]],
            "limits": {"velocity": [1.0], "acceleration": [1.0]},
            **body,
            "sync": "time",
        }
    )
    with pytest.raises(InvalidInput, match=why) as info:
        plan_request(request, 10_000)
    assert info.value.loc == ("sync",)
