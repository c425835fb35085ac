"""The compiled two-state profile kernel and the path parametrization, for other packages.

The warm-up (:mod:`solvers.kernels`) and the benchmarks (``bench/``) use these;
the modules behind them (``_profile_kernel.py``, ``_path_timing.py``) are this
package's own. Importing this module loads numba (the kernel compiles on its
first call, or loads from numba's cache).
"""

from solvers.trajectory._path_timing import geometric_path
from solvers.trajectory._profile_kernel import (
    NONE,
    SLOWEST,
    plan_states,
    plan_two_state,
    warm_up,
)

__all__ = ["NONE", "SLOWEST", "geometric_path", "plan_states", "plan_two_state", "warm_up"]
