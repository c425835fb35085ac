"""Pictures of answers: ``GET /v1/trajectories/{id}/plot.svg|png`` and ``POST /v1/plots``."""

from __future__ import annotations

import json
from typing import Annotated, Any

from fastapi import APIRouter, Body, Path, Query
from fastapi.responses import Response
from pydantic import BaseModel, TypeAdapter, ValidationError
from starlette.concurrency import run_in_threadpool

from schemas.paths import PathRequest, PathResponse
from schemas.plans import PlanRequest, PlanResponse
from schemas.plots import PLOT_EXAMPLES, PlotView
from schemas.robots import PresetRobot, RobotSpec, UrdfRobot
from schemas.scenes import SceneSpec
from schemas.trajectories import TrajectoryBody
from service import plots
from service.adapters.robots import arm_from_spec, robot_from_spec
from service.adapters.ros import as_occupancy
from service.adapters.scenes import scene_from_spec
from service.errors import NotFound
from service.stored import StorageDep
from solvers.arm import ARM_PRESETS
from solvers.errors import InvalidInput

__all__ = ["router"]

router = APIRouter(tags=["pictures"])

MEDIA_TYPES = {"svg": "image/svg+xml", "png": "image/png"}
_BINARY = {"schema": {"type": "string", "format": "binary"}}
_IMAGE_CONTENT: dict[str, Any] = {"content": {media: _BINARY for media in MEDIA_TYPES.values()}}
_ROBOT: TypeAdapter[Any] = TypeAdapter(RobotSpec)
_SCENE: TypeAdapter[Any] = TypeAdapter(SceneSpec)
TrajectoryId = Annotated[str, Path(description="the `id` of a stored answer", max_length=64)]


def _image(figure_bytes: bytes, image_format: plots.ImageFormat) -> Response:
    return Response(content=figure_bytes, media_type=MEDIA_TYPES[image_format])


def _trajectory_image(body: TrajectoryBody, image_format: plots.ImageFormat) -> bytes:
    figure = plots.trajectory_figure(
        body.breakpoints, body.coefficients, body.verification.model_dump(), title=body.method
    )
    return plots.render(figure, image_format)


def _parse(model: type[BaseModel] | TypeAdapter[Any], value: Any, *where: str) -> Any:
    try:
        if isinstance(model, TypeAdapter):
            return model.validate_python(value)
        return model.model_validate(value)
    except ValidationError as exc:
        first = exc.errors()[0]
        loc = (*where, *first["loc"])
        name = ".".join(map(str, loc)) or "body"
        raise InvalidInput(f"{name}: {first['msg']}", loc=loc) from exc


def _view_of(answer: dict[str, Any], view: PlotView) -> PlotView:
    if view != "auto":
        return view
    if "coefficients" in answer:  # an arm plan's `path` is its joint waypoints
        robot = (answer.get("request") or {}).get("robot")
        return "arm" if isinstance(robot, dict) and "shape" not in robot else "trajectory"
    if "path" in answer:
        return "path"
    raise InvalidInput(
        "the body is not an answer: it has neither `coefficients` (a trajectory) nor `path`",
        loc=(),
    )


def _arm_figure(request: dict[str, Any], body: dict[str, Any]) -> Any:
    """An arm answer drawn with its collision shapes and scene when the robot has a model."""
    spec = _parse(_ROBOT, request.get("robot"), "request", "robot")
    trajectory = _parse(TrajectoryBody, body)
    has_model = isinstance(spec, UrdfRobot) or (
        isinstance(spec, PresetRobot) and spec.preset in ARM_PRESETS
    )
    arm = arm_from_spec(spec) if has_model else None
    robot = arm.robot if arm is not None else robot_from_spec(spec)
    scene = None
    if request.get("scene") is not None:
        scene = scene_from_spec(_parse(_SCENE, request["scene"], "request", "scene"))
    via = body.get("path")  # an arm plan's joint waypoints
    if not (isinstance(via, list) and via and all(len(row) == robot.dof for row in via)):
        via = None
    return plots.arm_figure(
        robot, trajectory.breakpoints, trajectory.coefficients, via=via, arm=arm, scene=scene
    )


def _draw(answer: dict[str, Any], view: PlotView, image_format: plots.ImageFormat) -> bytes:
    request = answer.get("request")
    body = {k: v for k, v in answer.items() if k != "request"}
    chosen = _view_of(answer, view)
    if chosen == "trajectory":
        source = body.get("trajectory", body)  # a plan answer: its timed trajectory
        return _trajectory_image(_parse(TrajectoryBody, source), image_format)
    if chosen == "arm":
        return plots.render(_arm_figure(request or {}, body), image_format)
    plan = "smoothed_path" in body
    parsed = _parse(PlanResponse if plan else PathResponse, body)
    world = (
        None
        if request is None
        else _parse(PlanRequest if plan else PathRequest, request, "request")
    )
    drawn: dict[str, Any] | None = None
    if world is not None:
        drawn = world.model_dump(mode="json", exclude_none=True)
        if world.occupancy is not None:  # a ROS grid is drawn as rows
            drawn["occupancy"] = as_occupancy(world.occupancy).model_dump(mode="json")
    figure = plots.path_figure(parsed.model_dump(mode="json"), drawn)
    return plots.render(figure, image_format)


@router.get(
    "/v1/trajectories/{trajectory_id}/plot.{image_format}",
    summary="A picture of a stored trajectory: position .. jerk per joint, limits, breakpoints",
    response_class=Response,
    responses={200: _IMAGE_CONTENT, 404: {"description": "No trajectory with this id"}},
)
async def trajectory_plot(
    trajectory_id: TrajectoryId, image_format: plots.ImageFormat, storage: StorageDep
) -> Response:
    """SVG or PNG; the certificate's worst points are annotated on their curves."""
    text = storage.trajectory_body(trajectory_id)
    if text is None:
        raise NotFound("trajectory", trajectory_id)
    body = TrajectoryBody.model_validate(json.loads(text))
    return _image(await run_in_threadpool(_trajectory_image, body, image_format), image_format)


@router.post(
    "/v1/plots",
    summary="A picture of any answer (trajectory, path, plan, arm) without storing it",
    response_class=Response,
    responses={200: _IMAGE_CONTENT},
)
async def create_plot(
    answer: Annotated[
        dict[str, Any],
        Body(
            openapi_examples=PLOT_EXAMPLES,
            description="an answer as returned; optionally `request`: the request that made it "
            "(draws a path's world, or an arm from its `robot`)",
        ),
    ],
    format: Annotated[plots.ImageFormat, Query(description="svg or png")] = "svg",
    view: Annotated[PlotView, Query(description="what to draw; auto: from the answer")] = "auto",
) -> Response:
    """Draw the answer in the body: a trajectory's curves, a path over its world, an arm."""
    return _image(await run_in_threadpool(_draw, answer, view, format), format)
