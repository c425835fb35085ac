"""The one exception family of the numeric core.

Every failure a caller can act on is a subclass of :class:`WaypathError` that
carries its evidence: where in the input (``loc``), a human sentence naming the
quantity, the value and the limit (``detail``), and machine-readable extension
members (``extras``, e.g. the smallest feasible acceleration). The service maps
each subclass to exactly one RFC 9457 problem type in ``service/errors.py``;
the numeric core never knows about HTTP.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

__all__ = [
    "GoalInCollision",
    "Infeasible",
    "InvalidInput",
    "NoPath",
    "SolverFailed",
    "SolverTimeout",
    "StartInCollision",
    "TooLarge",
    "VerificationFailed",
    "WaypathError",
]

Loc = tuple[str | int, ...]


class WaypathError(Exception):
    """Base of every error the planners raise on purpose."""

    def __init__(
        self,
        detail: str,
        *,
        loc: Sequence[str | int] = (),
        extras: Mapping[str, object] | None = None,
        errors: Sequence[tuple[Loc, str]] | None = None,
    ) -> None:
        super().__init__(detail)
        self.detail = detail
        self.loc: Loc = tuple(loc)
        self.extras: dict[str, object] = dict(extras or {})
        self.errors: list[tuple[Loc, str]] = (
            list(errors) if errors is not None else [(self.loc, detail)]
        )


class InvalidInput(WaypathError):
    """The request is well-formed JSON but inconsistent (ragged arrays, bad times, ...)."""


class Infeasible(WaypathError):
    """The request asks for something the limits or the geometry do not allow."""


class NoPath(WaypathError):
    """No collision-free path exists (or none was found within the budget)."""


class StartInCollision(WaypathError):
    """The start configuration touches an obstacle."""


class GoalInCollision(WaypathError):
    """The goal configuration touches an obstacle."""


class SolverTimeout(WaypathError):
    """A back-end or search ran out of its time or iteration budget."""


class SolverFailed(WaypathError):
    """A back-end reported a failure that is neither infeasibility nor a timeout."""


class TooLarge(WaypathError):
    """The request exceeds a size cap (samples, cells, vertices, ...)."""


class VerificationFailed(WaypathError):
    """The answer failed its own certificate; it is never returned as a success."""
