"""The joint-space methods: one registry, filled by :mod:`solvers.trajectory.methods`.

Each method module declares, with :meth:`Registry.register`, the request
fields it reads beyond :data:`COMMON_FIELDS` and its flags (``limit_driven``:
the method places the times itself from the limits). :func:`refuse_unused_fields`
turns a field the client set but the method does not read into a 422 naming
both, so no method ignores a field silently.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from solvers.errors import InvalidInput
from solvers.registry import Registry
from solvers.trajectory.result import MotionResult
from solvers.trajectory.spec import TrajectorySpec

__all__ = [
    "COMMON_FIELDS",
    "LIMIT_DRIVEN",
    "METHOD_FIELDS",
    "TRAJECTORY_METHODS",
    "TrajectoryMethod",
    "given_fields",
    "refuse_unused_fields",
]

TrajectoryMethod = Callable[[TrajectorySpec], MotionResult]

#: The joint-space methods (name -> plan function, fields, flags, summary).
TRAJECTORY_METHODS: Registry[TrajectoryMethod] = Registry(
    "trajectory", "solvers.trajectory.methods"
)

#: Request fields every method reads.
COMMON_FIELDS = frozenset({"method", "waypoints", "limits", "sample_rate", "strict"})

#: Request fields that only some methods read (each method declares its own among these).
METHOD_FIELDS = frozenset(
    {
        "times",
        "durations",
        "velocities",
        "accelerations",
        "via_velocities",
        "robot",
        "tool_velocities",
        "blend_acceleration",
        "sync",
        "objective",
        "min_snap",
        "pass_through",
    }
)

#: Flag of a method that places the times itself from the limits.
LIMIT_DRIVEN = "limit_driven"


#: Spec attributes (``None`` unless the request gave them) -> the request field they carry.
_OPTIONAL_ATTRIBUTES = {
    "times": "times",
    "durations": "durations",
    "velocities": "velocities",
    "accelerations": "accelerations",
    "blend_acceleration": "blend_acceleration",
    "tool": "tool_velocities",
}


def given_fields(spec: TrajectorySpec) -> frozenset[str]:
    """The request fields ``spec`` carries: ``spec.given`` and every optional array it has."""
    present = {
        name for attr, name in _OPTIONAL_ATTRIBUTES.items() if getattr(spec, attr) is not None
    }
    return frozenset(spec.given) | present


def refuse_unused_fields(method: str, given: Iterable[str]) -> None:
    """Refuse every field in ``given`` that ``method`` does not read (422 naming both)."""
    info = TRAJECTORY_METHODS.info(method)
    unused = sorted(set(given) - COMMON_FIELDS - info.fields)
    if not unused:
        return
    reads = ", ".join(sorted(info.fields)) or "none"
    first = unused[0]
    hint = info.hints.get(first)
    advice = hint if hint else "leave it out"
    raise InvalidInput(
        f"{first} is not used by method {method!r}; {advice} (the fields {method!r} reads "
        f"beyond {', '.join(sorted(COMMON_FIELDS))}: {reads})",
        loc=(first,),
        errors=[((name,), f"{name} is not used by method {method!r}") for name in unused],
        extras={"method": method, "unused_fields": unused, "fields": sorted(info.fields)},
    )
