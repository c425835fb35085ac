"""What a motion answer promises: the inputs of its certificate.

A method states its promises from the *request* (waypoint positions at their
times, boundary velocities, the limits asked for), never from its own solution;
the certificate then measures the returned coefficients against them.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Literal, NamedTuple, overload

import numpy as np
from numpy.typing import NDArray

__all__ = ["BoundaryCondition", "BoundaryTable", "FeasibilityCondition", "Promises", "ViaPoint"]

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


class BoundaryTable(Sequence[BoundaryCondition]):
    """Many boundary conditions as columns; each row a :class:`BoundaryCondition` on demand.

    A closed form states dozens of conditions at once: its columns are built in
    a few array operations and the certificate reads them as arrays, so no
    tuple per row is made unless someone iterates. ``times``, ``values``
    (float) and ``joints``, ``derivatives`` (int) are (n,) arrays, ``notes`` a
    list of n entries.
    """

    __slots__ = ("_rows", "derivatives", "joints", "notes", "times", "values")

    def __init__(
        self,
        times: NDArray[np.float64],
        joints: NDArray[np.int64],
        derivatives: NDArray[np.int64],
        values: NDArray[np.float64],
        notes: list[str | None],
    ) -> None:
        self.times = np.asarray(times, dtype=float)
        self.joints = np.asarray(joints, dtype=np.int64)
        self.derivatives = np.asarray(derivatives, dtype=np.int64)
        self.values = np.asarray(values, dtype=float)
        self.notes = notes
        if (
            not (
                self.times.shape == self.joints.shape == self.derivatives.shape == self.values.shape
            )
            or len(notes) != self.times.size
        ):
            raise ValueError("boundary columns must have one entry per condition")
        self._rows: list[BoundaryCondition] | None = None

    def rows(self) -> list[BoundaryCondition]:
        """Every condition as a :class:`BoundaryCondition` (built once)."""
        if self._rows is None:
            self._rows = list(
                map(
                    BoundaryCondition._make,
                    zip(
                        self.times.tolist(),
                        self.joints.tolist(),
                        self.derivatives.tolist(),
                        self.values.tolist(),
                        self.notes,
                        strict=True,
                    ),
                )
            )
        return self._rows

    def __len__(self) -> int:
        return int(self.times.size)

    @overload
    def __getitem__(self, index: int) -> BoundaryCondition: ...

    @overload
    def __getitem__(self, index: slice) -> list[BoundaryCondition]: ...

    def __getitem__(self, index: int | slice) -> BoundaryCondition | list[BoundaryCondition]:
        return self.rows()[index]

    def __iter__(self) -> Iterator[BoundaryCondition]:
        return iter(self.rows())

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Sequence):
            return NotImplemented
        return self.rows() == list(other)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"BoundaryTable({self.rows()!r})"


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

    boundary: Sequence[BoundaryCondition] = field(default_factory=list)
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
