"""What every motion method returns, and the step that certifies it."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from solvers.certificate import (
    DEFAULT_TOLERANCE,
    Certificate,
    CheckResult,
    Promises,
    certify,
    combine,
    verification_failed,
)
from solvers.trajectory._ppoly import PiecewisePolynomial

__all__ = ["CertifiedMotion", "MotionResult", "certify_motion"]


@dataclass(frozen=True)
class MotionResult:
    """A motion method's answer: the trajectory, its promises and how it was found."""

    trajectory: PiecewisePolynomial
    promises: Promises
    formulation: str
    solver: str
    status: str = "solved"
    timings: dict[str, float] = field(default_factory=dict)
    iterations: int | None = None
    notes: list[str] = field(default_factory=list)
    extras: dict[str, object] = field(default_factory=dict)


@dataclass(frozen=True)
class CertifiedMotion:
    """A motion together with its certificate."""

    motion: MotionResult
    certificate: Certificate


def certify_motion(
    motion: MotionResult,
    *,
    strict: bool = True,
    tolerance: float = DEFAULT_TOLERANCE,
    extra_checks: Sequence[CheckResult] = (),
) -> CertifiedMotion:
    """Check ``motion`` against its promises; raise unless it passes (or ``strict`` is off).

    ``extra_checks``: checks a caller recomputed from the same answer in other
    terms (e.g. the hand's pose by forward kinematics); they count like the rest.
    """
    traj = motion.trajectory
    certificate = certify(traj.breakpoints, traj.coefficients, motion.promises, tolerance)
    if extra_checks:
        certificate = combine(tolerance, certificate.checks, extra_checks)
    if strict and not certificate.ok:
        raise verification_failed(certificate)
    return CertifiedMotion(motion, certificate)
