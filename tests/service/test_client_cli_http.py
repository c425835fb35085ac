"""service.client (sync and async) and the ``waypath`` CLI against a live server."""

from __future__ import annotations

import asyncio
import json
from pathlib import Path

import httpx
import numpy as np
import pytest
from typer.testing import CliRunner

from schemas.arm import ArmPlanResponse, RobotsResponse, SceneCheckResponse
from schemas.examples.arm import ARM_PLAN_EXAMPLES, SCENE_CHECK_EXAMPLES
from schemas.examples.navigation import (
    NAVIGATION_EXAMPLES,
    OBSERVATION_EXAMPLES,
    SIMULATE_EXAMPLES,
)
from schemas.examples.plans import PLAN_EXAMPLES
from schemas.examples.poses import FK_EXAMPLES
from schemas.examples.programs import RECORDING_EXAMPLES
from schemas.examples.retarget import (
    RETARGET_EXAMPLES,
    RETARGET_ME,
    TRACK_ME,
    TRACK_OBSERVATION_EXAMPLES,
)
from schemas.navigation import NavigationResponse, NavigationSession, SimulationResponse
from schemas.plans import PlanResponse
from schemas.poses import RobotPosesResponse
from schemas.programs import RecordingResponse
from schemas.retarget import RetargetResponse, TrackRetargetResponse
from schemas.trajectories import TrajectoryResponse
from service.cli import app, endpoint_for
from service.client import AsyncClient, Client, WaypathProblem, to_ppoly
from solvers.trajectory import PiecewisePolynomial
from tests._server import ROOT

pytestmark = pytest.mark.http

REQUEST = {
    "method": "quintic",
    "waypoints": [[0.0, 1.0], [1.0, -1.0], [2.0, 0.5]],
    "times": [0.5, 1.5, 3.0],
    "limits": {"velocity": [5.0, 5.0]},
}
MOVINGAI = next(
    (
        p / "shared/data/movingai"
        for p in (ROOT.parent, ROOT.parent.parent)
        if (p / "shared").is_dir()
    ),
    ROOT.parent / "shared/data/movingai",
)


def test_sync_client_plans_stores_tables_streams_and_draws(live_server: str) -> None:
    with Client(live_server) as client:
        assert client.livez().status == "ok"
        answer = client.trajectory(REQUEST, store=True)
        assert isinstance(answer, TrajectoryResponse) and answer.verification.ok
        assert answer.id is not None
        assert client.stored(answer.id).coefficients == answer.coefficients
        table = client.table(answer.id, 10.0)
        events = list(client.stream(answer.id, 10.0, realtime=False))
        assert [e.t for e in events] == table.t
        assert [e.position for e in events] == table.position
        assert client.table_csv(answer.id, 10.0).startswith("t,q0,q1,")
        ros = client.joint_trajectory(answer.id, 10.0)
        assert len(ros.points) == len(table.t)
        assert client.stored_plot(answer.id, "png").startswith(b"\x89PNG")
        assert client.plot(answer).startswith(b"<?xml")
        assert answer.id in {t.id for t in client.stored_list(limit=200).trajectories}
        program = client.create_program({"name": "cli", "dof": 2})
        client.add_point(program.id, {"positions": [0.0, 0.0]})
        client.add_point(program.id, {"positions": [1.0, 0.5]})
        assert client.replay(program.id, {"method": "cubic", "speed": 1.0}).verification.ok
        client.delete_program(program.id)


def test_problems_carry_type_detail_errors_and_extensions(live_server: str) -> None:
    bad = dict(REQUEST, method="lspb", blend_acceleration=[0.01, 0.01], limits=None)
    with Client(live_server) as client:
        with pytest.raises(WaypathProblem) as caught:
            client.trajectory(dict(REQUEST, times=[0.0, 2.0, 1.0]))
        assert caught.value.status == 422 and caught.value.type == "/problems/validation"
        assert caught.value.errors and "times" in json.dumps(caught.value.errors)
        with pytest.raises(WaypathProblem) as infeasible:
            client.trajectory({k: v for k, v in bad.items() if v is not None})
        assert infeasible.value.type == "/problems/infeasible"
        assert infeasible.value.extensions, "the smallest acceptable acceleration is named"
        with pytest.raises(WaypathProblem) as missing:
            client.stored("no-such-id")
        assert missing.value.status == 404


def test_to_ppoly_agrees_with_the_service_polynomial(live_server: str) -> None:
    with Client(live_server) as client:
        answer = client.trajectory(REQUEST)
    ppoly = to_ppoly(answer)
    ours = PiecewisePolynomial(np.array(answer.breakpoints), np.array(answer.coefficients))
    times = np.linspace(0.5, 3.0, 41)
    np.testing.assert_allclose(ppoly(times), ours.evaluate(times), atol=1e-12)
    np.testing.assert_allclose(ppoly.derivative(2)(times), ours.evaluate(times, 2), atol=1e-9)


def test_async_client(live_server: str) -> None:
    async def run() -> tuple[PlanResponse, int]:
        async with AsyncClient(live_server) as client:
            plan = await client.plan(
                PLAN_EXAMPLES["triangulation_no_smoothing"]["value"], store=True
            )
            assert plan.trajectory.id is not None
            count = 0
            async for _event in client.stream(plan.trajectory.id, 2.0, realtime=False):
                count += 1
            with pytest.raises(WaypathProblem):
                await client.path({"method": "grid"})
            return plan, count

    plan, count = asyncio.run(run())
    assert plan.verification.ok and count >= 2


def test_client_arm_plans_scene_checks_and_robots(live_server: str) -> None:
    with Client(live_server) as client:
        robots = client.robots()
        assert isinstance(robots, RobotsResponse)
        panda = next(r for r in robots.robots if r.name == "panda")
        arm = client.arm_plan(ARM_PLAN_EXAMPLES["panda_over_a_table"]["value"], store=True)
        assert isinstance(arm, ArmPlanResponse) and arm.verification.ok
        assert arm.min_clearance is not None and arm.min_clearance >= 0.02
        assert arm.id is not None and len(arm.goal_joints) == panda.dof
        assert client.stored(arm.id).coefficients == arm.coefficients
        check = client.scene_check(SCENE_CHECK_EXAMPLES["ur5e_trajectory"]["value"])
        assert isinstance(check, SceneCheckResponse) and check.trajectory is not None
        configurations = SCENE_CHECK_EXAMPLES["panda_configurations"]["value"]
        reports = client.scene_check(configurations).configurations
        assert reports is not None and [r.index for r in reports] == [0, 1]
        with pytest.raises(WaypathProblem) as wrong_dof:
            client.scene_check(dict(configurations, configurations=[[0.0, 0.0]]))
        assert wrong_dof.value.status == 422 and wrong_dof.value.detail
        poses = client.robot_poses(FK_EXAMPLES["panda_trajectory_samples"]["value"])
        assert isinstance(poses, RobotPosesResponse) and len(poses.poses) == 5
        assert len(poses.shapes) == 59 and len(poses.frames[0]) == panda.dof + 1


def test_client_navigation_sessions_and_simulation(live_server: str) -> None:
    with Client(live_server) as client:
        opened = client.navigation(NAVIGATION_EXAMPLES["all_unknown"]["value"])
        assert isinstance(opened, NavigationResponse) and opened.verification.ok
        seen = OBSERVATION_EXAMPLES["wall_seen_after_a_step"]["value"]
        repaired = client.navigation_observations(opened.id, seen)
        assert isinstance(repaired, NavigationResponse) and repaired.position == [0.75, 0.75]
        assert all(cell not in repaired.path for cell in seen["blocked"])
        session = client.navigation_session(opened.id)
        assert isinstance(session, NavigationSession) and session.observations == 1
        assert session.path == repaired.path
        client.delete_navigation(opened.id)
        with pytest.raises(WaypathProblem) as gone:
            client.navigation_session(opened.id)
        assert gone.value.status == 404 and gone.value.type.startswith("/problems/")
        run = client.simulate_navigation(SIMULATE_EXAMPLES["dstar_lite_rays"]["value"])
        assert isinstance(run, SimulationResponse) and run.status == "reached"
        assert run.length >= run.optimal_length > 0.0


def test_client_retargets_observes_deletes_and_records(live_server: str) -> None:
    with Client(live_server) as client:
        first = client.trajectory(RETARGET_ME, store=True)
        assert first.id is not None
        example = RETARGET_EXAMPLES["new_goal_at_rest"]["value"]
        moved = client.retarget(first.id, example)
        assert isinstance(moved, RetargetResponse) and moved.verification.ok
        assert moved.retargeted_from.id == first.id and moved.id not in (None, first.id)
        np.testing.assert_allclose(to_ppoly(moved)(moved.breakpoints[-1]), [-1.0, 1.0], atol=1e-6)
        assert moved.id is not None
        client.delete_trajectory(moved.id)
        with pytest.raises(WaypathProblem) as deleted:
            client.stored(moved.id)
        assert deleted.value.status == 404
        tracked = client.track(TRACK_ME, store=True)
        assert tracked.id is not None
        observation = TRACK_OBSERVATION_EXAMPLES["part_faster_and_shifted"]["value"]
        again = client.track_observation(tracked.id, observation)
        assert isinstance(again, TrackRetargetResponse) and again.verification.ok
        assert again.retargeted_from.id == tracked.id
        program = client.create_program({"name": "taught", "dof": 2})
        demonstration = RECORDING_EXAMPLES["two_joint_demonstration"]["value"]
        recorded = client.record_program(program.id, demonstration)
        assert isinstance(recorded, RecordingResponse) and recorded.id is not None
        assert recorded.readings == len(demonstration["times"])
        assert max(recorded.max_deviation) <= demonstration["tolerance"]
        assert client.stored(recorded.id).breakpoints == recorded.breakpoints
        client.delete_program(program.id)


def test_cli_plan_check_and_files(live_server: str, tmp_path: Path) -> None:
    request = tmp_path / "request.json"
    request.write_text(json.dumps(REQUEST))
    answer, csv, svg = tmp_path / "answer.json", tmp_path / "t.csv", tmp_path / "t.svg"
    runner = CliRunner()
    files = ["--out", str(answer), "--csv", str(csv), "--svg", str(svg)]
    result = runner.invoke(app, ["plan", str(request), "--url", live_server, *files])
    assert result.exit_code == 0, result.output
    assert csv.read_text().startswith("t,q0") and svg.read_text().startswith("<?xml")
    assert runner.invoke(app, ["check", str(answer)]).exit_code == 0
    broken = json.loads(answer.read_text())
    broken["coefficients"][0][0][0] += 1e-3
    answer.write_text(json.dumps(broken))
    failed = runner.invoke(app, ["check", str(answer)])
    assert failed.exit_code == 1 and "FAIL" in failed.output


def test_cli_problems_and_unreachable_exit_codes(live_server: str, tmp_path: Path) -> None:
    request = tmp_path / "request.json"
    request.write_text(json.dumps(dict(REQUEST, times=[0.0, 0.0, 1.0])))
    runner = CliRunner()
    result = runner.invoke(app, ["plan", str(request), "--url", live_server])
    assert result.exit_code == 3 and "/problems/validation" in result.output
    down = runner.invoke(app, ["plan", str(request), "--url", "http://127.0.0.1:9"])
    assert down.exit_code == 4
    assert runner.invoke(app, ["check", str(tmp_path / "nope.json")]).exit_code == 2


def test_endpoint_guess() -> None:
    assert endpoint_for(REQUEST) == "/v1/trajectories"
    assert endpoint_for({"bounds": [0, 0, 1, 1], "start": [0, 0]}) == "/v1/paths"
    assert endpoint_for({"bounds": [0, 0, 1, 1], "limits": {}}) == "/v1/plans"
    assert endpoint_for({"robot": {"preset": "planar_2r"}, "goal": {}}).endswith("cartesian")


@pytest.mark.skipif(not MOVINGAI.exists(), reason="shared/data/movingai is not beside the repo")
def test_cli_scenarios_agree_with_moving_ai(live_server: str) -> None:
    files = [str(MOVINGAI / "8room_000.map"), str(MOVINGAI / "8room_000.map.scen")]
    options = ["--url", live_server, "--limit", "6", "--every", "300"]
    result = CliRunner().invoke(app, ["scenarios", *files, *options])
    assert result.exit_code == 0, result.output
    assert "6/6 agree" in result.output and "median" in result.output


def test_api_key_is_sent_as_a_bearer_token() -> None:
    seen: list[str | None] = []

    def answer(request: httpx.Request) -> httpx.Response:
        seen.append(request.headers.get("authorization"))
        return httpx.Response(200, json={"robots": []})

    with Client("http://waypath.test", api_key="k-123", transport=httpx.MockTransport(answer)) as c:
        assert c.robots().robots == []
    with Client("http://waypath.test", transport=httpx.MockTransport(answer)) as c:
        c.robots()
    assert seen == ["Bearer k-123", None]
