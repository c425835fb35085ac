"""Certificates: promises of an answer, checked again from the answer alone."""

from solvers.certificate._certify import certify, verification_failed
from solvers.certificate._checks import (
    DEFAULT_TOLERANCE,
    Certificate,
    CheckResult,
    combine,
)
from solvers.certificate._promises import (
    BoundaryCondition,
    FeasibilityCondition,
    Promises,
    ViaPoint,
)
from solvers.certificate._scales import CAP_FRACTION

__all__ = [
    "CAP_FRACTION",
    "DEFAULT_TOLERANCE",
    "BoundaryCondition",
    "Certificate",
    "CheckResult",
    "FeasibilityCondition",
    "Promises",
    "ViaPoint",
    "certify",
    "combine",
    "verification_failed",
]
