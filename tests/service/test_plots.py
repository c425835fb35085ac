"""service.plots: C-space obstacles (Minkowski sums) against unions of boxes, path and arm views.

Oracle for the sums: a box grown by an axis-aligned rectangle (or a rod along an
axis) is the box widened by the half sizes; a non-convex or holed obstacle built
from boxes grows into the union of its boxes' grown boxes.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely import affinity
from shapely.geometry import box
from shapely.ops import unary_union

from service import plots
from solvers.arm import arm_preset
from solvers.kinematics import preset

RECTANGLE = {"shape": "rectangle", "length": 1.0, "width": 0.4}


def _same(a: object, b: object) -> None:
    assert a.symmetric_difference(b).area < 1e-9  # type: ignore[attr-defined]


@pytest.mark.parametrize("heading", [0.0, math.pi / 2, math.pi, -math.pi / 2])
def test_box_plus_rectangle_is_the_box_widened(heading: float) -> None:
    grown = plots.minkowski(box(0, 0, 2, 1), plots._robot_body(RECTANGLE, heading))  # type: ignore[arg-type]
    wide, narrow = (0.5, 0.2) if abs(math.cos(heading)) > 0.5 else (0.2, 0.5)
    _same(grown, box(-wide, -narrow, 2 + wide, 1 + narrow))


def test_rod_across_a_box_and_a_turned_rectangle() -> None:
    rod = plots._robot_body({"shape": "rod", "length": 2.0}, math.pi / 2)
    _same(plots.minkowski(box(0, 0, 1, 1), rod), box(0, -1, 1, 2))  # type: ignore[arg-type]
    # a turned obstacle and a turned robot at the same angle: the axis-aligned case turned
    turned = affinity.rotate(box(0, 0, 2, 1), 0.7, origin=(0, 0), use_radians=True)
    grown = plots.minkowski(turned, plots._robot_body(RECTANGLE, 0.7))  # type: ignore[arg-type]
    expected = affinity.rotate(box(-0.5, -0.2, 2.5, 1.2), 0.7, origin=(0, 0), use_radians=True)
    _same(grown, expected)


def test_non_convex_and_holed_obstacles_grow_as_unions_of_their_boxes() -> None:
    parts = [box(0, 0, 4, 1), box(0, 0, 1, 3)]  # an L
    body = plots._robot_body(RECTANGLE, 0.0)
    grown = plots.minkowski(unary_union(parts), body)  # type: ignore[arg-type]
    _same(grown, unary_union([box(-0.5, -0.2, 4.5, 1.2), box(-0.5, -0.2, 1.5, 3.2)]))
    frame = [box(0, 0, 6, 1), box(0, 5, 6, 6), box(0, 0, 1, 6), box(5, 0, 6, 6)]  # a hole
    grown = plots.minkowski(unary_union(frame), body)  # type: ignore[arg-type]
    sides = [box(-0.5, -0.2, 6.5, 1.2), box(-0.5, 4.8, 6.5, 6.2)]
    sides += [box(-0.5, -0.2, 1.5, 6.2), box(4.5, -0.2, 6.5, 6.2)]
    _same(grown, unary_union(sides))
    assert len(grown.interiors) == 1  # type: ignore[attr-defined]


def test_path_figure_draws_grown_obstacles_for_every_shape() -> None:
    request = {
        "bounds": [0, 0, 10, 10],
        "obstacles": [{"type": "box", "center": [5, 5], "size": [2, 4]}],
        "robot": {"shape": "rod", "length": 1.5},
    }
    turning = {"method": "grid", "path": [[1, 1, 0.0], [9, 9, 1.5]], "length": 11.3}
    svg = plots.render(plots.path_figure(turning, request), "svg").decode()
    for heading in plots.SLICES:
        assert f"C-obstacle at θ = {heading:.3g}" in svg
    fixed = {"method": "grid", "path": [[1, 1], [9, 9]], "length": 11.3}
    for robot in (RECTANGLE, {"shape": "circle", "radius": 0.3}, {"shape": "point"}):
        grid = {"occupancy": {"rows": ["....", ".@@.", "...."], "resolution": 1.0}}
        for world in (request, grid):
            svg = plots.render(plots.path_figure(fixed, dict(world, robot=robot)), "svg").decode()
            assert ("C-space obstacle" in svg) == (robot["shape"] != "point")


def test_arm_figure_in_3d_with_shapes_and_scene() -> None:
    from schemas.scenes import WaypathScene
    from service.adapters.scenes import scene_from_spec

    arm = arm_preset("ur5e")
    start, goal = np.zeros(6), np.array([0.5, -1.0, 1.0, -1.0, 0.5, 0.0])
    coefficients = [np.stack([start, goal - start], axis=1).tolist()]
    scene = scene_from_spec(
        WaypathScene.model_validate(
            {
                "objects": [
                    {
                        "id": "post",
                        "type": "sphere",
                        "radius": 0.1,
                        "pose": {"position": [0.4, 0.4, 0.4]},
                    }
                ]
            }
        )
    )
    figure = plots.arm_figure(arm.robot, [0.0, 1.0], coefficients, arm=arm, scene=scene)
    svg = plots.render(figure, "svg").decode()
    assert "3-D projection" in svg and "links at goal" in svg and "scene" in svg
    planar = plots.arm_figure(preset("planar_2r"), [0.0, 1.0], [[[0.0, 1.0], [0.5, -0.5]]])
    assert "(x-y)" in plots.render(planar, "svg").decode()
