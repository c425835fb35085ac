"""Read a URDF (through yourdfpy) into an :class:`ArmModel`.

The chain runs from ``base_link`` (default: the URDF's root) to ``tip_link``
(default: the deepest link shared by every path to a leaf, when that path
already holds every moving joint; otherwise the tip is ambiguous and must be
named). Fixed joints on the chain fold into the next joint's origin (or the
tip). Joints off the chain stay at ``fixed_joints`` values (default 0) and
their links' shapes ride on the frame of their chain ancestor. Collision
geometry: ``sphere``, ``box``, ``cylinder``, and ``mesh`` when trimesh can load
the file (``mesh_files`` maps a URDF file name to the mesh's text, e.g. OBJ or
STL in ASCII). Limits: position and velocity from each joint's ``<limit>``
(continuous joints: +-2 pi), acceleration as given.
"""

from __future__ import annotations

import io
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from solvers.arm._model import ArmModel, LinkShape
from solvers.arm._shapes import Shape
from solvers.arm._srdf import disabled_pairs
from solvers.errors import InvalidInput
from solvers.kinematics import JointChain, JointLimits, Robot, axis_rotation

__all__ = ["DEFAULT_ACCELERATION", "load_urdf"]

FloatArray = NDArray[np.float64]

#: Joint acceleration limit [rad/s^2 or m/s^2] when neither the request nor the model gives one.
DEFAULT_ACCELERATION = 5.0
_MOVING = ("revolute", "continuous", "prismatic")
_KNOWN = (*_MOVING, "fixed")


def _parse(text: str) -> Any:
    import yourdfpy

    try:
        return yourdfpy.URDF.load(
            io.BytesIO(text.encode()),
            build_scene_graph=False,
            load_meshes=False,
            load_collision_meshes=False,
        ).robot
    except Exception as exc:  # lxml/yourdfpy raise many kinds on bad XML
        raise InvalidInput(
            f"robot.urdf is not a readable URDF: {exc}", loc=("robot", "urdf")
        ) from None


def _origin(matrix: FloatArray | None) -> FloatArray:
    return np.eye(4) if matrix is None else np.asarray(matrix, dtype=float)


def _joint_motion(joint: Any, value: float) -> FloatArray:
    kind = joint.type
    axis = np.asarray(joint.axis if joint.axis is not None else [1.0, 0.0, 0.0], dtype=float)
    out = np.eye(4)
    if kind == "fixed" or value == 0.0:
        return out
    axis = axis / np.linalg.norm(axis)
    if kind == "prismatic":
        out[:3, 3] = value * axis
    else:
        out[:3, :3] = axis_rotation(axis, np.array([value]))[0]
    return out


def _mesh(geometry: Any, where: str, mesh_files: Mapping[str, str]) -> Shape:
    import trimesh

    mesh = geometry.mesh
    name = str(mesh.filename)
    text = mesh_files.get(name)
    if text is None:
        raise InvalidInput(
            f"{where}: mesh {name!r} cannot be found; give its text in robot.meshes[{name!r}] "
            "or replace it by primitives",
            loc=("robot", "urdf"),
        )
    kind = name.rsplit(".", 1)[-1].lower()
    try:
        loaded: Any = trimesh.load(io.BytesIO(text.encode()), file_type=kind, force="mesh")
    except Exception as exc:
        raise InvalidInput(
            f"{where}: mesh {name!r} is unreadable: {exc}", loc=("robot", "meshes")
        ) from None
    scale = (
        np.ones(3)
        if mesh.scale is None
        else np.broadcast_to(np.asarray(mesh.scale, dtype=np.float64), 3)
    )
    vertices = np.asarray(loaded.vertices, dtype=float) * scale
    return Shape("mesh", np.eye(4), vertices=vertices, faces=np.asarray(loaded.faces), name=where)


def _shapes_of(link: Any, mesh_files: Mapping[str, str]) -> list[Shape]:
    out: list[Shape] = []
    for k, collision in enumerate(link.collisions):
        where = f"link {link.name!r} collision {k}"
        g = collision.geometry
        pose = _origin(collision.origin)
        if g.sphere is not None:
            shape = Shape("sphere", pose, radius=float(g.sphere.radius), name=where)
        elif g.box is not None:
            shape = Shape("box", pose, size=np.asarray(g.box.size, dtype=float), name=where)
        elif g.cylinder is not None:
            shape = Shape(
                "cylinder",
                pose,
                radius=float(g.cylinder.radius),
                height=float(g.cylinder.length),
                name=where,
            )
        elif g.mesh is not None:
            mesh = _mesh(g, where, mesh_files)
            shape = Shape("mesh", pose, vertices=mesh.vertices, faces=mesh.faces, name=where)
        else:
            raise InvalidInput(f"{where} has no geometry waypath can read", loc=("robot", "urdf"))
        out.append(shape)
    return out


def _path(parents: Mapping[str, Any], base: str, tip: str) -> list[Any]:
    """Joints from ``base`` down to ``tip`` (raises when ``tip`` is not below ``base``)."""
    joints: list[Any] = []
    link = tip
    while link != base:
        joint = parents.get(link)
        if joint is None:
            raise InvalidInput(
                f"robot.tip_link {tip!r} is not below robot.base_link {base!r}",
                loc=("robot", "tip_link"),
            )
        joints.append(joint)
        link = joint.parent
    return joints[::-1]


def _infer_tip(children: Mapping[str, list[Any]], parents: Mapping[str, Any], base: str) -> str:
    leaves: list[str] = []
    stack = [base]
    while stack:
        link = stack.pop()
        below = children.get(link, [])
        if not below:
            leaves.append(link)
        stack.extend(j.child for j in below)
    paths = [_path(parents, base, leaf) for leaf in leaves]
    moving = [sum(j.type in _MOVING for j in p) for p in paths]
    common = 0
    while all(len(p) > common for p in paths) and len({id(p[common]) for p in paths}) == 1:
        common += 1
    shared = paths[0][:common]
    if sum(j.type in _MOVING for j in shared) == max(moving):
        return shared[-1].child if shared else base
    raise InvalidInput(
        f"the URDF branches into {len(leaves)} chains with moving joints ({sorted(leaves)}); "
        "name robot.tip_link",
        loc=("robot", "tip_link"),
    )


def load_urdf(
    text: str,
    *,
    srdf: str | None = None,
    base_link: str | None = None,
    tip_link: str | None = None,
    fixed_joints: Mapping[str, float] | None = None,
    mesh_files: Mapping[str, str] | None = None,
    acceleration: float = DEFAULT_ACCELERATION,
    name: str | None = None,
) -> ArmModel:
    """Build the arm model of a URDF's serial chain from ``base_link`` to ``tip_link``."""
    urdf = _parse(text)
    fixed = dict(fixed_joints or {})
    links = {link.name: link for link in urdf.links}
    parents: dict[str, Any] = {}
    children: dict[str, list[Any]] = {}
    for joint in urdf.joints:
        if joint.type not in _KNOWN:
            raise InvalidInput(
                f"joint {joint.name!r} has type {joint.type!r}; waypath reads {list(_KNOWN)}",
                loc=("robot", "urdf"),
            )
        if joint.child in parents:
            raise InvalidInput(
                f"link {joint.child!r} has two parent joints: the URDF is not a tree",
                loc=("robot", "urdf"),
            )
        parents[joint.child] = joint
        children.setdefault(joint.parent, []).append(joint)
    roots = [n for n in links if n not in parents]
    if len(roots) != 1:
        raise InvalidInput(
            f"the URDF has {len(roots)} root links {roots}; it needs one", loc=("robot", "urdf")
        )
    base = base_link or roots[0]
    for label, value in (("base_link", base), ("tip_link", tip_link)):
        if value is not None and value not in links:
            raise InvalidInput(
                f"robot.{label} {value!r} is not a link of the URDF", loc=("robot", label)
            )
    tip = tip_link or _infer_tip(children, parents, base)
    path = _path(parents, base, tip)
    moving = [j for j in path if j.type in _MOVING]
    if not moving:
        raise InvalidInput(
            f"the chain {base!r} -> {tip!r} has no moving joint", loc=("robot", "urdf")
        )
    for key in fixed:
        if key not in {j.name for j in urdf.joints}:
            raise InvalidInput(
                f"robot.fixed_joints names no joint {key!r}", loc=("robot", "fixed_joints", key)
            )
        if key in {j.name for j in moving}:
            raise InvalidInput(
                f"robot.fixed_joints[{key!r}] is a joint of the chain; it cannot be held",
                loc=("robot", "fixed_joints", key),
            )
    origins, axes, prismatic, lower, upper, velocity = [], [], [], [], [], []
    pending = np.eye(4)
    frame_of: dict[str, tuple[int, FloatArray]] = {base: (0, np.eye(4))}
    for joint in path:
        pending = pending @ _origin(joint.origin)
        if joint.type == "fixed":
            frame, offset = frame_of[joint.parent]
            frame_of[joint.child] = (frame, offset @ _origin(joint.origin))
            continue
        axis = np.asarray(joint.axis if joint.axis is not None else [1.0, 0.0, 0.0], dtype=float)
        origins.append(pending)
        axes.append(axis / np.linalg.norm(axis))
        prismatic.append(joint.type == "prismatic")
        limit = joint.limit
        if (
            joint.type == "continuous"
            or limit is None
            or limit.lower is None
            or limit.upper is None
        ):
            if joint.type == "prismatic":
                raise InvalidInput(
                    f"prismatic joint {joint.name!r} needs <limit lower upper>",
                    loc=("robot", "urdf"),
                )
            lo, hi = -2 * math.pi, 2 * math.pi
        else:
            lo, hi = float(limit.lower), float(limit.upper)
        lower.append(lo)
        upper.append(hi)
        vel = None if limit is None else limit.velocity
        velocity.append(float(vel) if vel else 1.0)
        frame_of[joint.child] = (len(origins), np.eye(4))
        pending = np.eye(4)
    on_chain = set(frame_of)
    # links off the chain: ride on their nearest chain ancestor
    stack = [link for link in on_chain]
    while stack:
        link = stack.pop()
        for joint in children.get(link, []):
            if joint.child in frame_of:
                continue
            frame, offset = frame_of[link]
            value = float(fixed.get(joint.name, 0.0))
            frame_of[joint.child] = (
                frame,
                offset @ _origin(joint.origin) @ _joint_motion(joint, value),
            )
            stack.append(joint.child)
    chain = JointChain(np.stack(origins), np.stack(axes), tuple(prismatic), pending)
    dof = len(origins)
    limits = JointLimits(
        np.array(lower), np.array(upper), np.array(velocity), np.full(dof, acceleration)
    )
    robot = Robot(name or str(urdf.name), (), limits, chain=chain)
    shapes: list[LinkShape] = []
    for link_name, (frame, offset) in frame_of.items():
        for shape in _shapes_of(links[link_name], mesh_files or {}):
            placed = Shape(
                shape.kind,
                offset @ shape.pose,
                radius=shape.radius,
                height=shape.height,
                size=shape.size,
                vertices=shape.vertices,
                faces=shape.faces,
                name=shape.name,
            )
            shapes.append(LinkShape(link_name, frame, placed))
    if not shapes:
        raise InvalidInput("the URDF's chain has no collision geometry", loc=("robot", "urdf"))
    disabled = disabled_pairs(srdf) if srdf else frozenset()
    adjacent = {frozenset((str(j.parent), str(j.child))) for j in urdf.joints}
    pairs = []
    for a in range(len(shapes)):
        for b in range(a + 1, len(shapes)):
            la, lb = shapes[a], shapes[b]
            pair = frozenset((la.link, lb.link))
            if la.link == lb.link or la.frame == lb.frame or pair in disabled or pair in adjacent:
                continue
            pairs.append((a, b))
    joint_names = tuple(str(j.name) for j in moving)
    return ArmModel(robot, joint_names, base, tip, tuple(shapes), tuple(pairs), disabled)
