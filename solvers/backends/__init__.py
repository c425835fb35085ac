"""Numeric back-ends, each wrapped once, each mapped to :class:`SolveResult`."""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from functools import lru_cache
from importlib import metadata

from solvers.backends._result import SolveResult, SolveStatus

__all__ = ["BackendInfo", "SolveResult", "SolveStatus", "available_backends"]


@dataclass(frozen=True)
class BackendInfo:
    """A back-end package: is it importable, which version, what it is used for."""

    name: str
    available: bool
    version: str | None
    role: str
    required: bool


_BACKENDS = [
    ("osqp", "osqp", "quadratic programs with inequality limits (through qpsolvers)", True),
    ("qpsolvers", "qpsolvers", "unified QP interface in front of OSQP", True),
    ("casadi", "casadi", "nonlinear programs with IPOPT (time-optimal, IK)", True),
    ("python-fcl", "fcl", "collision and distance queries", True),
    ("shapely", "shapely", "planar geometry", True),
    ("scipy", "scipy", "sparse exact (KKT) solves, HiGHS linear programs, graph search", True),
    ("numpy", "numpy", "arrays and polynomial roots", True),
]


@lru_cache(maxsize=1)
def available_backends() -> tuple[BackendInfo, ...]:
    """Probe every back-end once per process."""
    out = []
    for dist, module, role, required in _BACKENDS:
        try:
            importlib.import_module(module)
            ok = True
        except ImportError:
            ok = False
        try:
            version: str | None = metadata.version(dist)
        except metadata.PackageNotFoundError:
            version = None
        out.append(BackendInfo(dist, ok, version if ok else None, role, required))
    return tuple(out)
