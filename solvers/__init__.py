"""waypath numeric core: formulations, planners and certificates.

Pure Python + numpy/scipy/casadi/osqp/fcl/shapely; never imports FastAPI or
the wire schemas. Sub-packages offer their own ``__all__``.
"""

from solvers.errors import (
    GoalInCollision,
    Infeasible,
    InvalidInput,
    NoPath,
    SolverFailed,
    SolverTimeout,
    StartInCollision,
    TooLarge,
    VerificationFailed,
    WaypathError,
)

__all__ = [
    "GoalInCollision",
    "Infeasible",
    "InvalidInput",
    "NoPath",
    "SolverFailed",
    "SolverTimeout",
    "StartInCollision",
    "TooLarge",
    "VerificationFailed",
    "WaypathError",
]
