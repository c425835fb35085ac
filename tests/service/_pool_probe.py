"""A planner that says whether its process has the numba kernels compiled (warm-up test)."""

from __future__ import annotations

from solvers.certificate import _tables
from solvers.paths import _astar
from solvers.trajectory import _profile_kernel


def kernels_ready() -> tuple[bool, bool, bool, bool]:
    return (
        _astar._WARM.is_set(),
        bool(_profile_kernel.plan_two_state.signatures),
        bool(_profile_kernel.solve_two_state.signatures),
        bool(_tables.survey.signatures),
    )
