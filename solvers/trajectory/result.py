"""What every motion method returns, and the step that certifies it."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from solvers.certificate import (
    DEFAULT_TOLERANCE,
    Certificate,
    CheckResult,
    Promises,
    certify,
    combine,
)
from solvers.certificate.refusal import refuse_unless_ok
from solvers.trajectory._ppoly import PiecewisePolynomial
from solvers.trajectory.sampling import Samples, sample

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
    """A motion together with its certificate (and its samples, when asked for)."""

    motion: MotionResult
    certificate: Certificate
    samples: Samples | None = None

    def sampled(self, rate: float, max_samples: int) -> CertifiedMotion:
        """The same motion with its samples at ``rate`` [Hz] (none for ``rate = 0``)."""
        if rate <= 0:
            return self
        return replace(self, samples=sample(self.motion.trajectory, rate, max_samples))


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
    The refusal is :func:`solvers.certificate.refusal.refuse_unless_ok`.
    """
    traj = motion.trajectory
    certificate = certify(traj.breakpoints, traj.coefficients, motion.promises, tolerance)
    if extra_checks:
        certificate = combine(tolerance, *certificate.groups, extra_checks)
    return CertifiedMotion(motion, refuse_unless_ok(certificate, strict=strict))
