"""POST /v1/paths over real HTTP: every example, Moving AI lengths, and bad input."""

from __future__ import annotations

import itertools
import json
from typing import Any

import httpx
import numpy as np
import pytest
import shapely
from hypothesis import event, given, settings
from hypothesis import strategies as st

from schemas.examples.paths import PATH_EXAMPLES
from schemas.paths import PATH_METHODS
from tests.solvers.paths.grid_oracles import dijkstra_length
from tests.solvers.paths.movingai import read_map, read_scenarios, require_data

pytestmark = pytest.mark.http

ROOM: dict[str, Any] = {
    "method": "grid",
    "bounds": [0.0, 0.0, 10.0, 10.0],
    "obstacles": [{"type": "circle", "center": [5.0, 5.0], "radius": 1.5}],
    "robot": {"shape": "circle", "radius": 0.25},
    "start": [1.0, 1.0],
    "goal": [9.0, 9.0],
    "resolution": 0.1,
    "clearance": 0.05,
}


def _problem(r: httpx.Response, status: int, slug: str) -> dict[str, Any]:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    body = r.json()
    assert body["type"] == f"/problems/{slug}"
    assert body["status"] == status and body["title"] and body["detail"]
    assert body["errors"], body
    return body


def _raw(http: httpx.Client, text: str) -> httpx.Response:
    return http.post(
        "/v1/paths", content=text.encode(), headers={"content-type": "application/json"}
    )


def test_openapi_lists_an_example_for_every_method(http: httpx.Client) -> None:
    spec = http.get("/openapi.json").json()
    examples = spec["paths"]["/v1/paths"]["post"]["requestBody"]["content"]["application/json"][
        "examples"
    ]
    methods = {e["value"]["method"] for e in examples.values()}
    assert methods == set(PATH_METHODS)
    schemas = spec["components"]["schemas"]
    assert schemas["PathRequest"]["properties"]["obstacles"]["maxItems"] == 1000
    assert schemas["Occupancy"]["properties"]["rows"]["maxItems"] == 4096


@pytest.mark.parametrize("name", sorted(PATH_EXAMPLES))
def test_every_example_answers_with_a_true_certificate(http: httpx.Client, name: str) -> None:
    value = PATH_EXAMPLES[name]["value"]
    r = http.post("/v1/paths", json=value)
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["method"] == value["method"]
    assert body["verification"]["ok"] is True
    path = body["path"]
    assert path[0] == value["start"] and path[-1] == value["goal"]
    kinds = {c["kind"] for c in body["verification"]["checks"]}
    assert {"boundary", "clearance"} <= kinds
    steps = np.diff(np.asarray(path)[:, :2], axis=0)
    assert body["length"] == pytest.approx(float(np.hypot(steps[:, 0], steps[:, 1]).sum()))
    assert body["min_clearance"] >= value.get("clearance", 0.0) - 1e-9


def test_room_path_is_clear_by_an_independent_check(http: httpx.Client) -> None:
    r = http.post("/v1/paths", json=ROOM)
    assert r.status_code == 200, r.text
    body = r.json()
    line = shapely.LineString(body["path"])
    gap = line.distance(shapely.Point(5.0, 5.0)) - 1.5 - 0.25
    walls = shapely.box(0.0, 0.0, 10.0, 10.0).exterior
    gap = min(gap, line.distance(walls) - 0.25)
    assert gap >= 0.05 - 1e-9
    assert body["min_clearance"] == pytest.approx(gap, abs=1e-9)
    assert body["diagnostics"]["solver"] and body["diagnostics"]["formulation"]


def test_moving_ai_scenario_over_http(http: httpx.Client) -> None:
    require_data()
    rows = read_map("Berlin_0_512.map")  # CRLF rows, sent as they are
    scenario = read_scenarios("Berlin_0_512.map")[-1]
    (sx, sy), (gx, gy) = scenario.start, scenario.goal
    request = {
        "method": "grid",
        "occupancy": {"rows": rows, "resolution": 1.0, "origin": [0.0, 0.0]},
        "start": [sx + 0.5, sy + 0.5],
        "goal": [gx + 0.5, gy + 0.5],
    }
    r = http.post("/v1/paths", json=request)
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["length"] == pytest.approx(scenario.optimal, rel=1e-6)
    assert body["verification"]["ok"] is True


def test_debug_returns_the_cells(http: httpx.Client) -> None:
    r = http.post("/v1/paths", json={**ROOM, "resolution": 0.5, "debug": True})
    assert r.status_code == 200, r.text
    cells = r.json()["debug"]["cells"]
    assert cells["rows"] == 20 and len(cells["blocked"]) == 20


@pytest.mark.parametrize("token", ["NaN", "Infinity", "-Infinity"])
def test_non_finite_numbers_are_422(http: httpx.Client, token: str) -> None:
    text = json.dumps(ROOM).replace("9.0]", f"{token}]")
    body = _problem(_raw(http, text), 422, "validation")
    assert body["errors"][0]["loc"][:2] == ["body", "goal"]


@pytest.mark.parametrize(
    ("patch", "loc_part"),
    [
        ({"start": ["1", 1.0]}, "start"),
        ({"start": [True, 1.0]}, "start"),
        ({"colour": "red"}, "colour"),
        ({"robot": {"shape": "circle", "radius": 0.2, "mass": 3}}, "robot"),
        ({"method": "teleport"}, "method"),
        ({"connectivity": 6}, "connectivity"),
        ({"obstacles": [{"type": "blob", "center": [1, 1]}]}, "obstacles"),
        ({"obstacles": [{"type": "circle", "center": [1, 1], "radius": 1}] * 1001}, "obstacles"),
        ({"robot": {"shape": "circle", "radius": 0.0}}, "robot"),
        ({"clearance": -1.0}, "clearance"),
        ({"bounds": [0.0, 0.0, 10.0]}, "bounds"),
        ({"goal": [9.0, 9.0, 1.0]}, "body"),
    ],
)
def test_malformed_requests_are_422(
    http: httpx.Client, patch: dict[str, Any], loc_part: str
) -> None:
    body = _problem(http.post("/v1/paths", json={**ROOM, **patch}), 422, "validation")
    assert any(loc_part in [str(p) for p in e["loc"]] for e in body["errors"]), body


def test_start_outside_bounds_names_field_value_and_limit(http: httpx.Client) -> None:
    body = _problem(http.post("/v1/paths", json={**ROOM, "start": [12.0, 3.0]}), 422, "validation")
    assert body["errors"][0]["loc"] == ["body", "start"]
    assert "start = [12, 3] lies outside bounds [0, 0, 10, 10]" in body["detail"]


def test_self_intersecting_polygon_names_its_index(http: httpx.Client) -> None:
    bowtie = {"type": "polygon", "vertices": [[3, 3], [4, 4], [4, 3], [3, 4]]}
    obstacles = [{"type": "circle", "center": [8, 2], "radius": 0.5}, bowtie]
    body = _problem(
        http.post("/v1/paths", json={**ROOM, "obstacles": obstacles}), 422, "validation"
    )
    assert body["errors"][0]["loc"] == ["body", "obstacles", 1, "vertices"]
    assert "obstacles[1]" in body["detail"]


def test_start_and_goal_in_collision(http: httpx.Client) -> None:
    body = _problem(
        http.post("/v1/paths", json={**ROOM, "start": [5.0, 3.4]}), 422, "start-in-collision"
    )
    assert body["errors"][0]["loc"] == ["body", "start"] and "obstacles[0]" in body["detail"]
    _problem(http.post("/v1/paths", json={**ROOM, "goal": [9.9, 9.9]}), 422, "goal-in-collision")


def test_no_path(http: httpx.Client) -> None:
    wall = {"type": "box", "center": [5.0, 5.0], "size": [0.5, 10.0], "angle": 0.0}
    body = _problem(http.post("/v1/paths", json={**ROOM, "obstacles": [wall]}), 422, "no-path")
    assert "no path" in body["detail"]


def test_oversize_grid_is_413_naming_the_cap(http: httpx.Client) -> None:
    body = _problem(http.post("/v1/paths", json={**ROOM, "resolution": 0.001}), 413, "too-large")
    assert "max_cells" in body["detail"] and body["limit"] == 4_000_000
    assert body["errors"][0]["loc"] == ["body", "resolution"]


def test_oversize_occupancy_is_413(http: httpx.Client) -> None:
    rows = ["." * 2000] * 2001  # 4,002,000 cells, still under the body limit
    request = {
        "method": "grid",
        "occupancy": {"rows": rows},
        "start": [0.5, 0.5],
        "goal": [1.5, 1.5],
    }
    body = _problem(http.post("/v1/paths", json=request), 413, "too-large")
    assert "max_cells" in body["detail"]


def test_ragged_occupancy_names_the_row(http: httpx.Client) -> None:
    request = {
        "method": "grid",
        "occupancy": {"rows": ["....", "..."]},
        "start": [0.5, 0.5],
        "goal": [1.5, 0.5],
    }
    body = _problem(http.post("/v1/paths", json=request), 422, "validation")
    assert body["errors"][0]["loc"] == ["body", "occupancy", "rows", 1]


def test_occupancy_start_or_goal_on_a_blocked_cell(http: httpx.Client) -> None:
    grid = {"rows": ["..@", "...", "@.."], "resolution": 1.0, "origin": [0.0, 0.0]}
    base = {"method": "grid", "occupancy": grid}
    body = _problem(
        http.post("/v1/paths", json={**base, "start": [2.5, 0.5], "goal": [0.5, 0.5]}),
        422,
        "start-in-collision",
    )
    assert "occupancy cell (row 0, col 2)" in body["detail"]
    _problem(
        http.post("/v1/paths", json={**base, "start": [0.5, 0.5], "goal": [0.5, 2.5]}),
        422,
        "goal-in-collision",
    )


def test_turning_rod_example_turns_to_pass_the_slot(http: httpx.Client) -> None:
    value = PATH_EXAMPLES["grid_turning_rod"]["value"]
    body = http.post("/v1/paths", json=value).json()
    path = np.asarray(body["path"])
    assert path.shape[1] == 3
    # the slot (1.2 m) is narrower than the rod (2 m): where it crosses x = 5 it is near horizontal
    for a, b in itertools.pairwise(path):
        if (a[0] - 5.0) * (b[0] - 5.0) < 0:
            assert abs(np.sin(a[2])) * 2.0 < 1.2 and a[2] == b[2]
    assert np.ptp(path[:, 2]) > 1.0  # it turned


_NUMBER = st.one_of(
    st.floats(-20.0, 20.0), st.integers(-5, 25), st.sampled_from([0.0, 1e-300, 1e300, -0.0])
)


@st.composite
def _requests(draw: st.DrawFn) -> dict[str, Any]:
    method = draw(st.sampled_from(["grid", "quadtree"]))
    obstacle = st.one_of(
        st.fixed_dictionaries(
            {"type": st.just("circle"), "center": st.lists(_NUMBER, min_size=2, max_size=2),
             "radius": _NUMBER}
        ),
        st.fixed_dictionaries(
            {"type": st.just("box"), "center": st.lists(_NUMBER, min_size=2, max_size=2),
             "size": st.lists(_NUMBER, min_size=2, max_size=2), "angle": _NUMBER}
        ),
        st.fixed_dictionaries(
            {"type": st.just("polygon"),
             "vertices": st.lists(st.lists(_NUMBER, min_size=2, max_size=2), max_size=6)}
        ),
    )  # fmt: skip
    tidy_obstacle = st.fixed_dictionaries(
        {"type": st.just("circle"),
         "center": st.lists(st.floats(0.0, 10.0), min_size=2, max_size=2),
         "radius": st.floats(0.1, 2.0)}
    )  # fmt: skip
    robot = st.one_of(
        st.just({"shape": "point"}),
        st.fixed_dictionaries({"shape": st.just("circle"), "radius": st.floats(0.05, 1.0)}),
        st.fixed_dictionaries(
            {"shape": st.sampled_from(["point", "circle", "rod", "rectangle"])},
            optional={"radius": _NUMBER, "width": _NUMBER, "length": _NUMBER},
        ),
    )
    return {
        "method": method,
        "bounds": draw(
            st.one_of(
                st.just([0.0, 0.0, 10.0, 10.0]),
                st.just([0.0, 0.0, 10.0, 10.0]),
                st.lists(_NUMBER, min_size=3, max_size=5),
            )
        ),
        "obstacles": draw(st.lists(st.one_of(tidy_obstacle, obstacle), max_size=4)),
        "robot": draw(robot),
        "start": draw(st.lists(st.floats(0.2, 9.8), min_size=2, max_size=2)),
        "goal": draw(
            st.one_of(
                st.lists(st.floats(0.2, 9.8), min_size=2, max_size=2),
                st.lists(_NUMBER, min_size=2, max_size=3),
            )
        ),
        "resolution": draw(st.one_of(st.none(), st.floats(0.05, 3.0))),
        "clearance": draw(st.floats(0.0, 1.0)),
        "time_budget": 5.0,
    }


@settings(max_examples=40, deadline=None)
@given(_requests())
def test_fuzzed_requests_never_answer_5xx(http: httpx.Client, request: dict[str, Any]) -> None:
    r = http.post("/v1/paths", json=request)
    event(f"HTTP {r.status_code} {r.json().get('type', '')}")
    assert r.status_code in (200, 413, 422), r.text
    if r.status_code == 200:
        assert r.json()["verification"]["ok"] is True
    else:
        assert r.headers["content-type"].startswith("application/problem+json")


def test_a_robot_side_below_a_nanometre_is_refused(http: httpx.Client) -> None:
    # found by the fuzzer: a 1e-300 m rod has coinciding ends, so its distances were
    # undefined (inf) and the certificate could not be sent (a 500)
    request = {
        "method": "grid",
        "bounds": [0.0, 0.0, 10.0, 10.0],
        "robot": {"shape": "rod", "length": 1e-300},
        "start": [1.0, 1.0],
        "goal": [5.0, 3.0],
    }
    problem = http.post("/v1/paths", json=request).json()
    assert problem["status"] == 422 and problem["type"] == "/problems/validation"
    assert "robot.length = 1e-300" in problem["detail"] and "1e-09" in problem["detail"]
    request["robot"] = {"shape": "rod", "length": 1e-9}
    assert http.post("/v1/paths", json=request).status_code == 200


@pytest.mark.parametrize("method", ["grid", "visibility"])
def test_a_passage_exactly_2r_wide_over_http(http: httpx.Client, method: str) -> None:
    """Closed free space: walls exactly 2 r apart admit the disc; 1e-9 m less is no-path."""

    def request(gap: float) -> dict[str, Any]:
        top = 1.0 + gap
        return {
            "method": method,
            "bounds": [-0.25, -0.25, 10.25, 4.25],
            "obstacles": [
                {"type": "box", "center": [5.0, 0.375], "size": [2.0, 1.25], "angle": 0.0},
                {
                    "type": "box",
                    "center": [5.0, (top + 4.25) / 2],
                    "size": [2.0, 4.25 - top],
                    "angle": 0.0,
                },
            ],
            "robot": {"shape": "circle", "radius": 1.0},
            "start": [1.0, 2.0],
            "goal": [9.0, 2.0],
            **({"resolution": 0.5} if method == "grid" else {}),
        }

    r = http.post("/v1/paths", json=request(2.0))
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["verification"]["ok"] is True
    assert body["min_clearance"] == 0.0
    line = shapely.LineString(body["path"])
    walls = [shapely.box(4.0, -0.25, 6.0, 1.0), shapely.box(4.0, 3.0, 6.0, 4.25)]
    assert min(line.distance(w) for w in walls) == 1.0  # independent: exactly r, never less
    _problem(http.post("/v1/paths", json=request(2.0 - 1e-9)), 422, "no-path")


def test_grid_costs_go_round_an_expensive_band(http: httpx.Client) -> None:
    request = PATH_EXAMPLES["grid_costs"]["value"]
    r = http.post("/v1/paths", json=request)
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["verification"]["ok"] is True
    costs = np.asarray(request["costs"])
    free = np.ones(costs.shape, dtype=bool)
    expected = dijkstra_length(free, (0, 0), (0, 9), costs=costs)
    assert body["cost"] == pytest.approx(expected, rel=1e-9)
    # every point of the path (sampled) stays out of the band's interior (x in 4..6, y < 8)
    path = np.asarray(body["path"])
    t = np.linspace(0.0, 1.0, 101)[:, None]
    samples = np.vstack([a + t * (b - a) for a, b in itertools.pairwise(path)])
    inside = (samples[:, 0] > 4.0) & (samples[:, 0] < 6.0) & (samples[:, 1] < 8.0)
    assert not inside.any()
    plain = http.post("/v1/paths", json={k: v for k, v in request.items() if k != "costs"})
    assert plain.json()["cost"] is None and plain.json()["length"] == pytest.approx(9.0)
    assert body["length"] > 9.0


@pytest.mark.parametrize(
    ("patch", "text"),
    [
        ({"method": "visibility"}, "not read by method 'visibility'"),
        ({"costs": [[1.0] * 10] * 9}, "10 rows of 10"),
        ({"costs": [[1.0] * 10] * 9 + [[1.0] * 9]}, "10 rows of 10"),
        ({"costs": [[0.5] * 10] * 10}, "greater than or equal to 1"),
        ({"resolution": 0.5}, "own resolution"),
    ],
)
def test_grid_costs_refusals_name_the_field(
    http: httpx.Client, patch: dict[str, Any], text: str
) -> None:
    request = {**PATH_EXAMPLES["grid_costs"]["value"], **patch}
    body = _problem(http.post("/v1/paths", json=request), 422, "validation")
    assert "costs" in body["errors"][0]["loc"], body
    assert text in json.dumps(body), body


def test_grid_costs_refusals_for_non_finite_and_without_occupancy(http: httpx.Client) -> None:
    request = PATH_EXAMPLES["grid_costs"]["value"]
    text = json.dumps(request).replace("10.0", "NaN", 1)
    assert "NaN" in text
    body = _problem(_raw(http, text), 422, "validation")
    assert body["errors"][0]["loc"][:2] == ["body", "costs"]
    bare = {**ROOM, "costs": [[1.0]]}
    body = _problem(http.post("/v1/paths", json=bare), 422, "validation")
    assert body["errors"][0]["loc"] == ["body", "costs"] and "occupancy" in body["detail"]


def test_grid_costs_on_plans(http: httpx.Client) -> None:
    limits = {"velocity": [1.0, 1.0], "acceleration": [1.0, 1.0]}
    request = {**PATH_EXAMPLES["grid_costs"]["value"], "limits": limits}
    path = http.post("/v1/paths", json=PATH_EXAMPLES["grid_costs"]["value"]).json()["path"]
    r = http.post("/v1/plans", json=request)
    assert r.status_code == 200, r.text
    assert np.allclose(r.json()["path"], path)
