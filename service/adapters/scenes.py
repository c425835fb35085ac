"""Scene wire models -> :class:`solvers.arm.Scene` (waypath's shape and MoveIt's)."""

from __future__ import annotations

import numpy as np

from schemas.scenes import MoveItScene, SceneObject, WaypathScene
from solvers.arm import Scene, SceneItem, Shape, pose_matrix
from solvers.errors import InvalidInput

__all__ = ["scene_from_spec"]

_MOVEIT_TYPES = {1: "box", 2: "sphere", 3: "cylinder"}


def _quaternion(wxyz: list[float], loc: tuple[str | int, ...]) -> np.ndarray:
    q = np.asarray(wxyz, dtype=float)
    norm = float(np.linalg.norm(q))
    if abs(norm - 1.0) > 1e-6:
        raise InvalidInput(
            f"{'.'.join(map(str, loc))} has norm {norm:.9g}; a unit quaternion needs norm 1 "
            "(within 1e-6)",
            loc=loc,
        )
    return q


def _need(value: object, name: str, kind: str, loc: tuple[str | int, ...]) -> None:
    if value is None:
        raise InvalidInput(f"a {kind} needs {name}", loc=(*loc, name))


def _object(obj: SceneObject, k: int) -> SceneItem:
    loc: tuple[str | int, ...] = ("scene", "objects", k)
    pose = pose_matrix(
        np.asarray(obj.pose.position, dtype=float),
        _quaternion(obj.pose.orientation, (*loc, "pose", "orientation")),
    )
    name = f"scene.objects[{k}] ({obj.id!r})"
    if obj.type == "box":
        _need(obj.size, "size", "box", loc)
        shape = Shape("box", pose, size=np.asarray(obj.size, dtype=float), name=name)
    elif obj.type == "sphere":
        _need(obj.radius, "radius", "sphere", loc)
        shape = Shape("sphere", pose, radius=float(obj.radius or 0.0), name=name)
    elif obj.type in ("cylinder", "capsule"):
        _need(obj.radius, "radius", obj.type, loc)
        _need(obj.height, "height", obj.type, loc)
        shape = Shape(
            obj.type,
            pose,
            radius=float(obj.radius or 0.0),
            height=float(obj.height or 0.0),
            name=name,
        )
    else:
        _need(obj.vertices, "vertices", "mesh", loc)
        _need(obj.faces, "faces", "mesh", loc)
        shape = Shape(
            "mesh",
            pose,
            vertices=np.asarray(obj.vertices, dtype=float),
            faces=np.asarray(obj.faces, dtype=np.int64),
            name=name,
        )
    return SceneItem(obj.id, shape)


def _moveit(scene: MoveItScene) -> list[SceneItem]:
    out: list[SceneItem] = []
    for k, obj in enumerate(scene.collision_objects):
        loc: tuple[str | int, ...] = ("scene", "collision_objects", k)
        if len(obj.primitives) != len(obj.primitive_poses):
            raise InvalidInput(
                f"scene.collision_objects[{k}] ({obj.id!r}) has {len(obj.primitives)} primitives "
                f"and {len(obj.primitive_poses)} primitive_poses; they pair one to one",
                loc=(*loc, "primitive_poses"),
            )
        frame = np.eye(4)
        if obj.pose is not None:
            x, y, z, w = obj.pose.orientation
            frame = pose_matrix(
                np.asarray(obj.pose.position), _quaternion([w, x, y, z], (*loc, "pose"))
            )
        for j, (prim, p) in enumerate(zip(obj.primitives, obj.primitive_poses, strict=True)):
            x, y, z, w = p.orientation
            pose = frame @ pose_matrix(
                np.asarray(p.position, dtype=float),
                _quaternion([w, x, y, z], (*loc, "primitive_poses", j, "orientation")),
            )
            kind = prim.type if isinstance(prim.type, str) else _MOVEIT_TYPES[prim.type]
            dims = prim.dimensions
            need = {"box": 3, "sphere": 1, "cylinder": 2}[kind]
            if len(dims) != need:
                raise InvalidInput(
                    f"scene.collision_objects[{k}].primitives[{j}]: a {kind} has {need} "
                    f"dimensions, not {len(dims)}",
                    loc=(*loc, "primitives", j, "dimensions"),
                )
            name = f"{obj.id}[{j}]" if len(obj.primitives) > 1 else obj.id
            if kind == "box":
                shape = Shape("box", pose, size=np.asarray(dims, dtype=float), name=name)
            elif kind == "sphere":
                shape = Shape("sphere", pose, radius=dims[0], name=name)
            else:  # SolidPrimitive cylinder: [height, radius]
                shape = Shape("cylinder", pose, radius=dims[1], height=dims[0], name=name)
            out.append(SceneItem(name, shape))
    return out


def scene_from_spec(spec: WaypathScene | MoveItScene | None) -> Scene:
    """The scene in solver terms (an absent scene is empty)."""
    if spec is None:
        return Scene()
    if isinstance(spec, MoveItScene):
        items = _moveit(spec)
    else:
        items = [_object(obj, k) for k, obj in enumerate(spec.objects)]
    ids = {item.id for item in items} | {item.id.split("[", 1)[0] for item in items}
    allowed = set()
    for k, (link, name) in enumerate(spec.allowed):
        if name not in ids:
            raise InvalidInput(
                f"scene.allowed[{k}] names object {name!r}, which the scene does not have",
                loc=("scene", "allowed", k),
            )
        allowed.add((link, name))
    # an allowed pair names an object id; a MoveIt object of several primitives is id[j]
    for item in items:
        base = item.id.split("[", 1)[0]
        allowed |= {(link, item.id) for link, name in spec.allowed if name == base}
    return Scene(tuple(items), frozenset(allowed))
