"""The one "certify or refuse" step: a failed certificate becomes a :class:`VerificationFailed`.

Every endpoint that certifies an answer (trajectories, Cartesian lines,
conveyor tracking, paths, plans) refuses a strict request whose certificate
failed with :func:`refuse_unless_ok`, so the problem's ``failed_checks`` has
one wire shape everywhere: a list of at most :data:`MAX_FAILED_CHECKS`
:func:`check_record` dicts, each with the keys of :data:`FAILED_CHECK_KEYS`.
"""

from __future__ import annotations

from collections.abc import Sequence

from solvers.certificate._checks import Certificate, CheckResult
from solvers.errors import VerificationFailed

__all__ = [
    "FAILED_CHECK_KEYS",
    "MAX_FAILED_CHECKS",
    "check_record",
    "refuse_unless_ok",
    "verification_failed",
]

#: The keys of every entry of a problem's ``failed_checks`` (those of the wire's ``Check``).
FAILED_CHECK_KEYS = (
    "kind",
    "quantity",
    "joint",
    "t",
    "segment",
    "expected",
    "actual",
    "residual",
    "tolerance",
    "scale",
    "error",
    "note",
)
#: At most this many failed checks are listed in a problem.
MAX_FAILED_CHECKS = 20


def check_record(check: CheckResult) -> dict[str, object]:
    """One failed check as the problem's ``failed_checks`` lists it."""
    return {key: getattr(check, key) for key in FAILED_CHECK_KEYS}


def _first_failure(failures: Sequence[CheckResult], base_tolerance: float) -> str:
    first = failures[0]
    where = f" of joint {first.joint}" if first.joint is not None else ""
    piece = f" at piece {first.segment}" if first.segment is not None and not where else ""
    at = f" at t = {first.t:.6g} s" if first.t is not None else ""
    applied = first.tolerance if first.tolerance is not None else base_tolerance
    note = ""
    if first.note:
        # an ill-conditioned request says why first: that is what the client must change
        cut = first.note.find("ill-conditioned")
        note = "; " + (first.note[cut:] if cut > 0 else first.note)
    return (
        f"{first.kind} {first.quantity}{where}{piece}{at}: expected {first.expected:.9g}, "
        f"got {first.actual:.9g} (residual {first.residual:.3g}, tolerance {applied:.3g}{note})"
    )


def verification_failed(
    certificate: Certificate, *, what: str = "the answer", loc: Sequence[str | int] = ()
) -> VerificationFailed:
    """The 422 for a failed certificate: how many checks failed, the first with its tolerance.

    Its ``failed_checks`` extra lists the failures (see the module doc).
    """
    failures = certificate.failures()
    return VerificationFailed(
        f"{what} failed {len(failures)} of {len(certificate.checks)} checks; first: "
        f"{_first_failure(failures, certificate.tolerance)}",
        loc=loc,
        extras={
            "failed_checks": [check_record(c) for c in failures[:MAX_FAILED_CHECKS]],
            "failed_count": len(failures),
        },
    )


def refuse_unless_ok(
    certificate: Certificate,
    *,
    strict: bool = True,
    what: str = "the answer",
    loc: Sequence[str | int] = (),
) -> Certificate:
    """Return ``certificate`` if it passed (or ``strict`` is off); else raise naming the failures.

    The :class:`VerificationFailed` says how many of how many checks failed and
    describes the first; its ``failed_checks`` extra lists them (see module doc).
    """
    if certificate.ok or not strict:
        return certificate
    raise verification_failed(certificate, what=what, loc=loc)
