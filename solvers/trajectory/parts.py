"""Building blocks of this package that other packages build on.

``solvers.plans`` times a geometric path with the TOPP-RA passes and proves it
with Bernstein ranges; ``solvers.kernels`` warms the passes up. The modules
behind these names (``_path_timing.py``, ``_profiles.py``, ``_bernstein.py``)
stay this package's own (``tests/test_public_imports.py``).
"""

from solvers.trajectory._bernstein import bernstein_matrix
from solvers.trajectory._path_timing import DEFAULT_INTERVALS, stretched, time_optimal_path
from solvers.trajectory._path_timing import warm_up as warm_up_path_timing
from solvers.trajectory._profiles import Limits1D

__all__ = [
    "DEFAULT_INTERVALS",
    "Limits1D",
    "bernstein_matrix",
    "stretched",
    "time_optimal_path",
    "warm_up_path_timing",
]
