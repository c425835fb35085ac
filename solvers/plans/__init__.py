"""End-to-end plans: path search, smoothing as a QP, timing onto limits."""

from solvers.plans.pipeline import PlanResult, plan_motion
from solvers.plans.smoothing import SmoothingResult, densify, simplify_polyline, smooth_polyline
from solvers.plans.timing import motion_clearance, time_polyline

__all__ = [
    "PlanResult",
    "SmoothingResult",
    "densify",
    "motion_clearance",
    "plan_motion",
    "simplify_polyline",
    "smooth_polyline",
    "time_polyline",
]
