"""Replays with dwells: a point taught twice in a row is a wait there, not a 422.

The taught points are cut at every repetition into runs of distinct points.
Each run of two or more points is planned like any replay (from rest to
rest, as every replay starts and ends), starting where the previous piece
ended; between runs the robot holds the repeated point for the repetition's
own ``dwell`` (taught with the point), else the replay's ``dwell`` seconds:
a constant segment. The pieces join with equal positions and zero
velocities, so the whole replay promises continuity up to velocity (or less,
if its method promises less) and the certificate checks the joined
trajectory, the dwells' positions included, as one motion.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from schemas.programs import ReplayRequest
from service.storage import ProgramPointRecord, ProgramRecord
from solvers.certificate import Promises, ViaPoint
from solvers.trajectory import MotionResult, PiecewisePolynomial

__all__ = ["has_dwell", "join_with_dwells"]


def has_dwell(program: ProgramRecord) -> bool:
    """True when some point repeats the one before it exactly."""
    points = program.points
    return any(points[k].joints == points[k - 1].joints for k in range(1, len(points)))


def _runs(points: list[ProgramPointRecord]) -> list[list[ProgramPointRecord]]:
    """Runs of consecutive distinct points; one dwell (the next run's first point's) between."""
    runs = [[points[0]]]
    for point in points[1:]:
        if point.joints == runs[-1][-1].joints:
            runs.append([point])
        else:
            runs[-1].append(point)
    return runs


def _hold(joints: list[float], start: float, duration: float) -> MotionResult:
    """The robot at ``joints`` from ``start`` for ``duration`` [s]."""
    coefficients = np.zeros((1, len(joints), 1))
    coefficients[0, :, 0] = joints
    trajectory = PiecewisePolynomial(np.array([start, start + duration]), coefficients)
    vias = [
        ViaPoint(time, j, float(q))
        for time in (start, start + duration)
        for j, q in enumerate(joints)
    ]
    return MotionResult(trajectory, Promises(vias=vias), formulation="dwell", solver="waypath")


def join_with_dwells(
    program: ProgramRecord,
    request: ReplayRequest,
    plan_run: Callable[[ProgramRecord, float], MotionResult],
) -> MotionResult:
    """Plan every run with ``plan_run(sub_program, start_time)`` and join them with dwells."""
    t = request.start_time
    pieces: list[MotionResult] = []
    runs = _runs(program.points)
    waits = [request.dwell if run[0].dwell is None else run[0].dwell for run in runs[1:]]
    for k, run in enumerate(runs):
        if len(run) >= 2:
            part = dataclasses.replace(program, points=run)
            motion = plan_run(part, t)
            pieces.append(motion)
            t = float(motion.trajectory.breakpoints[-1])
        if k < len(runs) - 1:
            pieces.append(_hold(run[-1].joints, t, waits[k]))
            t += waits[k]
    order = max(p.trajectory.coefficients.shape[2] for p in pieces)
    coefficients = np.concatenate(
        [
            np.pad(p.trajectory.coefficients, ((0, 0), (0, 0), (0, order - p.trajectory.order)))
            for p in pieces
        ]
    )
    breakpoints = np.concatenate(
        [pieces[0].trajectory.breakpoints[:1]] + [p.trajectory.breakpoints[1:] for p in pieces]
    )
    planned = [p for p in pieces if p.formulation != "dwell"]
    continuity = min([1, *(p.promises.continuity_order for p in planned)])
    promises = Promises(
        boundary=[bc for p in planned for bc in p.promises.boundary],
        vias=[v for p in pieces for v in p.promises.vias],
        continuity_order=continuity,
        limits=dict(planned[0].promises.limits) if planned else {},
        feasibility=[f for p in planned for f in p.promises.feasibility],
    )
    first = planned[0] if planned else pieces[0]
    return MotionResult(
        trajectory=PiecewisePolynomial(breakpoints, coefficients),
        promises=promises,
        formulation=f"{first.formulation}; {len(waits)} dwell(s) of "
        f"{', '.join(f'{w:g}' for w in waits)} s (the repeated point held)",
        solver=first.solver,
        notes=[n for p in planned for n in p.notes],
    )
