"""Certificates: promises of an answer, checked again from the answer alone."""

from solvers.certificate._checks import (
    DEFAULT_TOLERANCE,
    Certificate,
    CheckResult,
    certify,
    combine,
)
from solvers.certificate._promises import (
    BoundaryCondition,
    FeasibilityCondition,
    Promises,
    ViaPoint,
)

__all__ = [
    "DEFAULT_TOLERANCE",
    "BoundaryCondition",
    "Certificate",
    "CheckResult",
    "FeasibilityCondition",
    "Promises",
    "ViaPoint",
    "certify",
    "combine",
]
