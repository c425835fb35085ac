"""Certificate lines and the certificate: what each check measured and the bound it met.

Every check states the tolerance actually applied to it (``tolerance``), the
magnitude that tolerance came from (``scale``) and how far its ``actual`` may be
from the exact value of the returned answer (``error``); ``ok`` is exactly
``|residual| <= tolerance`` (see ``docs/certificate.md``).
"""

from __future__ import annotations

import itertools
import math
import operator
from collections.abc import Sequence
from dataclasses import dataclass

__all__ = [
    "DEFAULT_TOLERANCE",
    "UNIT_ROUNDOFF",
    "Certificate",
    "CheckResult",
    "combine",
    "finite_or_nan",
]

#: The base relative tolerance: a check's tolerance is this times its ``scale``.
DEFAULT_TOLERANCE = 1e-9
#: Unit roundoff of IEEE double precision (round to nearest).
UNIT_ROUNDOFF = 2.0**-53


@dataclass(slots=True)
class CheckResult:
    """One certificate line (the wire's ``Check``); treat it as immutable.

    Not frozen: a slotted dataclass is built in a seventh of a frozen one's time,
    and an answer has hundreds of lines. ``tolerance``: the bound applied to
    ``residual``; ``scale``: what it came from; ``error``: a bound on
    ``|actual - exact actual|`` (0: exact).
    """

    kind: str
    quantity: str
    expected: float
    actual: float
    residual: float
    ok: bool
    joint: int | None = None
    t: float | None = None
    segment: int | None = None
    note: str | None = None
    tolerance: float | None = None
    scale: float | None = None
    error: float | None = None


@dataclass(frozen=True)
class Certificate:
    """All checks of one answer; ``ok`` only if every check is ok.

    ``tolerance`` is the base relative tolerance; each check carries its own.
    """

    ok: bool
    tolerance: float
    checks: tuple[CheckResult, ...]

    def failures(self) -> list[CheckResult]:
        """The checks that failed."""
        return [c for c in self.checks if not c.ok]


_OK = operator.attrgetter("ok")


def combine(tolerance: float, *groups: Sequence[CheckResult]) -> Certificate:
    """Build a certificate from groups of checks."""
    checks = tuple(itertools.chain.from_iterable(groups))
    return Certificate(ok=all(map(_OK, checks)), tolerance=tolerance, checks=checks)


def finite_or_nan(x: float) -> float:
    """``x`` if finite, else NaN (the wire shows null)."""
    return x if math.isfinite(x) else float("nan")
