"""The path method registry: one module per method under :mod:`solvers.paths.methods`.

A path method is a function ``plan(problem, cspace, budget) -> PlannedPath`` in
its own module, registered with what it reads and what it can do::

    from solvers.paths.registry import PATH_METHODS, USES_RESOLUTION

    @PATH_METHODS.register(
        "quadtree", fields={"resolution"}, flags={USES_RESOLUTION}, summary="..."
    )
    def plan_quadtree(problem, cspace, budget) -> PlannedPath:
        ...

``fields`` names the request fields of :data:`METHOD_FIELDS` the method reads,
and each of its settings in ``options`` as ``"options.<name>"``. Every other
field of a path request (``bounds``, ``obstacles``, ``occupancy``, ``robot``,
``start``, ``goal``, ``clearance``, ``time_budget``, ``debug``, ``strict``, and
``/v1/plans``' ``limits``, ``sample_rate``, ``smooth``) applies to every method.
:func:`check_fields` refuses a request that sets a field its method does not
read, naming the field and the method; the wire ``Literal`` of method names,
the OpenAPI descriptions and the method-coverage test derive from this registry.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

from solvers.errors import InvalidInput
from solvers.registry import MethodInfo, Registry

if TYPE_CHECKING:
    from solvers.budget import Budget
    from solvers.paths.cspace import ConfigurationSpace
    from solvers.paths.problem import PathProblem, PlannedPath

__all__ = [
    "GRID_OPTIONS",
    "METHOD_FIELDS",
    "NUMBA_KERNELS",
    "PATH_METHODS",
    "TURNING_AS_DISC",
    "TURNING_ROBOTS",
    "USES_RESOLUTION",
    "PathMethod",
    "check_fields",
    "describe_method",
    "describe_methods",
    "fields_text",
    "option_names",
]

PathMethod = Callable[["PathProblem", "ConfigurationSpace", "Budget"], "PlannedPath"]

#: Every registered path method (modules of :mod:`solvers.paths.methods` load on first use).
PATH_METHODS: Registry[PathMethod] = Registry("path", "solvers.paths.methods")

#: Request fields that only some methods read (with ``options.<name>`` for each setting).
METHOD_FIELDS = (
    "resolution",
    "connectivity",
    "corner_cutting",
    "theta_slices",
    "costs",
    "options",
)

#: Flag: plans a rod or rectangle in (x, y, theta) itself.
TURNING_ROBOTS = "turning_robots"
#: Flag: plans a turning rod or rectangle as its enclosing disc (heading interpolated).
TURNING_AS_DISC = "turning_as_disc"
#: Flag: works on cells whose size is ``resolution``.
USES_RESOLUTION = "uses_resolution"
#: Flag: reads the grid move set (``connectivity``, ``corner_cutting``).
GRID_OPTIONS = "grid_options"
#: Flag: runs compiled (numba) kernels, warmed up before the request's budget starts.
NUMBA_KERNELS = "numba_kernels"


def option_names(info: MethodInfo[PathMethod]) -> list[str]:
    """The names of ``options`` that method ``info`` reads, sorted."""
    return sorted(f.split(".", 1)[1] for f in info.fields if f.startswith("options."))


def fields_text(info: MethodInfo[PathMethod]) -> str:
    """Human list of the method-specific fields ``info`` reads (``"none"`` if none)."""
    names = [f for f in METHOD_FIELDS if f in info.fields]
    options = option_names(info)
    if options:
        names.append(f"options ({', '.join(options)})")
    return ", ".join(names) if names else "none"


def check_fields(method: str, given: Iterable[str], options: Iterable[str] = ()) -> None:
    """Refuse a field of :data:`METHOD_FIELDS` (or an option) that ``method`` does not read.

    ``given``: the request's explicitly set fields; ``options``: the names set
    in its ``options``. Raises :class:`InvalidInput` with ``loc`` the field.
    """
    info = PATH_METHODS.info(method)
    for name in METHOD_FIELDS:
        if name == "options" or name not in given or name in info.fields:
            continue
        raise InvalidInput(
            f"{name} is not read by method {method!r}; its method-specific fields are: "
            f"{fields_text(info)}. Leave {name} out",
            loc=(name,),
            extras={"method": method, "field": name},
        )
    for option in sorted(options):
        if f"options.{option}" in info.fields:
            continue
        known = option_names(info)
        settings = ", ".join(known) if known else "none"
        raise InvalidInput(
            f"options.{option} is not a setting of method {method!r} (its options: {settings})",
            loc=("options", option),
            extras={"method": method, "field": f"options.{option}"},
        )


def _turning_text(info: MethodInfo[PathMethod]) -> str:
    if info.has(TURNING_ROBOTS):
        return "plans a turning rod or rectangle in (x, y, theta)"
    if info.has(TURNING_AS_DISC):
        return "plans a turning rod or rectangle as its enclosing disc"
    return "translating robots only"


def describe_method(name: str) -> str:
    """One paragraph on method ``name``: what it does, the fields it reads, its robots."""
    info = PATH_METHODS.info(name)
    return (
        f"`{name}`: {info.summary}. Method-specific fields: {fields_text(info)}; "
        f"{_turning_text(info)}."
    )


def describe_methods() -> str:
    """Markdown list of every method (for the OpenAPI document), from the registry."""
    lines = [
        "Fields that only some methods read: "
        + ", ".join(f"`{f}`" for f in METHOD_FIELDS)
        + ". Setting one (or an `options` entry) that the chosen method does not read is "
        "a 422 `validation` problem naming the field and the method.",
        "",
    ]
    lines += [f"- {describe_method(info.name)}" for info in PATH_METHODS]
    return "\n".join(lines)
