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
)
from solvers.errors import VerificationFailed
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
        failures = certificate.failures()
        first = failures[0]
        where = f" of joint {first.joint}" if first.joint is not None else ""
        at = f" at t = {first.t:.6g} s" if first.t is not None else ""
        raise VerificationFailed(
            f"the answer failed {len(failures)} of {len(certificate.checks)} checks; first: "
            f"{first.kind} {first.quantity}{where}{at}: expected {first.expected:.9g}, "
            f"got {first.actual:.9g} (residual {first.residual:.3g}, tolerance {tolerance:g})",
            extras={
                "failed_checks": [
                    {
                        "kind": c.kind,
                        "quantity": c.quantity,
                        "joint": c.joint,
                        "t": c.t,
                        "expected": c.expected,
                        "actual": c.actual,
                        "residual": c.residual,
                    }
                    for c in failures[:20]
                ]
            },
        )
    return CertifiedMotion(motion, certificate)
