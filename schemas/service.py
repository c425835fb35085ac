"""Wire models of the service endpoints (health, solver list)."""

from __future__ import annotations

from pydantic import Field

from schemas._base import ResponseModel

__all__ = ["Health", "SolverInfo", "SolverList"]


class Health(ResponseModel):
    """Answer of ``/livez`` and ``/readyz``."""

    status: str
    missing: list[str] = Field(default_factory=list)


class SolverInfo(ResponseModel):
    """One numeric back-end."""

    name: str
    available: bool
    version: str | None
    role: str
    required: bool


class SolverList(ResponseModel):
    """Answer of ``/v1/solvers``."""

    solvers: list[SolverInfo]
