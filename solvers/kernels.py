"""Compile (or load from numba's cache) every compiled kernel once per process.

A cold compile takes seconds (the grid searches and the time-optimal profiles
about 10 s each on one core); the service starts :func:`warm_up` in a
background thread at start-up so that no request waits for it. A request
that comes first compiles what it needs itself (numba serializes the two).
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable

from solvers.arm import warm_up as warm_up_arm
from solvers.certificate import warm_up as warm_up_certificate
from solvers.navigation.dstar_lite import warm_up as warm_up_navigation
from solvers.paths import warm_up as warm_up_paths
from solvers.trajectory.compiled import warm_up as warm_up_profiles
from solvers.trajectory.parts import warm_up_path_timing

__all__ = ["WARM_UP_STEPS", "start_warm_up", "warm_up", "warm_up_with_progress"]

#: The compile steps in order, named (``waypath serve`` prints a progress line per step).
WARM_UP_STEPS = (
    ("time-optimal profiles", warm_up_profiles),
    ("certificate survey", warm_up_certificate),
    ("path timing (TOPP-RA passes)", warm_up_path_timing),
    ("grid searches (A*, JPS)", warm_up_paths),
    ("arm clearance check", warm_up_arm),
    ("navigation (D* Lite, MPGAA*, ray sensor)", warm_up_navigation),
)


def warm_up() -> None:
    """Every compiled kernel, in the order of :data:`WARM_UP_STEPS`."""
    for _name, step in WARM_UP_STEPS:
        step()


def warm_up_with_progress(write: Callable[[str], object]) -> None:
    """:func:`warm_up`, writing ``  [i/n] name ... 12.3 s`` for every step as it runs."""
    for index, (name, step) in enumerate(WARM_UP_STEPS, start=1):
        write(f"  [{index}/{len(WARM_UP_STEPS)}] {name} ...")
        started = time.perf_counter()
        step()
        write(f" {time.perf_counter() - started:.1f} s\n")


def _write(text: str) -> None:
    sys.stdout.write(text)
    sys.stdout.flush()


def start_warm_up() -> threading.Thread:
    """:func:`warm_up` in a daemon thread (returned, already started)."""
    thread = threading.Thread(target=warm_up, name="waypath-numba-warm-up", daemon=True)
    thread.start()
    return thread


if __name__ == "__main__":  # `python -m solvers.kernels`: fill numba's cache before serving
    warm_up_with_progress(_write)
