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
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import overload

__all__ = [
    "DEFAULT_TOLERANCE",
    "UNIT_ROUNDOFF",
    "Certificate",
    "CheckResult",
    "Lines",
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


_OK = operator.attrgetter("ok")


class Lines(Sequence[CheckResult]):
    """The lines of one kind of check: decided now, the line objects built on first access.

    Every number and decision of these lines is already computed (in the
    compiled tables) when a ``Lines`` is made; what waits is only packing them
    into :class:`CheckResult` objects, which costs more than computing them and
    is needed only when the certificate is read line by line (written on the
    wire, or a failure described). ``ok`` is ``all(line.ok for line in lines)``:
    the maker computes it from the same columns ``build`` packs.
    """

    __slots__ = ("_build", "_lines", "ok")

    def __init__(self, ok: bool, build: Callable[[], list[CheckResult]]) -> None:
        self.ok = ok
        self._build: Callable[[], list[CheckResult]] | None = build
        self._lines: list[CheckResult] = []

    def lines(self) -> list[CheckResult]:
        """The line objects (built once)."""
        if self._build is not None:
            self._lines = self._build()
            self._build = None
        return self._lines

    def __len__(self) -> int:
        return len(self.lines())

    @overload
    def __getitem__(self, index: int) -> CheckResult: ...

    @overload
    def __getitem__(self, index: slice) -> list[CheckResult]: ...

    def __getitem__(self, index: int | slice) -> CheckResult | list[CheckResult]:
        return self.lines()[index]

    def __iter__(self) -> Iterator[CheckResult]:
        return iter(self.lines())


def _group_ok(group: Sequence[CheckResult]) -> bool:
    return group.ok if isinstance(group, Lines) else all(map(_OK, group))


class Certificate:
    """All checks of one answer; ``ok`` only if every check is ok. Treat it as immutable.

    ``tolerance`` is the base relative tolerance; each check carries its own.
    ``checks`` is a tuple of lines; groups given as :class:`Lines` (by
    :func:`combine`) are packed into line objects on the first access, their
    ``ok`` decided already. A certificate pickles with its lines.
    """

    __slots__ = ("_checks", "_groups", "ok", "tolerance")

    def __init__(self, ok: bool, tolerance: float, checks: Sequence[CheckResult] = ()) -> None:
        self.ok = ok
        self.tolerance = tolerance
        self._checks: tuple[CheckResult, ...] | None = tuple(checks)
        self._groups: tuple[Sequence[CheckResult], ...] = ()

    @classmethod
    def deferred(
        cls, ok: bool, tolerance: float, groups: tuple[Sequence[CheckResult], ...]
    ) -> Certificate:
        """A certificate whose lines are ``groups`` chained, built on first access."""
        certificate = cls(ok, tolerance)
        certificate._checks = None
        certificate._groups = groups
        return certificate

    @property
    def checks(self) -> tuple[CheckResult, ...]:
        """Every line, in the order of the groups."""
        if self._checks is None:
            self._checks = tuple(itertools.chain.from_iterable(self._groups))
            self._groups = ()
        return self._checks

    @property
    def groups(self) -> tuple[Sequence[CheckResult], ...]:
        """The lines as groups (unbuilt :class:`Lines` stay unbuilt), for :func:`combine`."""
        return (self._checks,) if self._checks is not None else self._groups

    def failures(self) -> list[CheckResult]:
        """The checks that failed."""
        return [c for c in self.checks if not c.ok]

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Certificate):
            return NotImplemented
        return (self.ok, self.tolerance, self.checks) == (other.ok, other.tolerance, other.checks)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"Certificate(ok={self.ok!r}, tolerance={self.tolerance!r}, checks={self.checks!r})"

    def __reduce__(self) -> tuple[type[Certificate], tuple[bool, float, tuple[CheckResult, ...]]]:
        return (Certificate, (self.ok, self.tolerance, self.checks))


def combine(tolerance: float, *groups: Sequence[CheckResult]) -> Certificate:
    """Build a certificate from groups of checks (a :class:`Lines` group stays unbuilt)."""
    ok = all(map(_group_ok, groups))
    return Certificate.deferred(ok, tolerance, groups)


def finite_or_nan(x: float) -> float:
    """``x`` if finite, else NaN (the wire shows null)."""
    return x if math.isfinite(x) else float("nan")
