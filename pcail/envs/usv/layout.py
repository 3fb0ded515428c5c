"""The lake scene of one episode: obstacles, start, target and water current.

A :class:`Layout` is everything an episode depends on besides the actions, so
an episode is replayed exactly from its layout and its actions. It converts to
and from plain JSON-ready lists (:meth:`Layout.to_dict`), the form that reset
``info["layout"]``, dataset metadata and the browser carry.

:func:`sample_layout` draws a scene from :class:`LayoutParams`:

1. start and target uniformly at least ``shore_margin`` inside the shore, redrawn
   until their distance lies in ``start_target_distance``; the start heading is
   uniform;
2. ``n`` obstacles, ``n`` uniform in ``n_obstacles`` (inclusive), radii uniform in
   ``obstacle_radius``; the first ``route_obstacles`` are centred near the
   straight start-target line (so the direct course is usually blocked), the
   rest anywhere. Each is redrawn until it keeps ``obstacle_gap`` from the
   shore and from every other obstacle and ``endpoint_clearance`` from the
   start and the target;
3. a current of speed uniform in [0, ``current_max``] and uniform direction.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

MAX_ATTEMPTS = 10_000
"""Draws per obstacle before the scene is given up as too crowded."""


@dataclasses.dataclass(frozen=True)
class LayoutParams:
    """Distribution of lake scenes."""

    half_size: float = 100.0
    """Half the side of the square lake in m; the shore is at |x| or |y| = half_size."""
    n_obstacles: tuple[int, int] = (8, 16)
    """Smallest and largest number of obstacles (inclusive)."""
    obstacle_radius: tuple[float, float] = (3.0, 10.0)
    """Smallest and largest obstacle radius in m."""
    start_target_distance: tuple[float, float] = (80.0, 160.0)
    """Smallest and largest straight-line distance from start to target in m."""
    current_max: float = 0.3
    """Largest water current speed in m/s."""
    route_obstacles: int = 2
    """Obstacles placed near the straight start-target line."""
    shore_margin: float = 15.0
    """Least distance of start and target from the shore in m."""
    endpoint_clearance: float = 8.0
    """Least gap between an obstacle's edge and the start or the target in m."""
    obstacle_gap: float = 3.0
    """Least gap between two obstacles, and between an obstacle and the shore."""

    def __post_init__(self) -> None:
        for name, kind in (
            ("n_obstacles", int),
            ("obstacle_radius", float),
            ("start_target_distance", float),
        ):  # ranges may arrive as JSON lists
            object.__setattr__(self, name, tuple(kind(v) for v in getattr(self, name)))
        lo, hi = self.n_obstacles
        if not 0 <= lo <= hi:
            raise ValueError(f"n_obstacles: need 0 <= low <= high, got {lo, hi}")
        r_lo, r_hi = self.obstacle_radius
        if not 0 < r_lo <= r_hi:
            raise ValueError(f"obstacle_radius: need 0 < low <= high, got {r_lo, r_hi}")
        d_lo, d_hi = self.start_target_distance
        reach = 2 * np.sqrt(2) * (self.half_size - self.shore_margin)
        if not 0 < d_lo <= d_hi < reach:
            raise ValueError(
                f"start_target_distance: need 0 < low <= high < {reach:.0f}, "
                f"got {d_lo, d_hi}"
            )
        if self.current_max < 0:
            raise ValueError(f"current_max: must be >= 0, got {self.current_max}")


@dataclasses.dataclass(frozen=True, eq=False)
class Layout:
    """One lake scene (lake frame, metres, radians)."""

    obstacles: np.ndarray
    """(K, 3) rows ``(x, y, radius)``."""
    start: np.ndarray
    """Start pose ``(x, y, heading)``."""
    target: np.ndarray
    """Target position ``(x, y)``."""
    current: np.ndarray
    """Water velocity ``(v_x, v_y)`` in m/s."""
    half_size: float = 100.0
    """Half the side of the square lake."""

    def __post_init__(self) -> None:
        arrays = {
            "obstacles": np.asarray(self.obstacles, dtype=np.float64).reshape(-1, 3),
            "start": np.asarray(self.start, dtype=np.float64).reshape(3),
            "target": np.asarray(self.target, dtype=np.float64).reshape(2),
            "current": np.asarray(self.current, dtype=np.float64).reshape(2),
        }
        for name, arr in arrays.items():
            object.__setattr__(self, name, arr)

    @property
    def straight_line_distance(self) -> float:
        """Distance from start to target in m."""
        return float(np.hypot(*(self.target - self.start[:2])))

    def to_dict(self) -> dict[str, Any]:
        """Plain lists and floats (JSON-ready), the inverse of :meth:`from_dict`."""
        return {
            "obstacles": self.obstacles.tolist(),
            "start": self.start.tolist(),
            "target": self.target.tolist(),
            "current": self.current.tolist(),
            "half_size": float(self.half_size),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Layout:
        """A layout from :meth:`to_dict` output (extra keys are ignored)."""
        return cls(
            obstacles=np.asarray(data["obstacles"], dtype=np.float64),
            start=np.asarray(data["start"], dtype=np.float64),
            target=np.asarray(data["target"], dtype=np.float64),
            current=np.asarray(data["current"], dtype=np.float64),
            half_size=float(data.get("half_size", 100.0)),
        )


def as_layout(layout: Layout | Mapping[str, Any]) -> Layout:
    """Accept a :class:`Layout` or its dict form."""
    return layout if isinstance(layout, Layout) else Layout.from_dict(layout)


def sample_layout(rng: np.random.Generator, params: LayoutParams) -> Layout:
    """Draw one scene (see module docstring).

    Args:
        rng: the only source of randomness.
        params: the scene distribution.

    Raises:
        RuntimeError: if the obstacles do not fit (only for crowded params).
    """
    start, target = _endpoints(rng, params)
    heading = rng.uniform(-np.pi, np.pi)
    n_obstacles = int(rng.integers(params.n_obstacles[0], params.n_obstacles[1] + 1))
    obstacles = np.zeros((0, 3))
    for k in range(n_obstacles):
        obstacle = _place_obstacle(rng, params, obstacles, start, target, k)
        obstacles = np.vstack([obstacles, obstacle])
    speed = rng.uniform(0.0, params.current_max)
    direction = rng.uniform(-np.pi, np.pi)
    return Layout(
        obstacles=obstacles,
        start=np.array([*start, heading]),
        target=target,
        current=speed * np.array([np.cos(direction), np.sin(direction)]),
        half_size=params.half_size,
    )


def _endpoints(
    rng: np.random.Generator, params: LayoutParams
) -> tuple[np.ndarray, np.ndarray]:
    reach = params.half_size - params.shore_margin
    lo, hi = params.start_target_distance
    while True:
        start, target = rng.uniform(-reach, reach, size=(2, 2))
        if lo <= np.hypot(*(target - start)) <= hi:
            return start, target


def _place_obstacle(
    rng: np.random.Generator,
    params: LayoutParams,
    obstacles: np.ndarray,
    start: np.ndarray,
    target: np.ndarray,
    index: int,
) -> np.ndarray:
    radius = rng.uniform(*params.obstacle_radius)
    reach = params.half_size - radius - params.obstacle_gap
    for _ in range(MAX_ATTEMPTS):
        if index < params.route_obstacles:
            along = start + rng.uniform(0.3, 0.7) * (target - start)
            centre = along + rng.uniform(-radius, radius, size=2)
        else:
            centre = rng.uniform(-reach, reach, size=2)
        if np.any(np.abs(centre) > reach):
            continue
        to_ends = np.hypot(*(np.stack([start, target]) - centre).T)
        if np.any(to_ends < radius + params.endpoint_clearance):
            continue
        gaps = np.hypot(*(obstacles[:, :2] - centre).T) - obstacles[:, 2] - radius
        if np.all(gaps >= params.obstacle_gap):
            return np.array([*centre, radius])
    raise RuntimeError(f"could not place obstacle {index} without overlap")
