"""Visibility graph: waypath against pyvisgraph on random polygon maps.

Maps of 20, 100 and 500 vertices: disjoint random convex pentagons in a
100 x 100 square. For each map, the build time (median of several runs, the two libraries
in alternation) and the query time (median over random start/goal pairs, the
same pairs for both) of both libraries, the ratios (pyvisgraph / waypath,
above 1 means waypath is faster) and the largest difference of the
shortest-path lengths over every query. The 500-vertex map takes fewer
build runs: one pyvisgraph build there lasts several seconds, long enough to
average the machine's bursts by itself.

Targets: the 500-vertex build at least :data:`BUILD_TARGET` times faster than
pyvisgraph's, and equal lengths (within :data:`LENGTH_TOL`) on every query.
"""

from __future__ import annotations

import itertools
import math
import statistics
import time

import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from bench._report import target
from solvers.paths.methods.visibility import build_visibility_graph

SIZES = (20, 100, 500)
SIDES = 5
#: Build runs per map size, (full, quick).
RUNS = {20: (5, 3), 100: (5, 3), 500: (3, 1)}
#: Start/goal pairs per map, (full, quick).
QUERIES = (10, 3)
#: pyvisgraph build / waypath build at 500 vertices, at least.
BUILD_TARGET = 5.0
#: Largest admitted difference of the shortest-path lengths [m].
LENGTH_TOL = 1e-9


def random_map(vertices: int, seed: int) -> list[Polygon]:
    """Disjoint random convex polygons with ``vertices`` corners in all."""
    rng = np.random.default_rng(seed)
    polygons: list[Polygon] = []
    radius = min(8.0, 40.0 / math.sqrt(vertices / SIDES))
    while sum(len(p.exterior.coords) - 1 for p in polygons) < vertices:
        center = rng.uniform(5, 95, 2)
        angles = np.sort(rng.uniform(0, 2 * np.pi, SIDES))
        r = rng.uniform(0.4, 1.0) * radius
        poly = Polygon(np.c_[center[0] + r * np.cos(angles), center[1] + r * np.sin(angles)])
        if not poly.is_valid or poly.area < 1e-3 or len(poly.exterior.coords) - 1 != SIDES:
            continue
        if any(poly.buffer(0.2).intersects(q) for q in polygons):
            continue
        polygons.append(poly)
    return polygons


def _queries(free: shapely.Geometry, count: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(seed)
    out: list[tuple[np.ndarray, np.ndarray]] = []
    while len(out) < count:
        s, g = rng.uniform(0, 100, 2), rng.uniform(0, 100, 2)
        if free.covers(Point(s)) and free.covers(Point(g)) and math.dist(s, g) > 50:
            out.append((s, g))
    return out


def _length(points: list[tuple[float, float]]) -> float:
    return sum(math.dist(a, b) for a, b in itertools.pairwise(points))


def main(quick: bool) -> str:
    """Run the comparison; return a Markdown table."""
    import pyvisgraph  # the peer, from the bench extra

    rows = [
        "| vertices | build runs | queries | waypath build [ms] | pyvisgraph build [ms] "
        "| build ratio | waypath query [ms] | pyvisgraph query [ms] | query ratio "
        "| max length diff [m] |",
        "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    worst, queries = 0.0, 0
    for size in SIZES:
        polygons = random_map(size, seed=size)
        free = shapely.box(0, 0, 100, 100).difference(shapely.union_all(polygons))
        runs = RUNS[size][quick]
        ours_build, peer_build = [], []
        graph = build_visibility_graph(free)
        peer_polys = [[pyvisgraph.Point(*c) for c in p.exterior.coords[:-1]] for p in polygons]
        peer = pyvisgraph.VisGraph()
        for _ in range(runs):
            began = time.perf_counter()
            graph = build_visibility_graph(free)
            ours_build.append(time.perf_counter() - began)
            peer = pyvisgraph.VisGraph()
            began = time.perf_counter()
            peer.build(peer_polys, workers=1, status=False)
            peer_build.append(time.perf_counter() - began)
        ours_query, peer_query, diffs = [], [], []
        for start, goal in _queries(free, QUERIES[quick], seed=size + 1):
            began = time.perf_counter()
            found = graph.shortest_path(start, goal)
            ours_query.append(time.perf_counter() - began)
            began = time.perf_counter()
            route = peer.shortest_path(pyvisgraph.Point(*start), pyvisgraph.Point(*goal))
            peer_query.append(time.perf_counter() - began)
            theirs = _length([(p.x, p.y) for p in route])
            ours = found.length if found is not None else math.inf
            diffs.append(abs(ours - theirs))
        ob, pb = statistics.median(ours_build), statistics.median(peer_build)
        oq, pq = statistics.median(ours_query), statistics.median(peer_query)
        rows.append(
            f"| {size} | {runs} | {len(diffs)} | {ob * 1e3:.1f} | {pb * 1e3:.1f} | {pb / ob:.1f}x "
            f"| {oq * 1e3:.2f} | {pq * 1e3:.2f} | {pq / oq:.1f}x | {max(diffs):.1e} |"
        )
        worst = max(worst, max(diffs))
        queries += len(diffs)
        if size == max(SIZES):
            target(
                "visibility",
                f"{size} vertices: pyvisgraph build / waypath build",
                value=pb / ob,
                limit=BUILD_TARGET,
                unit="x",
                better="higher",
            )
    target(
        "visibility",
        f"largest shortest-path length difference to pyvisgraph, {queries} queries",
        value=worst,
        limit=LENGTH_TOL,
        unit="m",
    )
    return "\n".join(rows)


if __name__ == "__main__":
    print(main(quick=True))
