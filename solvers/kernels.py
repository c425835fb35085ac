"""Compile (or load from numba's cache) every compiled kernel once per process.

A cold compile takes seconds (the grid searches and the time-optimal profiles
about 10 s each on one core); the service starts :func:`warm_up` in a
background thread at start-up so that no request waits for it. A request
that comes first compiles what it needs itself (numba serializes the two).
"""

from __future__ import annotations

import threading

from solvers.arm._kernel import warm_up as warm_up_arm
from solvers.paths import warm_up as warm_up_paths
from solvers.trajectory._profile_kernel import warm_up as warm_up_profiles

__all__ = ["start_warm_up", "warm_up"]


def warm_up() -> None:
    """Every compiled kernel: the time-optimal profiles, the grid searches, the arm check."""
    warm_up_profiles()
    warm_up_paths()
    warm_up_arm()


def start_warm_up() -> threading.Thread:
    """:func:`warm_up` in a daemon thread (returned, already started)."""
    thread = threading.Thread(target=warm_up, name="waypath-numba-warm-up", daemon=True)
    thread.start()
    return thread


if __name__ == "__main__":  # `python -m solvers.kernels`: fill numba's cache before serving
    warm_up()
