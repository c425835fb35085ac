"""Navigation on grids that are discovered while the robot moves.

* :mod:`solvers.navigation.known_map`: what the robot knows (unknown, free,
  blocked cells) and its planning lattice (freespace assumption).
* :mod:`solvers.navigation.dstar_lite`: D* Lite (Koenig and Likhachev 2002).
* :mod:`solvers.navigation.mpgaa`: MPGAA* (Hernandez, Baier and Asin 2014).
"""

from solvers.navigation.dstar_lite import DStarLite, Plan
from solvers.navigation.known_map import BLOCKED, FREE, UNKNOWN, KnownMap, dilate, move_counts

__all__ = ["BLOCKED", "FREE", "UNKNOWN", "DStarLite", "KnownMap", "Plan", "dilate", "move_counts"]
