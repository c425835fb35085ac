"""Compiled per-step work of the navigation loop: sensing and the known map's update.

:func:`observe_cells` records cells seen free or blocked in the cell states
and keeps the planning lattice equal to the grid method's dilation of the
known blocked cells (:func:`solvers.paths.methods.grid.dilate_occupancy`):
a lattice cell ``u`` is blocked when the map's edge is closer than the reach
(``wall_i[i]`` or ``wall_j[j]``) or a known blocked cell lies at one of the
offsets of the structuring element (``oi, oj``, symmetric). A cell turning
blocked blocks the cells at its offsets; a cell turning free (or unknown's
"free") unblocks those of them that no other blocked cell or wall holds.
The changed lattice cells are reported once each, in row-major order, and
only when their value differs from before the call.

:func:`walk` moves the robot along a plan, sensing and updating the map at
each cell, until the lattice changes (the caller replans), the plan's cells
run out or the goal is reached: the loop's Python side runs once per replan,
not once per step, and nothing is allocated per step.
"""

from __future__ import annotations

from solvers._numba import numba
from solvers.navigation.sensor import visible

__all__ = ["observe_cells", "walk"]

FREE, BLOCKED = 1, 2  # the cell states of known_map (UNKNOWN is 0)


@numba.njit(cache=True)
def _held(state, rows, cols, i, j, oi, oj, wall_i, wall_j):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Lattice cell ``(i, j)`` blocked: a wall within reach or a known blocked cell at an offset."""
    if wall_i[i] or wall_j[j]:
        return True
    for o in range(len(oi)):
        a, b = i + oi[o], j + oj[o]
        if 0 <= a < rows and 0 <= b < cols and state[a * cols + b] == BLOCKED:
            return True
    return False


@numba.njit(cache=True)
def observe_cells(  # type: ignore[no-untyped-def]
    state, free, rows, cols, cells, blocked, oi, oj, wall_i, wall_j, frozen, changed, was, mark
):  # pragma: no cover - jitted
    """Record ``cells`` (flat) seen blocked where ``blocked`` else free; the changed count.

    The changed lattice cells are ``changed[:count]`` (row-major); ``was`` and
    ``mark`` are work arrays (``mark`` all False before and after). Cells are
    taken in order, so a cell listed free then blocked ends blocked.
    ``frozen``: the lattice never changes (a robot wider than the map).
    """
    touched = 0
    for t in range(len(cells)):
        c = cells[t]
        new = BLOCKED if blocked[t] else FREE
        old = state[c]
        if old == new:
            continue
        state[c] = new
        if frozen or (old == BLOCKED) == (new == BLOCKED):
            continue  # unknown seen free: the lattice already took it as free
        ci, cj = c // cols, c % cols
        for o in range(len(oi)):
            i, j = ci + oi[o], cj + oj[o]
            if i < 0 or i >= rows or j < 0 or j >= cols:
                continue
            u = i * cols + j
            if new == BLOCKED:
                value = False
            elif not free[u]:
                value = not _held(state, rows, cols, i, j, oi, oj, wall_i, wall_j)
            else:
                continue
            if value != free[u]:
                if not mark[u]:
                    mark[u] = True
                    was[touched] = free[u]
                    changed[touched] = u
                    touched += 1
                free[u] = value
    count = 0
    for t in range(touched):
        u = changed[t]
        mark[u] = False
        if free[u] != was[t]:
            changed[count] = u
            count += 1
    changed[:count].sort()
    return count


@numba.njit(cache=True)
def look(truth, robot, lattice, sensor):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Sense from flat cell ``robot`` on the true map (2-D ``truth``) and update; changed count.

    ``lattice``: ``(state, free, oi, oj, wall_i, wall_j, frozen, changed, was,
    mark)`` as :func:`observe_cells` takes them (:meth:`KnownMap.kernel_args`);
    ``sensor``: ``(si, sj, rays, seen, flags)``, the covered offsets, the
    line-of-sight flag and two work arrays of their length.
    """
    state, free, oi, oj, wall_i, wall_j, frozen, changed, was, mark = lattice
    si, sj, rays, seen, flags = sensor
    rows, cols = truth.shape
    ri, rj = robot // cols, robot % cols
    n = 0
    for t in range(len(si)):
        i, j = ri + si[t], rj + sj[t]
        if i < 0 or i >= rows or j < 0 or j >= cols:
            continue
        if rays and not visible(truth, ri, rj, i, j):
            continue
        seen[n] = i * cols + j
        flags[n] = truth[i, j]
        n += 1
    return observe_cells(
        state, free, rows, cols, seen[:n], flags[:n], oi, oj, wall_i, wall_j, frozen,
        changed, was, mark,
    )  # fmt: skip


@numba.njit(cache=True)
def walk(truth, plan, step, lattice, sensor, travelled, count, backlog, goal):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Step along ``plan`` from ``plan[step]``, sensing at each cell, until a change or its end.

    Stops after the step whose sensing changed the lattice, at the goal, at
    the plan's last cell, or when ``travelled`` is full. Appends the cells to
    ``travelled[count:]`` and the changed cells (once each) to the oracle's
    backlog ``(cells, marks, size)``. ``lattice`` and ``sensor``: as in
    :func:`look`. Returns ``(step, count, changed count, backlog size)``.
    """
    changed = lattice[7]
    pending, pending_mark, pending_count = backlog
    n_changed = 0
    while step + 1 < len(plan) and count < len(travelled):
        step += 1
        robot = plan[step]
        travelled[count] = robot
        count += 1
        n_changed = look(truth, robot, lattice, sensor)
        for t in range(n_changed):
            u = changed[t]
            if not pending_mark[u]:
                pending_mark[u] = True
                pending[pending_count] = u
                pending_count += 1
        if n_changed > 0 or robot == goal:
            break
    return step, count, n_changed, pending_count
