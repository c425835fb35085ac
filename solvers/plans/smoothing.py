"""Path smoothing as a constrained optimization (a QP solved by OSQP).

Given a collision-free polyline ``p^0_0 .. p^0_n`` (start and goal fixed), find
points ``p_i`` that minimize the discrete bending energy plus a small pull
towards the original path::

    min  sum_i |p_(i-1) - 2 p_i + p_(i+1)|^2  +  w sum_i |p_i - p^0_i|^2
    s.t. |p_i - p^0_i|_inf <= r_i / sqrt(2),   p_0 = p^0_0,  p_n = p^0_n

where ``r_i`` is the free radius at ``p^0_i`` (its distance to the nearest
configuration-space obstacle, less a margin), so every smoothed point stays in
free space. The straight pieces between smoothed points are then checked; where
one is not free, the radii of its two ends are halved and the QP solved again;
a point halved three times is pinned to the original, collision-free path
(radius 0: a piece that touches an obstacle tangentially stays not free for
any smaller radius of a neighbour), so the loop ends with a free polyline after
a bounded number of rounds.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from solvers.backends.qp import QuadraticProgram, solve_qp
from solvers.errors import SolverFailed

__all__ = ["SmoothingResult", "densify", "simplify_polyline", "smooth_polyline"]

FloatArray = NDArray[np.float64]

#: Halvings of a point's radius after which it is pinned to the original path.
_PIN_AFTER = 3


@dataclass(frozen=True)
class SmoothingResult:
    """The smoothed polyline and how it was found."""

    points: FloatArray
    rounds: int
    pinned: int
    solver_status: str


def densify(path: FloatArray, max_spacing: float) -> FloatArray:
    """Insert points so that no straight piece is longer than ``max_spacing`` [m]."""
    out = [path[0]]
    for a, b in itertools.pairwise(path):
        pieces = max(1, math.ceil(float(np.linalg.norm(b - a)) / max_spacing))
        for k in range(1, pieces + 1):
            out.append(a + (b - a) * (k / pieces))
    return np.asarray(out)


def _qp(original: FloatArray, radius: FloatArray, weight: float) -> QuadraticProgram:
    n, dim = original.shape
    # second differences, one row per interior point, for each coordinate
    rows = n - 2
    d2 = sp.diags([np.ones(rows), -2.0 * np.ones(rows), np.ones(rows)], [0, 1, 2], shape=(rows, n))
    block = (d2.T @ d2 + weight * sp.eye(n)).tocsc()
    hessian = sp.block_diag([block] * dim, format="csc") * 2.0
    linear = np.concatenate([-2.0 * weight * original[:, k] for k in range(dim)])
    half = radius / math.sqrt(2.0)
    lb = np.concatenate([original[:, k] - half for k in range(dim)])
    ub = np.concatenate([original[:, k] + half for k in range(dim)])
    return QuadraticProgram(hessian, linear, lb=lb, ub=ub)


def smooth_polyline(
    path: FloatArray,
    free_radius: Callable[[FloatArray], FloatArray],
    pieces_free: Callable[[FloatArray], NDArray[np.bool_]],
    *,
    max_spacing: float,
    margin: float,
    weight: float = 0.05,
    max_rounds: int = 12,
    time_limit: float = 5.0,
) -> SmoothingResult:
    """Smooth a free polyline (n x 2) within its free corridor; start and goal stay exact.

    ``free_radius(points)`` gives each point's distance to the nearest
    C-space obstacle [m]; ``pieces_free(points)`` says for each straight piece
    of a polyline whether it is free. ``margin`` [m] is kept from the
    corridor's edge.
    """
    original = densify(np.asarray(path, dtype=float), max_spacing)
    n = original.shape[0]
    if n <= 2:
        return SmoothingResult(original, 0, 0, "nothing to smooth")
    radius = np.maximum(np.asarray(free_radius(original), dtype=float) - margin, 0.0)
    radius[[0, -1]] = 0.0
    halved = np.zeros(n, dtype=np.int64)
    status = "not solved"
    for rounds in range(1, max_rounds + 1):
        result = solve_qp(_qp(original, radius, weight), time_limit=time_limit, eps=1e-7)
        if not result.found or result.x is None:
            raise SolverFailed(f"path smoothing QP failed: {result.raw_status}")
        status = result.raw_status
        points = result.x.reshape(original.shape[1], n).T.copy()
        points[0], points[-1] = original[0], original[-1]
        # stay inside the boxes exactly (OSQP meets bounds to its tolerance only)
        half = radius[:, None] / math.sqrt(2.0)
        points = np.clip(points, original - half, original + half)
        bad = np.flatnonzero(~np.asarray(pieces_free(points), dtype=bool))
        if bad.size == 0:
            return SmoothingResult(points, rounds, int(np.sum(radius == 0.0)) - 2, status)
        ends = np.union1d(bad, bad + 1)
        halved[ends] += 1
        radius[ends] *= 0.5
        radius[halved >= _PIN_AFTER] = 0.0  # halved thrice and still not free: pin it
        if rounds == max_rounds - 1:
            radius[:] = 0.0  # last round: the original path itself, known to be free
    return SmoothingResult(original, max_rounds, n - 2, status)


def simplify_polyline(points: FloatArray, tolerance: FloatArray) -> FloatArray:
    """Fewer vertices: each dropped point lies within its ``tolerance`` [m] of the new piece.

    Greedy from the start: a piece from kept vertex ``i`` reaches the farthest
    ``j`` such that every point ``i < k < j`` is within ``tolerance[k]`` of the
    segment ``points[i] points[j]``. Ends are kept exactly. Timing a smooth
    path through far fewer waypoints costs far less; its clearance is proven
    afterwards like any other.
    """
    pts = np.asarray(points, dtype=float)
    n = pts.shape[0]
    if n <= 2:
        return pts
    keep = [0]
    i = 0
    while i < n - 1:
        lo, hi, step = i + 1, n - 1, 1  # lo: a verified end; gallop, then bisect
        while lo < hi:
            probe = min(hi, lo + step)
            if not _within(pts, tolerance, i, probe):
                hi = probe - 1
                break
            lo, step = probe, 2 * step
        while lo < hi:
            probe = (lo + hi + 1) // 2
            if _within(pts, tolerance, i, probe):
                lo = probe
            else:
                hi = probe - 1
        keep.append(lo)
        i = lo
    return pts[keep]


def _within(pts: FloatArray, tolerance: FloatArray, i: int, j: int) -> bool:
    """Whether every point strictly between ``i`` and ``j`` is within its tolerance of ``i j``."""
    if j <= i + 1:
        return True
    a, b = pts[i], pts[j]
    inner = pts[i + 1 : j]
    d = b - a
    length2 = float(d @ d)
    t = np.clip((inner - a) @ d / length2, 0.0, 1.0) if length2 > 0.0 else np.zeros(len(inner))
    gap = np.linalg.norm(inner - (a + t[:, None] * d), axis=1)
    return bool(np.all(gap <= tolerance[i + 1 : j]))
