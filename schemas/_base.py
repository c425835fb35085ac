"""Shared building blocks of the wire format: strict models and bounded numbers.

Every request model derives from :class:`StrictModel`: no type coercion (a string
or a boolean is never a number), no NaN or infinity, unknown keys rejected. Every
number carries bounds and every list a ``max_length``, so the caps show in the
OpenAPI schema and a pathological input is a clean 422, never a crash.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

__all__ = [
    "MAX_ABS_VALUE",
    "MAX_DOF",
    "MAX_WAYPOINTS",
    "Check",
    "Coordinate",
    "Diagnostics",
    "Duration",
    "Positive",
    "Problem",
    "ProblemItem",
    "ResponseModel",
    "SampleRate",
    "StrictModel",
    "Time",
    "Verification",
]

#: Largest magnitude accepted for any position, velocity, time, ... in a request.
MAX_ABS_VALUE = 1.0e6
#: Most degrees of freedom in one request.
MAX_DOF = 16
#: Most waypoints in one request.
MAX_WAYPOINTS = 1000

Coordinate = Annotated[float, Field(ge=-MAX_ABS_VALUE, le=MAX_ABS_VALUE)]
"""A position-like value [m or rad], bounded."""
Time = Annotated[float, Field(ge=-MAX_ABS_VALUE, le=MAX_ABS_VALUE)]
"""An absolute time [s], bounded."""
Duration = Annotated[float, Field(ge=1.0e-6, le=1.0e5)]
"""A segment or total duration [s]: at least 1 microsecond, at most ~28 hours."""
Positive = Annotated[float, Field(gt=1.0e-9, le=MAX_ABS_VALUE)]
"""A strictly positive magnitude (a limit, an acceleration) [SI]."""
SampleRate = Annotated[float, Field(ge=0.0, le=1.0e5)]
"""Sampling frequency [Hz]; 0 means no samples."""


class StrictModel(BaseModel):
    """Base of every request model: strict types, finite floats, no unknown keys."""

    model_config = ConfigDict(strict=True, allow_inf_nan=False, extra="forbid")


class ResponseModel(BaseModel):
    """Base of every response model (lenient on the way out, finite floats enforced)."""

    model_config = ConfigDict(allow_inf_nan=False)


class Check(ResponseModel):
    """One line of a certificate: a condition recomputed from the returned answer."""

    kind: Literal["boundary", "via", "continuity", "limit", "clearance", "feasibility"]
    quantity: str = Field(description="position, velocity, acceleration, jerk, distance, ...")
    joint: int | None = Field(default=None, description="coordinate index, if per coordinate")
    t: float | None = Field(default=None, description="time of the check or of the extremum [s]")
    expected: float = Field(description="required value, or the limit")
    actual: float | None = Field(
        description="value measured on the returned answer; null when it is not a finite "
        "number (e.g. a distance with nothing to measure it to)"
    )
    residual: float | None = Field(
        description="|actual - expected|, or how far a limit is exceeded (for a limit: by "
        "actual plus its error bound); null when not finite"
    )
    ok: bool = Field(description="exactly: residual <= tolerance (this check's own tolerance)")
    segment: int | None = Field(default=None, description="segment or knot index, if relevant")
    note: str | None = None
    tolerance: float | None = Field(
        default=None,
        description="the tolerance actually applied to this check: ok means residual <= "
        "tolerance (docs/certificate.md gives the rule of each kind)",
    )
    scale: float | None = Field(
        default=None,
        description="the magnitude the tolerance came from: tolerance = base tolerance x scale, "
        "or, when capped, the request's own scale of the quantity (see the note)",
    )
    error: float | None = Field(
        default=None,
        description="a bound on |actual - exact value| of the returned answer (0: exact); "
        "null when actual is not measured on the answer (e.g. a method's own number)",
    )


class Verification(ResponseModel):
    """The certificate: every promise of the answer, checked again from the answer alone."""

    ok: bool
    tolerance: float = Field(
        description="the base relative tolerance; each check carries the tolerance actually "
        "applied to it (its own tolerance and scale)"
    )
    checks: list[Check]


class Diagnostics(ResponseModel):
    """How the answer was found. Only this part of an answer may depend on timing."""

    formulation: str
    solver: str
    status: str
    timings: dict[str, float] = Field(default_factory=dict, description="seconds per phase")
    iterations: int | None = None
    notes: list[str] = Field(default_factory=list)


class ProblemItem(BaseModel):
    """One offending input: where it is and what is wrong with it."""

    loc: list[str | int]
    msg: str


class Problem(BaseModel):
    """RFC 9457 problem document (``application/problem+json``)."""

    model_config = ConfigDict(extra="allow")

    type: str = Field(examples=["/problems/validation"])
    title: str
    status: int
    detail: str
    errors: list[ProblemItem] = Field(default_factory=list)
