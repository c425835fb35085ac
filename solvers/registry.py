"""One generic method registry, used by every family of methods (trajectories, paths, ...).

A method is one module that says what it is and registers itself::

    from solvers.trajectory.registry import TRAJECTORY_METHODS

    @TRAJECTORY_METHODS.register(
        "cubic",
        fields={"velocities", "via_velocities"},
        summary="cubic polynomials through every waypoint",
    )
    def plan_cubic(spec: TrajectorySpec) -> MotionResult:
        ...

Every list of methods elsewhere (the wire ``Literal`` checks, the per-method
field checks, the OpenAPI examples index, the method-coverage test) is derived
from :meth:`Registry.names` and :meth:`Registry.info`. A registry imports the
modules of its ``package`` on first use, so registering is all a method module
has to do.
"""

from __future__ import annotations

import importlib
import pkgutil
import threading
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Generic, TypeVar

from solvers.errors import InvalidInput

__all__ = ["MethodInfo", "Registry"]

F = TypeVar("F", bound=Callable[..., object])


@dataclass(frozen=True)
class MethodInfo(Generic[F]):
    """What a method declares about itself.

    ``fields``: the request fields this method reads beyond the family's common
    ones (a request that sets any other method-specific field is refused with a
    422 naming the field and the method); ``flags``: properties the
    infrastructure acts on (``"limit_driven"``, ``"turning_robots"``, ...);
    ``hints``: for a field the method does not read, what to do instead (said
    in that refusal, e.g. ``{"times": "use method 'lspb' for a given time"}``).
    """

    name: str
    family: str
    plan: F
    fields: frozenset[str] = field(default_factory=frozenset)
    flags: frozenset[str] = field(default_factory=frozenset)
    summary: str = ""
    hints: Mapping[str, str] = field(default_factory=dict)

    def has(self, flag: str) -> bool:
        """Whether the method declared ``flag``."""
        return flag in self.flags


class Registry(Generic[F]):
    """Name -> :class:`MethodInfo` for one family; modules of ``package`` load lazily."""

    def __init__(self, family: str, package: str) -> None:
        self.family = family
        self.package = package
        self._methods: dict[str, MethodInfo[F]] = {}
        self._loaded = False
        self._lock = threading.Lock()

    def register(
        self,
        name: str,
        *,
        fields: set[str] | frozenset[str] = frozenset(),
        flags: set[str] | frozenset[str] = frozenset(),
        summary: str = "",
        hints: Mapping[str, str] | None = None,
    ) -> Callable[[F], F]:
        """Decorator: make ``fn`` the plan function of method ``name``."""

        def wrap(fn: F) -> F:
            if name in self._methods and self._methods[name].plan is not fn:
                raise ValueError(f"{self.family} method {name!r} is registered twice")
            self._methods[name] = MethodInfo(
                name=name,
                family=self.family,
                plan=fn,
                fields=frozenset(fields),
                flags=frozenset(flags),
                summary=summary or (fn.__doc__ or "").strip().split("\n")[0],
                hints=dict(hints or {}),
            )
            return fn

        return wrap

    def load(self) -> None:
        """Import every module of the package (each registers its methods)."""
        if self._loaded:
            return
        with self._lock:
            if self._loaded:
                return
            pkg = importlib.import_module(self.package)
            for module in pkgutil.iter_modules(pkg.__path__):
                if not module.name.startswith("_"):
                    importlib.import_module(f"{self.package}.{module.name}")
            self._loaded = True

    def names(self) -> tuple[str, ...]:
        """Every registered method name, sorted."""
        self.load()
        return tuple(sorted(self._methods))

    def info(self, name: str) -> MethodInfo[F]:
        """The declaration of ``name``; :class:`InvalidInput` naming ``method`` if unknown."""
        self.load()
        try:
            return self._methods[name]
        except KeyError:
            raise InvalidInput(
                f"method = {name!r} is not a {self.family} method; choose one of "
                f"{list(self.names())}",
                loc=("method",),
                extras={"allowed": list(self.names())},
            ) from None

    def __iter__(self) -> Iterator[MethodInfo[F]]:
        self.load()
        return iter([self._methods[n] for n in sorted(self._methods)])

    def __contains__(self, name: object) -> bool:
        self.load()
        return name in self._methods
