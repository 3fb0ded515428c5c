"""Routes around the obstacles for the simulated operators.

:func:`plan_route` finds a route in two steps:

1. A* on a square grid of ``cell`` metres over the lake, 8-connected, step cost
   the Euclidean length, heuristic the straight-line distance to the goal. A
   cell is blocked when its centre is closer than ``r + inflation`` to the
   centre of an obstacle of radius ``r``, or closer than ``inflation`` to the
   shore; the start and goal cells are always free.
2. String pulling: from each anchor point the route jumps to the farthest
   later grid point still visible, i.e. with the segment keeping
   ``r + inflation`` from every obstacle centre, which removes the grid's
   zig-zag and leaves straight legs that graze the inflated obstacles.

``inflation`` is how wide a berth the operator plans to give obstacles; a
route through ``vias`` is planned leg by leg (the operator's own idea of the
way, which may be a detour).
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Sequence

import numpy as np

from pcail.envs.usv.layout import Layout

CELL = 4.0
"""Default grid cell size in m (a 50 x 50 grid on the 200 m lake)."""

_MOVES = [
    (di, dj, float(np.hypot(di, dj)))
    for di, dj in itertools.product((-1, 0, 1), repeat=2)
    if (di, dj) != (0, 0)
]


def plan_route(
    layout: Layout,
    *,
    inflation: float,
    vias: Sequence[np.ndarray] = (),
    cell: float = CELL,
) -> np.ndarray:
    """Waypoints from the layout's start to its target (see module docstring).

    Args:
        layout: the scene.
        inflation: planned berth from obstacle edges and the shore in m.
        vias: points the route must pass, in order.
        cell: grid cell size in m.

    Returns:
        (W, 2) waypoints after the start, the last one the target.
    """
    blocked, centres = occupancy(layout, inflation, cell)
    stops = [layout.start[:2], *vias, layout.target]
    legs = [
        _pull_string(_grid_path(blocked, centres, a, b, cell), layout, inflation)[1:]
        for a, b in itertools.pairwise(stops)
    ]
    return np.concatenate(legs)


def occupancy(
    layout: Layout, inflation: float, cell: float
) -> tuple[np.ndarray, np.ndarray]:
    """The planning grid.

    Returns:
        ``blocked[i, j]`` for the cell with centre ``(centres[i], centres[j])``,
        and ``centres`` (n,), the cell-centre coordinates along either axis.
    """
    n = int(np.ceil(2.0 * layout.half_size / cell))
    centres = -layout.half_size + cell * (np.arange(n) + 0.5)
    xs, ys = np.meshgrid(centres, centres, indexing="ij")
    blocked = np.maximum(np.abs(xs), np.abs(ys)) > layout.half_size - inflation
    for x, y, radius in layout.obstacles:
        blocked |= np.hypot(xs - x, ys - y) < radius + inflation
    return blocked, centres


def _cell_of(point: np.ndarray, centres: np.ndarray, cell: float) -> tuple[int, int]:
    index = np.clip(
        ((point - centres[0]) / cell).round().astype(int), 0, len(centres) - 1
    )
    return int(index[0]), int(index[1])


def _grid_path(
    blocked: np.ndarray,
    centres: np.ndarray,
    start: np.ndarray,
    goal: np.ndarray,
    cell: float,
) -> np.ndarray:
    """A* from ``start`` to ``goal``: the two points with the cell centres between.

    Falls back to the straight segment when the goal cannot be reached.
    """
    n = len(centres)
    first, last = _cell_of(start, centres, cell), _cell_of(goal, centres, cell)
    free = ~blocked
    free[first] = free[last] = True
    cost = {first: 0.0}
    parent: dict[tuple[int, int], tuple[int, int]] = {}
    frontier = [(0.0, first)]
    while frontier:
        _, node = heapq.heappop(frontier)
        if node == last:
            break
        for di, dj, step in _MOVES:
            nxt = (node[0] + di, node[1] + dj)
            if not (0 <= nxt[0] < n and 0 <= nxt[1] < n) or not free[nxt]:
                continue
            new_cost = cost[node] + step
            if new_cost < cost.get(nxt, np.inf):
                cost[nxt] = new_cost
                parent[nxt] = node
                remaining = np.hypot(last[0] - nxt[0], last[1] - nxt[1])
                heapq.heappush(frontier, (new_cost + remaining, nxt))
    if last not in cost:
        return np.stack([start, goal])
    cells = []
    node = last
    while node != first:
        node = parent[node]
        cells.append(node)
    middle = [(centres[i], centres[j]) for i, j in reversed(cells[:-1])]
    return np.array([start, *middle, goal], dtype=np.float64).reshape(-1, 2)


def _pull_string(points: np.ndarray, layout: Layout, inflation: float) -> np.ndarray:
    """Keep only the points where the route must turn (see module docstring)."""
    kept = [0]
    while kept[-1] < len(points) - 1:
        anchor = kept[-1]
        visible = _visible(points[anchor], points[anchor + 1 :], layout, inflation)
        blocked_at = np.flatnonzero(~visible)
        reach = len(visible) if len(blocked_at) == 0 else max(int(blocked_at[0]), 1)
        kept.append(anchor + reach)
    return points[kept]


def _visible(
    origin: np.ndarray, ends: np.ndarray, layout: Layout, inflation: float
) -> np.ndarray:
    """Whether each segment ``origin -> ends[k]`` keeps clear of inflated obstacles."""
    if len(layout.obstacles) == 0:
        return np.ones(len(ends), dtype=bool)
    seg = ends - origin
    to_centre = layout.obstacles[:, :2] - origin
    length2 = np.maximum((seg**2).sum(axis=1), 1e-12)
    along = np.clip(to_centre @ seg.T / length2, 0.0, 1.0)
    closest = origin + along[:, :, None] * seg[None]
    gaps = np.hypot(*(closest - layout.obstacles[:, None, :2]).transpose(2, 0, 1))
    return np.all(gaps >= layout.obstacles[:, 2:3] + inflation, axis=0)
