"""Disabled collision pairs of an SRDF (``<disable_collisions link1 link2>``).

yourdfpy reads URDF only and the SRDF readers (srdfdom, pinocchio's) come with
ROS or a full dynamics library, so this reads the one element it needs with
the standard library's ElementTree (entity expansion is not used by SRDF and
``xml.etree`` refuses external entities).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from solvers.errors import InvalidInput

__all__ = ["disabled_pairs"]


def disabled_pairs(text: str) -> frozenset[frozenset[str]]:
    """Link pairs whose collisions the SRDF disables."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise InvalidInput(
            f"robot.srdf is not readable XML: {exc}", loc=("robot", "srdf")
        ) from None
    pairs = set()
    for element in root.iter("disable_collisions"):
        a, b = element.get("link1"), element.get("link2")
        if not a or not b:
            raise InvalidInput(
                "robot.srdf: a <disable_collisions> element lacks link1 or link2",
                loc=("robot", "srdf"),
            )
        pairs.add(frozenset((a, b)))
    return frozenset(pairs)
