"""One module per joint-space method; each registers itself in ``TRAJECTORY_METHODS``.

A method module declares its name, the request fields it reads (beyond
:data:`solvers.trajectory.registry.COMMON_FIELDS`), its flags and its plan
function ``(TrajectorySpec) -> MotionResult``; the numerics live in the math
module it calls (``solvers/trajectory/<name>.py``, ``polynomial.py``).
:data:`solvers.trajectory.registry.TRAJECTORY_METHODS` imports every module
here on first use. See "How to add a method" in ``docs/architecture.md``.
"""
