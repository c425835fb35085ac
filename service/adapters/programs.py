"""``/v1/programs``: storage records <-> wire models, and a replay as a trajectory request.

A replay builds the :class:`TrajectoryRequest` a client would have sent to
``POST /v1/trajectories`` and plans it with the same adapter, so a replayed
program gets exactly the planning and the certificate of any other trajectory.

Every method honours the replay's ``start_time`` and ``speed``. Time-based
methods get their times from the speeds (a move takes ``max_j |dq_j| / speed``)
starting at ``start_time``. Methods that place their own times from the limits
(``ptp``, ``time_optimal``, ``min_jerk``) take ``speed`` as a cap on every
joint's velocity limit, and are planned from 0 and then moved to start at
``start_time`` (breakpoints and promised times shifted together) before the
certificate is computed on the shifted answer.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np
from pydantic import ValidationError

from schemas.programs import (
    PointCreate,
    Program,
    ProgramCreate,
    ProgramPoint,
    RecordingRequest,
    RecordingResponse,
    ReplayRequest,
)
from schemas.trajectories import JointLimits, TrajectoryRequest, TrajectoryResponse
from service.adapters._dwell import has_dwell, join_with_dwells
from service.adapters.motion import body_fields
from service.adapters.trajectories import plan_request, to_spec
from service.storage import ProgramPointRecord, ProgramRecord
from solvers.budget import Budget
from solvers.certificate import CheckResult, Promises
from solvers.errors import InvalidInput
from solvers.recording import deviations, fit_recording
from solvers.trajectory import (
    LIMIT_DRIVEN,
    TRAJECTORY_METHODS,
    MotionResult,
    PiecewisePolynomial,
    certify_motion,
    plan_trajectory,
)

__all__ = [
    "MAX_SEGMENT_DURATION",
    "MIN_SEGMENT_DURATION",
    "check_limits",
    "check_point",
    "point_model",
    "program_model",
    "record",
    "replay",
    "replay_request",
    "segment_durations",
]

#: Bounds of one replayed move [s] (those of a ``durations`` entry).
MIN_SEGMENT_DURATION = 1.0e-6
MAX_SEGMENT_DURATION = 1.0e5


def check_limits(create: ProgramCreate) -> None:
    """Every limit vector has one entry per joint."""
    if create.limits is None:
        return
    for name in ("velocity", "acceleration", "jerk"):
        values = getattr(create.limits, name)
        if values is not None and len(values) != create.dof:
            raise InvalidInput(
                f"limits.{name} has {len(values)} entries; expected dof = {create.dof}",
                loc=("limits", name),
            )


def check_point(program: ProgramRecord, point: PointCreate) -> None:
    """A taught point has one position per joint of its program."""
    if len(point.positions) != program.dof:
        raise InvalidInput(
            f"positions has {len(point.positions)} entries; program {program.id!r} "
            f"has dof = {program.dof}",
            loc=("positions",),
        )


def point_model(point: ProgramPointRecord) -> ProgramPoint:
    """A stored point on the wire."""
    return ProgramPoint(
        index=point.index, positions=point.joints, speed=point.speed, dwell=point.dwell
    )


def program_model(program: ProgramRecord) -> Program:
    """A stored program on the wire."""
    return Program(
        id=program.id,
        name=program.name,
        dof=program.dof,
        speed=program.speed,
        created_at=program.created_at,
        limits=None if program.limits is None else JointLimits.model_validate(program.limits),
        points=[point_model(p) for p in program.points],
    )


def segment_durations(program: ProgramRecord, speed: float | None) -> list[float]:
    """Duration of each move [s]: max_j |dq_j| / speed, speed = override, point's, program's."""
    points = program.points
    durations = []
    for k in range(1, len(points)):
        move_speed = speed or points[k].speed or program.speed
        if move_speed is None:
            raise InvalidInput(
                f"point {k} of program {program.id!r} has no speed and the program has no "
                "default speed; give speed in the replay request",
                loc=("speed",),
            )
        step = np.abs(np.subtract(points[k].joints, points[k - 1].joints))
        duration = float(step.max()) / move_speed
        if duration < MIN_SEGMENT_DURATION:
            raise InvalidInput(
                f"the move from point {k - 1} to point {k} takes {duration:g} s at speed "
                f"{move_speed:g}, below the minimum {MIN_SEGMENT_DURATION:g} s "
                "(a repeated point or a speed too high for so short a move)",
                loc=("speed",),
            )
        if duration > MAX_SEGMENT_DURATION:
            raise InvalidInput(
                f"the move from point {k - 1} to point {k} takes {duration:g} s at speed "
                f"{move_speed:g}, above the maximum {MAX_SEGMENT_DURATION:g} s",
                loc=("speed",),
            )
        durations.append(duration)
    return durations


def replay_request(program: ProgramRecord, replay: ReplayRequest) -> TrajectoryRequest:
    """The trajectory request that replays ``program``."""
    if len(program.points) < 2:
        raise InvalidInput(
            f"program {program.id!r} has {len(program.points)} taught point(s); "
            "a replay needs at least 2",
            loc=("path", "program_id"),
        )
    fields: dict[str, Any] = {
        "method": replay.method,
        "waypoints": [p.joints for p in program.points],
        "sample_rate": replay.sample_rate,
        "strict": replay.strict,
    }
    if "via_velocities" in replay.model_fields_set:
        fields["via_velocities"] = replay.via_velocities
    if not _limit_driven(replay.method):
        durations = segment_durations(program, replay.speed)
        offsets = np.concatenate([[0.0], np.cumsum(durations)])
        fields["times"] = (replay.start_time + offsets).tolist()
    limits = dict(program.limits or {})
    if _limit_driven(replay.method) and replay.speed is not None:
        velocity = limits.get("velocity") or [replay.speed] * program.dof
        limits["velocity"] = [min(float(v), replay.speed) for v in velocity]
    if limits:
        fields["limits"] = limits
    if replay.blend_acceleration is not None:
        fields["blend_acceleration"] = replay.blend_acceleration
    try:
        return TrajectoryRequest.model_validate(fields)
    except ValidationError as exc:
        errors = [(tuple(e["loc"]), str(e["msg"])) for e in exc.errors()]
        first_loc, first_msg = errors[0]
        raise InvalidInput(
            f"the replay of program {program.id!r} is not a valid trajectory request: "
            f"{'.'.join(map(str, first_loc))}: {first_msg}",
            errors=errors,
        ) from exc


#: What a replay that ran out of its budget should do.
_REPLAY_HINT = "solve_timeout of the service; replay fewer points at once"


def _limit_driven(method: str) -> bool:
    """Whether ``method`` places the times itself from the limits (registry flag)."""
    return TRAJECTORY_METHODS.info(method).has(LIMIT_DRIVEN)


def shifted(motion: MotionResult, offset: float) -> MotionResult:
    """The same motion ``offset`` [s] later: breakpoints and promised times moved together."""
    traj = motion.trajectory
    promises = motion.promises
    moved = dataclasses.replace(
        promises,
        boundary=[bc._replace(time=bc.time + offset) for bc in promises.boundary],
        vias=[dataclasses.replace(v, time=v.time + offset) for v in promises.vias],
    )
    return dataclasses.replace(
        motion,
        trajectory=dataclasses.replace(traj, breakpoints=traj.breakpoints + offset),
        promises=moved,
    )


def _respond(motion: MotionResult, request: ReplayRequest, max_samples: int) -> TrajectoryResponse:
    """Certify ``motion`` and put it on the wire."""
    certified = certify_motion(motion, strict=request.strict)
    fields = body_fields(certified, request.method, request.sample_rate, max_samples)
    return TrajectoryResponse(**fields)


def _plan_at(
    request: ReplayRequest, budget: Budget | None = None
) -> Callable[[ProgramRecord, float], MotionResult]:
    """Plan (a run of) a program so that it starts at a given time [s], within ``budget``."""

    def plan(part: ProgramRecord, start: float) -> MotionResult:
        trajectory_request = replay_request(part, request.model_copy(update={"start_time": start}))
        motion = plan_trajectory(dataclasses.replace(to_spec(trajectory_request), budget=budget))
        return shifted(motion, start) if _limit_driven(request.method) else motion

    return plan


def replay(
    program: ProgramRecord,
    request: ReplayRequest,
    max_samples: int,
    time_budget: float | None = None,
) -> TrajectoryResponse:
    """Plan and certify the replay of ``program`` (runs in a planner worker).

    ``time_budget`` [s]: one budget for the whole replay (every run between
    dwells); its planner stops itself with ``solver-timeout`` once it is spent.
    """
    budget = None if time_budget is None else Budget(time_budget, hint=_REPLAY_HINT)
    if len(program.points) >= 2 and has_dwell(program):
        motion = join_with_dwells(program, request, _plan_at(request, budget))
        answer = _respond(motion, request, max_samples)
    elif _limit_driven(request.method) and request.start_time != 0.0:
        motion = _plan_at(request, budget)(program, request.start_time)
        answer = _respond(motion, request, max_samples)
    else:
        answer = plan_request(replay_request(program, request), max_samples, budget)
    note = f"replay of program {program.id!r} ({program.name}) with {len(program.points)} points"
    diagnostics = answer.diagnostics.model_copy(update={"notes": [*answer.diagnostics.notes, note]})
    return answer.model_copy(update={"diagnostics": diagnostics})


def record(program: ProgramRecord, body: RecordingRequest, max_samples: int) -> RecordingResponse:
    """Fit the readings within the tolerance and certify the fit (runs in a worker thread)."""
    times = np.asarray(body.times, dtype=float)
    for k, row in enumerate(body.positions):
        if len(row) != program.dof:
            raise InvalidInput(
                f"positions[{k}] has {len(row)} entries; every row must have dof = "
                f"{program.dof} (program {program.id!r})",
                loc=("positions", k),
            )
    positions = np.asarray(body.positions, dtype=float).reshape(len(body.positions), program.dof)
    fit = fit_recording(times, positions, body.tolerance)
    trajectory = PiecewisePolynomial(fit.breakpoints, fit.coefficients)
    limits = {
        d: np.asarray(program.limits[name], dtype=float)
        for d, name in ((1, "velocity"), (2, "acceleration"), (3, "jerk"))
        if program.limits is not None and program.limits.get(name) is not None
    }
    motion = MotionResult(
        trajectory,
        Promises(continuity_order=2, limits=limits),
        formulation=f"{fit.method} through {times.size} readings, shared knots, C2",
        solver="scipy.interpolate",
        iterations=fit.rounds,
    )
    gaps = deviations(fit.breakpoints, fit.coefficients, times, positions)
    worst = gaps.argmax(axis=0)
    checks = [
        CheckResult(
            kind="feasibility",
            quantity="deviation from the readings",
            expected=body.tolerance,
            actual=float(gaps[worst[j], j]),
            residual=max(0.0, float(gaps[worst[j], j]) - body.tolerance),
            ok=bool(gaps[worst[j], j] <= body.tolerance),
            joint=j,
            t=float(times[worst[j]]),
            note=f"largest |q(t_i) - reading_i| over the {times.size} reading times",
        )
        for j in range(program.dof)
    ]
    certified = certify_motion(motion, strict=True, extra_checks=checks)
    fields = body_fields(certified, "recording", body.sample_rate, max_samples)
    return RecordingResponse(
        **fields,
        readings=int(times.size),
        max_deviation=[float(gaps[:, j].max()) for j in range(program.dof)],
    )
