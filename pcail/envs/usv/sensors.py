"""Range finder and clearance, vectorised over boats and padded obstacle lists.

Obstacles of a batch are stored padded: ``obstacles`` has shape (B, K, 3) with
rows ``(x, y, radius)`` and ``mask`` (B, K) marks the real ones.

Range finder: beam ``j`` of ``n_beams`` leaves the boat's centre ``p`` at angle
``psi + 2 pi j / n_beams`` (beam 0 straight ahead, counter-clockwise), direction
``d``. It hits obstacle ``(c, rho)`` at the smallest ``t >= 0`` with
``|p + t d - c| = rho``: with ``w = c - p``, ``b = d . w`` and
``q = |w|^2 - rho^2``, the roots are ``t = b -+ sqrt(b^2 - q)`` (none if
``b^2 < q``); ``t = 0`` when the boat is inside (``q < 0``). It hits the shore
of the lake ``[-L, L]^2`` at ``t = min_i (sign(d_i) L - p_i) / d_i``. The reading
is the nearest hit, capped at ``max_range``.

Clearance: the gap between the hull circle (radius ``h``) and the nearest
obstacle or shore, ``min(min_k |p - c_k| - rho_k, L - |x|, L - |y|) - h``;
negative means contact.
"""

from __future__ import annotations

import numpy as np


def beam_angles(n_beams: int) -> np.ndarray:
    """Beam directions relative to the heading, shape (n_beams,)."""
    return 2.0 * np.pi * np.arange(n_beams) / n_beams


def range_finder(
    pose: np.ndarray,
    obstacles: np.ndarray,
    mask: np.ndarray,
    half_size: np.ndarray,
    n_beams: int,
    max_range: float,
) -> np.ndarray:
    """Distance along each beam to the nearest obstacle or shore.

    Args:
        pose: ``(x, y, psi)`` per boat, shape (B, 3).
        obstacles: padded ``(x, y, radius)`` rows, shape (B, K, 3).
        mask: which rows are real obstacles, shape (B, K).
        half_size: half the side L of each boat's lake, shape (B,).
        n_beams: beams spread evenly over 360 degrees.
        max_range: readings are capped here.

    Returns:
        Distances in [0, max_range], shape (B, n_beams).
    """
    angles = pose[:, 2:3] + beam_angles(n_beams)
    dx, dy = np.cos(angles), np.sin(angles)
    wx = obstacles[:, :, 0] - pose[:, 0:1]
    wy = obstacles[:, :, 1] - pose[:, 1:2]
    q = wx**2 + wy**2 - obstacles[:, :, 2] ** 2
    b = dx[:, :, None] * wx[:, None, :] + dy[:, :, None] * wy[:, None, :]
    disc = b**2 - q[:, None, :]
    root = np.sqrt(np.maximum(disc, 0.0))
    hit = (disc >= 0.0) & (b + root >= 0.0) & mask[:, None, :]
    t_obstacle = np.where(q[:, None, :] < 0.0, 0.0, b - root)
    t_obstacle = np.where(hit, np.maximum(t_obstacle, 0.0), np.inf)
    t_obstacle = t_obstacle.min(axis=2, initial=np.inf)
    wall = half_size[:, None]
    t_shore = np.minimum(
        _shore_hit(pose[:, 0:1], dx, wall), _shore_hit(pose[:, 1:2], dy, wall)
    )
    return np.clip(np.minimum(t_obstacle, t_shore), 0.0, max_range)


def _shore_hit(
    coord: np.ndarray, direction: np.ndarray, half_size: np.ndarray
) -> np.ndarray:
    """Ray parameter where ``coord + t direction`` reaches ``+-half_size``."""
    wall = np.where(direction >= 0.0, half_size, -half_size)
    safe = np.where(np.abs(direction) < 1e-12, 1e-12, direction)
    return np.where(np.abs(direction) < 1e-12, np.inf, (wall - coord) / safe)


def clearance(
    pose: np.ndarray,
    obstacles: np.ndarray,
    mask: np.ndarray,
    half_size: np.ndarray,
    hull_radius: float,
) -> np.ndarray:
    """Gap between hull and nearest obstacle or shore in m (negative: contact), (B,)."""
    gaps = (
        np.hypot(obstacles[:, :, 0] - pose[:, 0:1], obstacles[:, :, 1] - pose[:, 1:2])
        - obstacles[:, :, 2]
    )
    nearest = np.where(mask, gaps, np.inf).min(axis=1, initial=np.inf)
    shore = half_size - np.maximum(np.abs(pose[:, 0]), np.abs(pose[:, 1]))
    return np.minimum(nearest, shore) - hull_radius
