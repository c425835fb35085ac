"""Pictures (plot.svg/.png, POST /v1/plots), ROS JointTrajectory tables, lists, plan storage."""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET
from typing import Any

import httpx
import numpy as np
import pytest
from matplotlib import image as mpimg

from schemas.examples.paths import PATH_EXAMPLES
from schemas.examples.plans import PLAN_EXAMPLES
from schemas.plots import PLOT_EXAMPLES

pytestmark = pytest.mark.http

SVG = "{http://www.w3.org/2000/svg}"
TRAJECTORY = {
    "method": "cubic",
    "waypoints": [[0.0, 0.0, 0.0], [1.0, -0.5, 0.2], [0.5, 0.5, 0.0]],
    "times": [0.0, 1.0, 2.5],
    "limits": {"velocity": [3.0, 3.0, 3.0], "acceleration": [20.0, 20.0, 20.0]},
}


def _groups(svg: bytes, prefix: str) -> list[ET.Element]:
    root = ET.fromstring(svg)
    return [g for g in root.iter(f"{SVG}g") if g.get("id", "").startswith(prefix)]


def _stored(http: httpx.Client, body: dict[str, Any] = TRAJECTORY) -> dict[str, Any]:
    r = http.post("/v1/trajectories", params={"store": "true"}, json=body)
    assert r.status_code == 200, r.text
    answer: dict[str, Any] = r.json()
    return answer


def test_stored_trajectory_svg_has_four_axes_and_a_line_per_joint(http: httpx.Client) -> None:
    answer = _stored(http)
    r = http.get(f"/v1/trajectories/{answer['id']}/plot.svg")
    assert r.status_code == 200 and r.headers["content-type"] == "image/svg+xml"
    axes = _groups(r.content, "axes_")
    assert len(axes) == 4
    for ax in axes:
        lines = [g for g in ax.iter(f"{SVG}g") if g.get("id", "").startswith("line2d_")]
        # per axes: 3 curves, 3 breakpoint lines, plus tick marks; at least curves + breakpoints
        assert len(lines) >= 3 + len(answer["breakpoints"])
    text = r.text
    assert "velocity" in text and "jerk" in text and "certificate ok: True" in text
    assert "/ 3" in text  # the velocity limit checks annotated at their worst points


def test_stored_trajectory_png_decodes(http: httpx.Client) -> None:
    answer = _stored(http)
    r = http.get(f"/v1/trajectories/{answer['id']}/plot.png")
    assert r.status_code == 200 and r.headers["content-type"] == "image/png"
    pixels = mpimg.imread(io.BytesIO(r.content), format="png")
    assert pixels.shape[0] > 300 and pixels.shape[1] > 300
    assert float(np.std(pixels)) > 0.01  # not a blank image


def test_plot_of_unknown_id_is_a_404_problem(http: httpx.Client) -> None:
    r = http.get("/v1/trajectories/nope/plot.svg")
    assert r.status_code == 404
    assert r.headers["content-type"].startswith("application/problem+json")


def test_post_plot_of_a_path_answer_draws_its_world(http: httpx.Client) -> None:
    request = dict(PATH_EXAMPLES["grid_occupancy"]["value"], debug=True)
    answer = http.post("/v1/paths", json=request).json()
    r = http.post("/v1/plots", json=dict(answer, request=request))
    assert r.status_code == 200, r.text
    assert len(_groups(r.content, "axes_")) == 1
    assert b"<image" in r.content, "the occupancy grid is drawn"
    r = http.post("/v1/plots", params={"format": "png"}, json=answer)
    assert r.status_code == 200
    mpimg.imread(io.BytesIO(r.content), format="png")


def test_post_plot_of_a_plan_as_path_and_as_trajectory(http: httpx.Client) -> None:
    request = PLAN_EXAMPLES["triangulation_no_smoothing"]["value"]
    answer = http.post("/v1/plans", json=request).json()
    path = http.post("/v1/plots", json=dict(answer, request=request))
    assert path.status_code == 200 and "smoothed" in path.text
    timed = http.post("/v1/plots", params={"view": "trajectory"}, json=answer)
    assert timed.status_code == 200 and len(_groups(timed.content, "axes_")) == 4


def test_post_plot_of_a_planar_arm(http: httpx.Client) -> None:
    request = {
        "robot": {"preset": "planar_2r"},
        "start": [0.3, 0.6],
        "goal": {"position": [0.8, 0.9]},
        "segments": 4,
    }
    answer = http.post("/v1/trajectories/cartesian", json=request)
    assert answer.status_code == 200, answer.text
    r = http.post("/v1/plots", json=dict(answer.json(), request=request))
    assert r.status_code == 200, r.text
    assert "planar" in r.text and "hand" in r.text


@pytest.mark.parametrize(
    "body",
    [{"method": "cubic"}, {"path": [[0, 0]], "request": {"robot": 3}}, {"coefficients": "x"}],
)
def test_post_plot_of_a_non_answer_is_a_422_problem(http: httpx.Client, body: Any) -> None:
    r = http.post("/v1/plots", json=body)
    assert r.status_code == 422, r.text
    assert r.headers["content-type"].startswith("application/problem+json")


def test_plot_examples_draw(http: httpx.Client) -> None:
    for name, example in PLOT_EXAMPLES.items():
        r = http.post("/v1/plots", json=example["value"])
        assert r.status_code == 200, (name, r.text)
        ET.fromstring(r.content)


def test_joint_trajectory_table_is_ros_shaped(http: httpx.Client) -> None:
    answer = _stored(http)
    r = http.get(
        f"/v1/trajectories/{answer['id']}/table",
        params={"rate": 4, "format": "joint_trajectory"},
    )
    assert r.status_code == 200, r.text
    msg = r.json()
    assert msg["joint_names"] == ["joint_0", "joint_1", "joint_2"]
    table = http.get(f"/v1/trajectories/{answer['id']}/table", params={"rate": 4}).json()
    assert len(msg["points"]) == len(table["t"])
    for k, point in enumerate(msg["points"]):
        stamp = point["time_from_start"]
        assert 0 <= stamp["nanosec"] < 1_000_000_000
        seconds = stamp["sec"] + stamp["nanosec"] * 1e-9
        assert seconds == pytest.approx(table["t"][k] - answer["breakpoints"][0], abs=1e-9)
        assert point["positions"] == table["position"][k]
        assert point["velocities"] == table["velocity"][k]
        assert point["accelerations"] == table["acceleration"][k]
    assert msg["points"][-1]["time_from_start"] == {"sec": 2, "nanosec": 500_000_000}


def test_joint_trajectory_time_from_start_is_from_the_first_breakpoint(
    http: httpx.Client,
) -> None:
    shifted = dict(TRAJECTORY, times=[10.25, 11.25, 12.75])
    answer = _stored(http, shifted)
    msg = http.get(
        f"/v1/trajectories/{answer['id']}/table",
        params={"rate": 2, "format": "joint_trajectory"},
    ).json()
    assert msg["points"][0]["time_from_start"] == {"sec": 0, "nanosec": 0}
    assert msg["points"][1]["time_from_start"] == {"sec": 0, "nanosec": 500_000_000}
    assert msg["points"][-1]["time_from_start"] == {"sec": 2, "nanosec": 500_000_000}


def test_csv_table_operation_and_list(http: httpx.Client) -> None:
    answer = _stored(http)
    csv = http.get(f"/v1/trajectories/{answer['id']}/table.csv", params={"rate": 10})
    same = http.get(f"/v1/trajectories/{answer['id']}/table", params={"rate": 10, "format": "csv"})
    assert csv.status_code == 200 and csv.headers["content-type"].startswith("text/csv")
    assert csv.text == same.text
    listed = http.get("/v1/trajectories", params={"limit": 200}).json()
    assert answer["id"] in {t["id"] for t in listed["trajectories"]}
    assert listed["total"] >= 1
    first = listed["trajectories"][0]
    assert set(first) == {"id", "method", "dof", "duration", "created_at"}


def test_plans_store_their_trajectory(http: httpx.Client) -> None:
    request = PLAN_EXAMPLES["triangulation_no_smoothing"]["value"]
    answer = http.post("/v1/plans", params={"store": "true"}, json=request)
    assert answer.status_code == 200, answer.text
    trajectory = answer.json()["trajectory"]
    assert trajectory["id"] and answer.json()["id"] == trajectory["id"]
    again = http.get(f"/v1/trajectories/{trajectory['id']}").json()
    assert again["coefficients"] == trajectory["coefficients"]
    plain = http.post("/v1/plans", json=request).json()
    assert plain["trajectory"]["id"] is None and plain["id"] is None
