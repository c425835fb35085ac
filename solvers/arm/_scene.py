"""A collision scene: shapes with ids in the robot's base frame, and allowed contacts."""

from __future__ import annotations

from dataclasses import dataclass, field

from solvers.arm._shapes import Shape
from solvers.errors import InvalidInput

__all__ = ["Scene", "SceneObject"]


@dataclass(frozen=True, eq=False)
class SceneObject:
    """One obstacle: its ``id`` and its shape (pose in the robot's base frame)."""

    id: str
    shape: Shape


@dataclass(frozen=True, eq=False)
class Scene:
    """Obstacles and the (link, object id) pairs allowed to touch."""

    objects: tuple[SceneObject, ...] = ()
    allowed: frozenset[tuple[str, str]] = field(default_factory=frozenset)

    def __post_init__(self) -> None:
        seen: set[str] = set()
        for k, obj in enumerate(self.objects):
            if obj.id in seen:
                raise InvalidInput(
                    f"scene.objects[{k}].id = {obj.id!r} is used twice; ids must be unique",
                    loc=("scene", "objects", k, "id"),
                )
            seen.add(obj.id)

    def name(self, index: int) -> str:
        """The id of object ``index``."""
        return self.objects[index].id
