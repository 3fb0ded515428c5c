"""The per-frame values shown beside a replay (its *timeline*), as plain JSON.

``timeline(recording, ghost=...)`` gives::

    {"version": 1, "env_id": ..., "frames": n, "dt": seconds per frame,
     "follow": {"node": "/main/torso", "distance": m} or null,
     "nodes": [names of the nodes posed per frame],
     "info": {...}, "ghost_info": {...} or null,
     "series": [{"key": "return", "label": "Return so far", "values": [...]},
                ...]}

Every series has one value per frame (``null`` where it has none). At frame
``t``: ``return`` is the sum of the true rewards of steps ``0..t-1`` (what the
episode has earned on reaching frame ``t``); ``rews``, ``learned_rews``,
``confidence`` and ``promise`` are step ``t``'s values (the step taken from
frame ``t``), present when the episode has them. A ghost's series follow
with keys prefixed ``ghost.``; a shorter episode holds its final return.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pcail.replay.build import Source, camera_distance
from pcail.replay.episode import SERIES, Episode, as_episode
from pcail.replay.poses import GHOST, MAIN, episode_poser, focus_node
from pcail.replay.task_scenes import frame_period

TIMELINE_VERSION = 1
LABELS = {
    "return": "Return so far",
    "rews": "Reward",
    "learned_rews": "Learned reward",
    "confidence": "Confidence",
    "promise": "Promise",
}


def _plain(values: np.ndarray) -> list[float | None]:
    return [float(v) if math.isfinite(v) else None for v in values]


def _series(
    episode: Episode, n_frames: int, key_prefix: str, label_prefix: str
) -> list[dict[str, Any]]:
    out: list[tuple[str, np.ndarray]] = []
    rews = episode.series.get("rews")
    if rews is not None:
        returns = np.concatenate([[0.0], np.cumsum(rews)])
        held = np.full(n_frames, returns[-1])
        held[: min(n_frames, len(returns))] = returns[:n_frames]
        out.append(("return", held))
    for key in SERIES:
        if key in episode.series:
            values = np.full(n_frames, np.nan)
            step = episode.series[key][:n_frames]
            values[: len(step)] = step
            out.append((key, values))
    return [
        {
            "key": key_prefix + key,
            "label": label_prefix + LABELS[key],
            "values": _plain(values),
        }
        for key, values in out
    ]


def timeline(recording: Source, *, ghost: Source | None = None) -> dict[str, Any]:
    """The timeline of a replay built from the same arguments (module docstring)."""
    main = as_episode(recording)
    other = None if ghost is None else as_episode(ghost)
    n_frames = max(main.n_frames, other.n_frames if other else 0)
    node = focus_node(main, MAIN)
    series = _series(main, n_frames, "", "")
    if other is not None:
        series += _series(other, n_frames, "ghost.", "Ghost: ")
    return {
        "version": TIMELINE_VERSION,
        "env_id": main.env_id,
        "frames": n_frames,
        "dt": frame_period(main.env_id),
        "follow": None
        if node is None
        else {"node": node, "distance": camera_distance(main)},
        "nodes": sorted(
            name
            for episode, prefix in ((main, MAIN), (other, GHOST))
            if episode is not None
            for name in episode_poser(episode, prefix)(0)
        ),
        "info": dict(main.info),
        "ghost_info": None if other is None else dict(other.info),
        "series": series,
    }
