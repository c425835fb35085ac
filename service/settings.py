"""Service settings, read from the environment (prefix ``WAYPATH_``)."""

from __future__ import annotations

from functools import lru_cache
from typing import Literal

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
    max_answer_bytes: int = 32 * 1024 * 1024
    """Largest answer [bytes of JSON, estimated before sampling at 25 bytes a number]; a 413."""
    planner_workers: int = 0
    """Planner processes, and planner calls running at once (0: the number of cores)."""
    worker_memory_mb: int = 4096
    """Address-space cap of each planner process [MiB] (0: none); past it a call fails."""
    deadline_grace: float = 0.2
    """How long past its deadline a planner call may run before its worker is killed [s]."""
    drain_timeout: float = 10.0
    """On shutdown, how long running planner calls may finish before they are killed [s]."""
    api_keys: str | None = None
    """API keys: JSON ``[{"name", "sha256", "scopes": ["plan", "store", "admin"]}]``."""
    api_keys_file: str | None = None
    """A file holding the same JSON as ``api_keys`` (read at start-up)."""
    auth: Literal["keys", "none"] = "keys"
    """``none``: serve without keys even beyond loopback (on purpose, e.g. behind a gateway)."""
    bind_host: str | None = None
    """The address the server listens on, when not uvicorn's ``--host`` (the key rule uses it)."""
    allowed_hosts: list[str] = []
    """``Host`` header values accepted (``*.example.com`` allowed); empty: see docs/service.md."""
    cors_origins: list[str] = []
    """Origins allowed by CORS; empty: CORS off (no cross-origin browser access)."""
    max_json_depth: int = 32
    """Deepest nesting of arrays and objects in a JSON body; deeper is a 422."""
    body_timeout: float = 30.0
    """Longest wait for the next piece of a request body [s]; past it a 408."""
    log_level: str = "INFO"
    """Level of the JSON log lines on stderr (``DEBUG``, ``INFO``, ``WARNING``, ...)."""
    test_faults: bool = False
    """Test-only: mount ``POST /v1/_faults/{kind}`` (planners that hang, exit or crash)."""
    queue_timeout: float = 10.0
    """How long a request may wait for a free planner slot [s] before a 503."""
    max_stored_trajectories: int = 100_000
    """Most stored answers at once (``?store=true``); past it a store is a 413."""
    max_stored_answer_bytes: int = 32 * 1024 * 1024
    """Largest answer that may be stored [bytes of JSON]; a larger one is a 413."""
    retention_days: float = 30.0
    """Stored answers older than this are deleted [days] (0: kept until deleted)."""
    navigation_ttl: float = 86_400.0
    """Navigation sessions not updated for this long are deleted [s]."""
    solve_timeout: float = 20.0
    """Budget of one planner call [s]; back-ends get it as their time limit."""
    max_streams: int = 64
    """Most setpoint streams served at once (per host with ``streams_dir``); one more is a 503."""
    streams_dir: str | None = None
    """Folder of the host's stream slots, shared by its workers (default: beside
    ``PROMETHEUS_MULTIPROC_DIR`` when set, else each process counts its own)."""
    header_timeout: float = 10.0
    """Longest wait for a request's complete headers [s] (``service.guards_protocol``)."""
    inline_max_numbers: int = 3000
    """Two-waypoint closed-form requests (linear, cubic, quintic with times) whose answer has
    at most this many sample numbers are planned in the server process, without the hop to a
    planner process (0: every call goes to the pool); see docs/service.md."""
    max_work_per_second: float = 50_000.0
    """Cap on a request's estimated work per second of its budget (0: none); see docs/service.md."""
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
