"""The endpoints of waypath as plain call descriptions, shared by the sync and async clients.

Each builder returns a :class:`Call`: the HTTP method, the path, the query, the
JSON body and how to read a successful answer. :mod:`service.client` sends them.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar
from urllib.parse import quote

import httpx
import numpy as np
from pydantic import BaseModel
from scipy.interpolate import PPoly

from schemas.arm import ArmPlanResponse, RobotsResponse, SceneCheckResponse
from schemas.cartesian import CartesianResponse, TrackResponse
from schemas.navigation import NavigationResponse, NavigationSession, SimulationResponse
from schemas.paths import PathResponse
from schemas.plans import PlanResponse
from schemas.plots import TrajectoryList
from schemas.poses import RobotPosesResponse
from schemas.programs import Program, ProgramList, ProgramPoint, RecordingResponse
from schemas.retarget import RetargetResponse, TrackRetargetResponse
from schemas.service import Health, SolverList
from schemas.setpoints import JointTrajectory, SetpointEvent, SetpointTable
from schemas.trajectories import TrajectoryBody, TrajectoryResponse

__all__ = ["Body", "Call", "WaypathProblem", "calls", "problem_of", "to_ppoly"]

T = TypeVar("T")
M = TypeVar("M", bound=BaseModel)
#: A request body: a schemas model or the same as a JSON-ready dict.
Body = BaseModel | Mapping[str, Any]


class WaypathProblem(Exception):
    """An RFC 9457 problem answer: ``type``, ``title``, ``status``, ``detail``, ``errors``.

    ``extensions`` holds the other members (e.g. ``minimum_acceleration``); each
    is also readable as an attribute.
    """

    def __init__(self, status: int, document: Mapping[str, Any]) -> None:
        self.status = int(document.get("status", status))
        self.type = str(document.get("type", "about:blank"))
        self.title = str(document.get("title", ""))
        self.detail = str(document.get("detail", ""))
        self.errors: list[dict[str, Any]] = list(document.get("errors", []))
        known = {"type", "title", "status", "detail", "errors"}
        self.extensions = {k: v for k, v in document.items() if k not in known}
        super().__init__(f"{self.status} {self.type}: {self.detail or self.title}")

    def __getattr__(self, name: str) -> Any:
        try:
            return self.__dict__["extensions"][name]
        except KeyError:
            raise AttributeError(name) from None


def problem_of(response: httpx.Response) -> WaypathProblem:
    """The problem carried by an error answer (a plain one if the body is not a problem)."""
    try:
        document = response.json()
    except ValueError:
        document = {}
    if not isinstance(document, dict):
        document = {}
    document.setdefault("detail", response.text[:500])
    return WaypathProblem(response.status_code, document)


@dataclass(frozen=True)
class Call(Generic[T]):
    """One HTTP exchange: what to send and how to read the answer."""

    method: str
    path: str
    parse: Callable[[httpx.Response], T]
    params: dict[str, Any] = field(default_factory=dict)
    json: Any = None


def _body(body: Body) -> Any:
    if isinstance(body, BaseModel):
        return body.model_dump(mode="json", exclude_none=True)
    return dict(body)


def _model(model: type[M]) -> Callable[[httpx.Response], M]:
    return lambda response: model.model_validate(response.json())


def _nothing(response: httpx.Response) -> None:
    return None


def _bytes(response: httpx.Response) -> bytes:
    return response.content


def _text(response: httpx.Response) -> str:
    return response.text


def _json(response: httpx.Response) -> dict[str, Any]:
    value: dict[str, Any] = response.json()
    return value


def _id(value: str) -> str:
    return quote(value, safe="")


def _store(store: bool) -> dict[str, Any]:
    return {"store": "true"} if store else {}


class calls:  # noqa: N801 - a namespace of builders, one per endpoint
    """Builders of every endpoint's :class:`Call`."""

    @staticmethod
    def get(path: str, model: type[M]) -> Call[M]:
        """A GET answered by ``model`` (``/livez``, ``/v1/solvers``, ``/v1/robots``, ...)."""
        return Call("GET", path, _model(model))

    @staticmethod
    def livez() -> Call[Health]:
        """``GET /livez``."""
        return calls.get("/livez", Health)

    @staticmethod
    def readyz() -> Call[Health]:
        """``GET /readyz``."""
        return calls.get("/readyz", Health)

    @staticmethod
    def solvers() -> Call[SolverList]:
        """``GET /v1/solvers``."""
        return calls.get("/v1/solvers", SolverList)

    @staticmethod
    def openapi() -> Call[dict[str, Any]]:
        """``GET /openapi.json``."""
        return Call("GET", "/openapi.json", _json)

    @staticmethod
    def metrics() -> Call[str]:
        """``GET /metrics`` (Prometheus text)."""
        return Call("GET", "/metrics", _text)

    @staticmethod
    def post(path: str, body: Body, model: type[M], store: bool = False) -> Call[M]:
        """A POST of ``body`` answered by ``model``."""
        return Call("POST", path, _model(model), _store(store), _body(body))

    @staticmethod
    def trajectory(body: Body, store: bool = False) -> Call[TrajectoryResponse]:
        """``POST /v1/trajectories``."""
        return calls.post("/v1/trajectories", body, TrajectoryResponse, store)

    @staticmethod
    def cartesian(body: Body, store: bool = False) -> Call[CartesianResponse]:
        """``POST /v1/trajectories/cartesian``."""
        return calls.post("/v1/trajectories/cartesian", body, CartesianResponse, store)

    @staticmethod
    def track(body: Body, store: bool = False) -> Call[TrackResponse]:
        """``POST /v1/trajectories/track``."""
        return calls.post("/v1/trajectories/track", body, TrackResponse, store)

    @staticmethod
    def path(body: Body) -> Call[PathResponse]:
        """``POST /v1/paths``."""
        return calls.post("/v1/paths", body, PathResponse)

    @staticmethod
    def plan(body: Body, store: bool = False) -> Call[PlanResponse]:
        """``POST /v1/plans``."""
        return calls.post("/v1/plans", body, PlanResponse, store)

    @staticmethod
    def arm_plan(body: Body, store: bool = False) -> Call[ArmPlanResponse]:
        """``POST /v1/plans/arm``."""
        return calls.post("/v1/plans/arm", body, ArmPlanResponse, store)

    @staticmethod
    def scene_check(body: Body) -> Call[SceneCheckResponse]:
        """``POST /v1/scenes/check``."""
        return calls.post("/v1/scenes/check", body, SceneCheckResponse)

    @staticmethod
    def robots() -> Call[RobotsResponse]:
        """``GET /v1/robots``."""
        return calls.get("/v1/robots", RobotsResponse)

    @staticmethod
    def robot_poses(body: Body) -> Call[RobotPosesResponse]:
        """``POST /v1/robots/fk``: joint-frame origins and collision-shape poses."""
        return calls.post("/v1/robots/fk", body, RobotPosesResponse)

    @staticmethod
    def navigation(body: Body) -> Call[NavigationResponse]:
        """``POST /v1/navigation``: open a session (its ``id`` is in the answer)."""
        return calls.post("/v1/navigation", body, NavigationResponse)

    @staticmethod
    def navigation_observations(session_id: str, body: Body) -> Call[NavigationResponse]:
        """``POST /v1/navigation/{id}/observations``."""
        path = f"/v1/navigation/{_id(session_id)}/observations"
        return calls.post(path, body, NavigationResponse)

    @staticmethod
    def navigation_session(session_id: str) -> Call[NavigationSession]:
        """``GET /v1/navigation/{id}``."""
        return calls.get(f"/v1/navigation/{_id(session_id)}", NavigationSession)

    @staticmethod
    def delete_navigation(session_id: str) -> Call[None]:
        """``DELETE /v1/navigation/{id}``."""
        return Call("DELETE", f"/v1/navigation/{_id(session_id)}", _nothing)

    @staticmethod
    def simulate_navigation(body: Body) -> Call[SimulationResponse]:
        """``POST /v1/navigation/simulate``."""
        return calls.post("/v1/navigation/simulate", body, SimulationResponse)

    @staticmethod
    def retarget(trajectory_id: str, body: Body) -> Call[RetargetResponse]:
        """``POST /v1/trajectories/{id}/retarget`` (the answer is stored, its own ``id``)."""
        path = f"/v1/trajectories/{_id(trajectory_id)}/retarget"
        return calls.post(path, body, RetargetResponse)

    @staticmethod
    def track_observation(trajectory_id: str, body: Body) -> Call[TrackRetargetResponse]:
        """``POST /v1/trajectories/track/{id}/observation`` (stored, its own ``id``)."""
        path = f"/v1/trajectories/track/{_id(trajectory_id)}/observation"
        return calls.post(path, body, TrackRetargetResponse)

    @staticmethod
    def delete_trajectory(trajectory_id: str) -> Call[None]:
        """``DELETE /v1/trajectories/{id}``."""
        return Call("DELETE", f"/v1/trajectories/{_id(trajectory_id)}", _nothing)

    @staticmethod
    def stored(trajectory_id: str) -> Call[TrajectoryBody]:
        """``GET /v1/trajectories/{id}``."""
        return Call("GET", f"/v1/trajectories/{_id(trajectory_id)}", _model(TrajectoryBody))

    @staticmethod
    def stored_list(limit: int = 50, offset: int = 0) -> Call[TrajectoryList]:
        """``GET /v1/trajectories``."""
        params = {"limit": limit, "offset": offset}
        return Call("GET", "/v1/trajectories", _model(TrajectoryList), params)

    @staticmethod
    def table(trajectory_id: str, rate: float) -> Call[SetpointTable]:
        """``GET /v1/trajectories/{id}/table?format=json``."""
        path = f"/v1/trajectories/{_id(trajectory_id)}/table"
        return Call("GET", path, _model(SetpointTable), {"rate": rate})

    @staticmethod
    def table_csv(trajectory_id: str, rate: float) -> Call[str]:
        """``GET /v1/trajectories/{id}/table.csv``."""
        path = f"/v1/trajectories/{_id(trajectory_id)}/table.csv"
        return Call("GET", path, _text, {"rate": rate})

    @staticmethod
    def joint_trajectory(trajectory_id: str, rate: float) -> Call[JointTrajectory]:
        """``GET /v1/trajectories/{id}/table?format=joint_trajectory`` (ROS 2)."""
        path = f"/v1/trajectories/{_id(trajectory_id)}/table"
        params = {"rate": rate, "format": "joint_trajectory"}
        return Call("GET", path, _model(JointTrajectory), params)

    @staticmethod
    def stored_plot(trajectory_id: str, image_format: str = "svg") -> Call[bytes]:
        """``GET /v1/trajectories/{id}/plot.svg`` (or ``.png``)."""
        return Call("GET", f"/v1/trajectories/{_id(trajectory_id)}/plot.{image_format}", _bytes)

    @staticmethod
    def plot(
        answer: Body, image_format: str = "svg", view: str = "auto", request: Body | None = None
    ) -> Call[bytes]:
        """``POST /v1/plots``: a picture of any answer (``request`` draws its world)."""
        body = _body(answer)
        if request is not None:
            body["request"] = _body(request)
        return Call("POST", "/v1/plots", _bytes, {"format": image_format, "view": view}, body)

    @staticmethod
    def create_program(body: Body) -> Call[Program]:
        """``POST /v1/programs``."""
        return Call("POST", "/v1/programs", _model(Program), json=_body(body))

    @staticmethod
    def programs(limit: int = 100, offset: int = 0) -> Call[ProgramList]:
        """``GET /v1/programs``."""
        return Call("GET", "/v1/programs", _model(ProgramList), {"limit": limit, "offset": offset})

    @staticmethod
    def program(program_id: str) -> Call[Program]:
        """``GET /v1/programs/{id}``."""
        return Call("GET", f"/v1/programs/{_id(program_id)}", _model(Program))

    @staticmethod
    def delete_program(program_id: str) -> Call[None]:
        """``DELETE /v1/programs/{id}``."""
        return Call("DELETE", f"/v1/programs/{_id(program_id)}", _nothing)

    @staticmethod
    def add_point(program_id: str, body: Body) -> Call[ProgramPoint]:
        """``POST /v1/programs/{id}/points``."""
        path = f"/v1/programs/{_id(program_id)}/points"
        return Call("POST", path, _model(ProgramPoint), json=_body(body))

    @staticmethod
    def replay(program_id: str, body: Body, store: bool = False) -> Call[TrajectoryResponse]:
        """``POST /v1/programs/{id}/replay``."""
        return calls.post(f"/v1/programs/{_id(program_id)}/replay", body, TrajectoryResponse, store)

    @staticmethod
    def record_program(program_id: str, body: Body) -> Call[RecordingResponse]:
        """``POST /v1/programs/{id}/recording`` (the motion is stored, its own ``id``)."""
        path = f"/v1/programs/{_id(program_id)}/recording"
        return calls.post(path, body, RecordingResponse)

    @staticmethod
    def stream(trajectory_id: str, rate: float, realtime: bool = True) -> Call[None]:
        """``GET /v1/trajectories/{id}/stream`` (sent by the clients' ``stream``)."""
        params = {"rate": rate, "realtime": str(realtime).lower()}
        return Call("GET", f"/v1/trajectories/{_id(trajectory_id)}/stream", _nothing, params)


def setpoint_of(event_data: str) -> SetpointEvent:
    """One ``data:`` line of the stream as a :class:`SetpointEvent`."""
    return SetpointEvent.model_validate(json.loads(event_data))


def to_ppoly(answer: TrajectoryBody | Mapping[str, Any]) -> PPoly:
    """The answer's motion as ``scipy.interpolate.PPoly`` (``ppoly(t)`` has shape ``(dof,)``).

    ``coefficients[m][j][k]`` (local time, ascending powers) become PPoly's
    ``c[K-1-k, m, j]`` (descending powers), on the same breakpoints.
    """
    body = answer.model_dump() if isinstance(answer, BaseModel) else answer
    coefficients = np.asarray(body["coefficients"], dtype=float)  # (M, dof, K)
    return PPoly(
        np.ascontiguousarray(coefficients[:, :, ::-1].transpose(2, 0, 1)), body["breakpoints"]
    )
