"""Cartesian motion of robot arms: straight lines and tracking a moving part."""

from solvers.cartesian._deviation import DeviationReport, MotionPiece, certified_deviation
from solvers.cartesian._line import CartesianLine
from solvers.cartesian._scan import LineScan, default_min_manipulability, scan_line
from solvers.cartesian._straight import (
    StraightLineResult,
    certify_straight_line,
    plan_straight_line,
)
from solvers.cartesian._timing import TIMINGS

__all__ = [
    "TIMINGS",
    "CartesianLine",
    "DeviationReport",
    "LineScan",
    "MotionPiece",
    "StraightLineResult",
    "certified_deviation",
    "certify_straight_line",
    "default_min_manipulability",
    "plan_straight_line",
    "scan_line",
]
