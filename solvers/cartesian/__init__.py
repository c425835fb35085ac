"""Cartesian motion of robot arms: straight lines and tracking a moving part."""

from solvers.cartesian._certificate import orientation_deviation, tool_velocity_checks
from solvers.cartesian._deviation import DeviationReport, MotionPiece, certified_deviation
from solvers.cartesian._line import CartesianLine
from solvers.cartesian._scan import LineScan, default_min_manipulability, scan_line
from solvers.cartesian._straight import (
    StraightLineResult,
    certify_straight_line,
    plan_straight_line,
)
from solvers.cartesian._timing import TIMINGS
from solvers.cartesian._track import ConveyorPart, TrackResult, certify_track, plan_track

__all__ = [
    "TIMINGS",
    "CartesianLine",
    "ConveyorPart",
    "DeviationReport",
    "LineScan",
    "MotionPiece",
    "StraightLineResult",
    "TrackResult",
    "certified_deviation",
    "certify_straight_line",
    "certify_track",
    "default_min_manipulability",
    "orientation_deviation",
    "plan_straight_line",
    "plan_track",
    "scan_line",
    "tool_velocity_checks",
]
