"""An independent re-verifier of ``docs/certificate.md`` in exact rational arithmetic.

It reads an answer as the wire gives it (breakpoints, coefficients and the
certificate's checks, as dicts) and shares no code with ``solvers/``: its own
segment lookup, its own exact polynomial values (``fractions.Fraction``), its own
request scales and its own stationary points (numpy's ``polyroots``).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.polynomial import polynomial as npoly

ORDERS = {"position": 0, "velocity": 1, "acceleration": 2, "jerk": 3, "snap": 4}
BASE = 1e-9
CAP = 1e-6


@dataclass
class Report:
    """What the re-verification found: counts, the largest error seen, and problems."""

    checks: int = 0
    largest_error: float = 0.0  # largest |actual - exact| over the value and jump checks
    largest_vs_tolerance: float = 0.0  # largest |actual - exact| / tolerance
    problems: list[str] = field(default_factory=list)


def _segment(breaks: list[float], t: float) -> int:
    m = 0
    for i in range(len(breaks) - 1):
        if breaks[i] <= t:
            m = i
    return m


def _exact(coeffs: Any, m: int, j: int, d: int, tau: Fraction) -> Fraction:
    row = coeffs[m][j]
    total = Fraction(0)
    for k in range(len(row) - 1, d - 1, -1):
        total = total * tau + Fraction(row[k]) * math.perm(k, d)
    return total


def _size(coeffs: Any, m: int, j: int, d: int, tau: float) -> float:
    row = coeffs[m][j]
    return sum(abs(row[k] * math.perm(k, d)) * abs(tau) ** (k - d) for k in range(d, len(row)))


def request_scales(checks: list[dict[str, Any]], breaks: list[float], orders: int) -> list[float]:
    """``R_d`` from the certificate's own promise lines (docs/certificate.md)."""
    values: list[list[float]] = [[] for _ in range(orders)]
    times: set[float] = set()
    per_joint: dict[int, list[float]] = {}
    for c in checks:
        d = ORDERS.get(c["quantity"])
        if c["kind"] in ("boundary", "via") and d is not None:
            times.add(c["t"])
            if d < orders:
                values[d].append(abs(c["expected"]))
            if d == 0:
                per_joint.setdefault(c["joint"], []).append(c["expected"])
        elif c["kind"] == "limit" and d is not None and d < orders:
            if c["expected"] is not None and math.isfinite(c["expected"]):
                values[d].append(c["expected"])
        elif c["kind"] == "limit" and c["quantity"].startswith("position_"):
            values[0].append(abs(c["expected"]))
    distinct = sorted(times)
    gaps = [b - a for a, b in itertools.pairwise(distinct) if b > a]
    dt = min(gaps) if gaps else breaks[-1] - breaks[0]
    spread = max((max(v) - min(v) for v in per_joint.values()), default=0.0)
    scales = [max([1.0, *values[0]])]
    for d in range(1, orders):
        implied = [spread / dt**d] + [scales[e] / dt ** (d - e) for e in range(1, d)]
        scales.append(max([1.0, *values[d], *implied]))
    return scales


def _record(out: Report, err: float, tolerance: float) -> None:
    out.largest_error = max(out.largest_error, err)
    if tolerance > 0:
        out.largest_vs_tolerance = max(out.largest_vs_tolerance, err / tolerance)


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b)) + 1e-300


def _value_check(
    answer: dict[str, Any], c: dict[str, Any], scales: list[float], out: Report
) -> None:
    breaks, coeffs = answer["breakpoints"], answer["coefficients"]
    d, j, t = ORDERS[c["quantity"]], c["joint"], c["t"]
    m = _segment(breaks, t)
    tau = Fraction(t) - Fraction(breaks[m])
    exact = _exact(coeffs, m, j, d, tau)
    err = abs(Fraction(c["actual"]) - exact)
    _record(out, float(err), c["tolerance"])
    if err > Fraction(c["error"]) * (1 + 1e-9):
        out.problems.append(f"{c['kind']} {c['quantity']} j{j} t={t}: actual off by {float(err)}")
    scale = max(1.0, abs(c["expected"]), _size(coeffs, m, j, d, t - breaks[m]))
    want = min(BASE * scale, CAP * scales[d])
    if not _close(want, c["tolerance"]):
        out.problems.append(f"{c['kind']} j{j} t={t}: tolerance {c['tolerance']} != rule {want}")
    if c["ok"] and abs(exact - Fraction(c["expected"])) > Fraction(c["tolerance"]):
        out.problems.append(f"{c['kind']} j{j} t={t}: ok but exact residual exceeds tolerance")


def _jumps(
    answer: dict[str, Any], j: int, d: int, scales: list[float]
) -> list[tuple[Fraction, float]]:
    breaks, coeffs = answer["breakpoints"], answer["coefficients"]
    out = []
    for m in range(1, len(breaks) - 1):
        h = Fraction(breaks[m]) - Fraction(breaks[m - 1])
        left = _exact(coeffs, m - 1, j, d, h)
        right = _exact(coeffs, m, j, d, Fraction(0))
        scale = max(1.0, abs(float(left)), abs(float(right)), _size(coeffs, m - 1, j, d, float(h)))
        out.append((abs(left - right), min(BASE * scale, CAP * scales[d])))
    return out


def _continuity(
    answer: dict[str, Any], lines: list[dict[str, Any]], scales: list[float], out: Report
) -> None:
    j, d = lines[0]["joint"], ORDERS[lines[0]["quantity"]]
    jumps = _jumps(answer, j, d, scales)
    largest = max(jump for jump, _ in jumps)
    first = lines[0]
    err = abs(Fraction(first["actual"]) - largest)
    _record(out, float(err), first["tolerance"])
    if err > Fraction(first["error"]) * (1 + 1e-9):
        out.problems.append(
            f"continuity {first['quantity']} j{j}: largest jump off by {float(err)}"
        )
    if all(c["ok"] for c in lines):
        for m, (jump, tol) in enumerate(jumps, start=1):
            if jump > Fraction(tol) * (1 + 1e-9):
                out.problems.append(
                    f"continuity {first['quantity']} j{j} knot {m}: "
                    f"ok but jump {float(jump)} > {tol}"
                )


def _limit(answer: dict[str, Any], c: dict[str, Any], out: Report) -> None:
    breaks, coeffs = answer["breakpoints"], answer["coefficients"]
    d, j = ORDERS[c["quantity"]], c["joint"]
    best = Fraction(0)
    for m in range(len(breaks) - 1):
        h = breaks[m + 1] - breaks[m]
        row = np.array(coeffs[m][j], dtype=float)
        poly = npoly.polyder(row, d) if d else row
        taus = [Fraction(0), Fraction(breaks[m + 1]) - Fraction(breaks[m])]
        slope = npoly.polyder(poly) if poly.size > 1 else np.zeros(1)
        if np.any(slope != 0.0):
            for r in (
                npoly.polyroots(np.trim_zeros(slope, "b"))
                if np.trim_zeros(slope, "b").size > 1
                else []
            ):
                if abs(r.imag) < 1e-7 * (1 + abs(r.real)) and 0.0 < r.real < h:
                    taus.append(Fraction(float(r.real)))
        for tau in taus:
            best = max(best, abs(_exact(coeffs, m, j, d, tau)))
    if c["ok"] and best > Fraction(c["expected"]) + Fraction(c["tolerance"]):
        out.problems.append(f"limit {c['quantity']} j{j}: ok but exact {float(best)} > limit")
    if c["actual"] is not None and Fraction(c["actual"]) < best - Fraction(c["error"]) * (1 + 1e-6):
        out.problems.append(
            f"limit {c['quantity']} j{j}: actual {c['actual']} below exact {float(best)}"
        )


def reverify(answer: dict[str, Any]) -> Report:
    """Re-check every boundary, via, continuity and limit line of a wire answer."""
    out = Report()
    checks = answer["verification"]["checks"]
    k = len(answer["coefficients"][0][0])
    scales = request_scales(checks, answer["breakpoints"], max(k, 5))
    groups: dict[tuple[int, int], list[dict[str, Any]]] = {}
    for c in checks:
        if c["ok"] != (c["residual"] is not None and c["residual"] <= c["tolerance"]):
            out.problems.append(f"{c['kind']} {c['quantity']}: ok is not residual <= tolerance")
        if c["kind"] in ("boundary", "via") and c["quantity"] in ORDERS and c["actual"] is not None:
            _value_check(answer, c, scales, out)
        elif c["kind"] == "continuity" and c["actual"] is not None:
            groups.setdefault((c["joint"], ORDERS[c["quantity"]]), []).append(c)
        elif c["kind"] == "limit" and c["quantity"] in ORDERS and c["expected"] is not None:
            if c["note"] and "unbounded" in c["note"]:
                continue
            _limit(answer, c, out)
        else:
            continue
        out.checks += 1
    for lines in groups.values():
        _continuity(answer, lines, scales, out)
    return out
