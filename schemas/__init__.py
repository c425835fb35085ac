"""Wire models (pydantic v2) of the waypath HTTP API. No numerics, no routes.

The shared building blocks (the strict request base, the certificate, the
diagnostics and the RFC 9457 problem) are exported here from ``_base.py``;
every other module names its resource (``schemas.paths``, ...).
"""

from schemas._base import (
    MAX_ABS_VALUE,
    MAX_DOF,
    MAX_WAYPOINTS,
    Check,
    Diagnostics,
    Problem,
    ProblemItem,
    ResponseModel,
    StrictModel,
    Verification,
)

__all__ = [
    "MAX_ABS_VALUE",
    "MAX_DOF",
    "MAX_WAYPOINTS",
    "Check",
    "Diagnostics",
    "Problem",
    "ProblemItem",
    "ResponseModel",
    "StrictModel",
    "Verification",
]
