"""What a motion answer promises: the inputs of its certificate.

A method states its promises from the *request* (waypoint positions at their
times, boundary velocities, the limits asked for), never from its own solution;
the certificate then measures the returned coefficients against them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import NDArray

__all__ = ["BoundaryCondition", "FeasibilityCondition", "Promises", "ViaPoint"]

QUANTITIES = ("position", "velocity", "acceleration", "jerk", "snap")


class BoundaryCondition(NamedTuple):
    """``d^derivative q_joint / dt^derivative (time) == value`` (set by the request).

    A named tuple, not a dataclass: a two-state plan makes dozens of them and a
    tuple is built in a third of the time.
    """

    time: float
    joint: int
    derivative: int
    value: float
    note: str | None = None


@dataclass(frozen=True)
class ViaPoint:
    """``q_joint(time) == value``: a waypoint the motion must pass."""

    time: float
    joint: int
    value: float


@dataclass(frozen=True)
class FeasibilityCondition:
    """A scalar condition of the method, e.g. ``acc >= 4 |dq| / t^2`` for LSPB.

    ``relation`` says how ``actual`` must compare with ``required``.
    """

    quantity: str
    required: float
    actual: float
    relation: Literal[">=", "<=", "=="]
    joint: int | None = None
    segment: int | None = None
    note: str | None = None


@dataclass(frozen=True)
class Promises:
    """Everything the certificate of one answer checks.

    ``continuity_order``: derivatives 0..k are continuous at interior
    breakpoints (-1: nothing promised). ``limits[d]``: per-joint bound on
    ``|d^d q / dt^d|`` over the whole motion (``inf`` = no bound on that joint).
    """

    boundary: list[BoundaryCondition] = field(default_factory=list)
    vias: list[ViaPoint] = field(default_factory=list)
    continuity_order: int = -1
    limits: dict[int, NDArray[np.float64]] = field(default_factory=dict)
    feasibility: list[FeasibilityCondition] = field(default_factory=list)
    position_bounds: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None

    @staticmethod
    def quantity(derivative: int) -> str:
        """Name of a derivative order on the wire."""
        return (
            QUANTITIES[derivative] if derivative < len(QUANTITIES) else f"derivative_{derivative}"
        )
