"""Service settings, read from the environment (prefix ``WAYPATH_``)."""

from __future__ import annotations

from functools import lru_cache

from pydantic_settings import BaseSettings, SettingsConfigDict

__all__ = ["Settings", "get_settings"]


class Settings(BaseSettings):
    """Everything an operator may tune; defaults suit a laptop."""

    model_config = SettingsConfigDict(env_prefix="WAYPATH_", extra="ignore")

    database_url: str = "sqlite:///waypath.sqlite3"
    """Where stored trajectories and programs live (SQLite file path after ``sqlite:///``)."""
    max_body_bytes: int = 4 * 1024 * 1024
    """Largest accepted request body [bytes]."""
    max_samples: int = 200_000
    """Most samples in one answer (``duration * sample_rate``)."""
    max_concurrent_solves: int = 4
    """Planner calls running at once; more wait in the queue."""
    queue_timeout: float = 10.0
    """How long a request may wait for a free planner slot [s] before a 503."""
    solve_timeout: float = 20.0
    """Budget of one planner call [s]; back-ends get it as their time limit."""
    navigation_max_sessions: int = 64
    """Most navigation sessions stored at once; opening one more is a 413."""
    navigation_max_cells: int = 1_048_576
    """Most cells of a navigation grid (a session or a simulation)."""
    navigation_idle_timeout: float = 3600.0
    """A navigation session unused for this long [s] expires."""


@lru_cache(maxsize=1)
def get_settings() -> Settings:
    """Return the process-wide settings (cached)."""
    return Settings()
