"""Certificates: promises of an answer, checked again from the answer alone."""

from solvers.certificate._certify import certify, warm_up
from solvers.certificate._checks import (
    DEFAULT_TOLERANCE,
    Certificate,
    CheckResult,
    combine,
)
from solvers.certificate._promises import (
    BoundaryCondition,
    BoundaryTable,
    FeasibilityCondition,
    Promises,
    ViaPoint,
)
from solvers.certificate._scales import CAP_FRACTION
from solvers.certificate.refusal import refuse_unless_ok, verification_failed

__all__ = [
    "CAP_FRACTION",
    "DEFAULT_TOLERANCE",
    "BoundaryCondition",
    "BoundaryTable",
    "Certificate",
    "CheckResult",
    "FeasibilityCondition",
    "Promises",
    "ViaPoint",
    "certify",
    "combine",
    "refuse_unless_ok",
    "verification_failed",
    "warm_up",
]
