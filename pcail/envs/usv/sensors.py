"""Range finder and clearance, vectorised over boats and padded obstacle lists.

Obstacles of a batch are stored padded: ``obstacles`` has shape (B, K, 3) with
rows ``(x, y, radius)`` and ``mask`` (B, K) marks the real ones.

Range finder: beam ``j`` of ``n_beams`` leaves the boat's centre ``p`` at angle
``psi + 2 pi j / n_beams`` (beam 0 straight ahead, counter-clockwise), direction
``d``. It hits obstacle ``(c, rho)`` at the smallest ``t >= 0`` with
``|p + t d - c| = rho``: with ``w = c - p``, ``b = d . w`` and
``q = |w|^2 - rho^2 >= 0`` (boat outside), that is ``t = b - sqrt(b^2 - q)``,
a hit when ``b >= 0`` and ``b^2 >= q``; a boat inside an obstacle (``q < 0``)
reads 0 on every beam. The shore of the lake ``[-L, L]^2`` is at
``t = min_i (L - p_i sign(d_i)) / |d_i|``. The reading is the nearest hit,
capped at ``max_range``.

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
    cos, sin = np.cos(angles), np.sin(angles)
    directions = np.stack([cos, sin], axis=2)
    offsets = obstacles[:, :, :2] - pose[:, None, :2]
    q = (offsets**2).sum(axis=2) - obstacles[:, :, 2] ** 2
    q = np.where(mask, q, np.inf)
    b = directions @ offsets.transpose(0, 2, 1)
    disc = b * b - q[:, None, :]
    t_obstacle = np.where(
        (disc >= 0.0) & (b >= 0.0), b - np.sqrt(np.maximum(disc, 0.0)), np.inf
    ).min(axis=2, initial=np.inf)
    t_obstacle[(q < 0.0).any(axis=1)] = 0.0
    wall = half_size[:, None]
    with np.errstate(divide="ignore"):
        t_x = (wall - pose[:, 0:1] * np.sign(cos)) / np.abs(cos)
        t_y = (wall - pose[:, 1:2] * np.sign(sin)) / np.abs(sin)
    return np.clip(np.minimum(t_obstacle, np.minimum(t_x, t_y)), 0.0, max_range)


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
