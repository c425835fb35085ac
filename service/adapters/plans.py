"""``POST /v1/plans``: request model -> path problem + limits -> response model."""

from __future__ import annotations

import numpy as np

from schemas import Diagnostics
from schemas.plans import PlanRequest, PlanResponse
from schemas.trajectories import TrajectoryBody
from service.adapters.motion import body_fields, verification_model
from service.adapters.paths import to_problem
from service.answers import sample_cap
from service.settings import Settings
from solvers.paths import path_length
from solvers.plans import plan_motion
from solvers.trajectory import CertifiedMotion

__all__ = ["plan_request"]


def plan_request(request: PlanRequest, settings: Settings) -> PlanResponse:
    """Plan, smooth, time and certify one request (in a worker thread)."""
    problem = to_problem(request, settings)
    result = plan_motion(
        problem,
        np.asarray(request.limits.velocity, dtype=float),
        np.asarray(request.limits.acceleration, dtype=float),
        smooth=request.smooth,
        strict=request.strict,
    )
    fields = body_fields(
        CertifiedMotion(result.motion, result.certificate),
        "plan",
        request.sample_rate,
        sample_cap(settings),
    )
    trajectory = TrajectoryBody(**fields)
    motion = result.motion
    return PlanResponse(
        method=request.method,
        path=result.path.path.tolist(),
        length=result.path.length,
        smoothed_path=result.smoothed.tolist(),
        smoothed_length=path_length(result.smoothed),
        trajectory=trajectory,
        min_clearance=result.min_clearance,
        verification=verification_model(result.certificate),
        diagnostics=Diagnostics(
            formulation=f"{result.path.planned.formulation}; then {motion.formulation}",
            solver=f"{result.path.planned.solver} + osqp (smoothing) + {motion.solver}",
            status=motion.status,
            timings=result.timings,
            notes=result.notes,
        ),
    )
