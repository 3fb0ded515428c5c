"""Task metrics of the USV reconnaissance task over a set of episodes.

For episodes ``e = 1..n``, each described by its final step ``info``:

- ``success_rate = (1/n) sum_e [success_e]``;
- ``path_efficiency = mean over successful e of path_length_e /
  straight_line_distance_e`` (1.0 would be a straight run from start to target;
  lower is better, and the run may end up to 5 m short of the target, so a
  perfect one scores slightly below 1); NaN when no episode succeeded;
- ``safety_rate = (1/n) sum_e [not collision_e]``;
- the outcome shares ``success_rate``, ``collision_rate = 1 - safety_rate``
  and ``timeout_rate`` (episodes that neither succeeded nor collided: the
  step limit ended them), which add up to 1.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any


def usv_metrics(episode_infos: Iterable[Mapping[str, Any]]) -> dict[str, float]:
    """Success rate, path efficiency and safety rate (see module docstring).

    Args:
        episode_infos: the last ``info`` of every episode; each needs
            ``success``, ``collision``, ``path_length`` and
            ``straight_line_distance``.

    Returns:
        ``{"success_rate", "path_efficiency", "safety_rate", "collision_rate",
        "timeout_rate"}``.

    Raises:
        ValueError: if there are no episodes.
    """
    infos = list(episode_infos)
    if not infos:
        raise ValueError("episode_infos: need at least one episode")
    ratios = [
        float(info["path_length"]) / float(info["straight_line_distance"])
        for info in infos
        if info["success"]
    ]
    n = len(infos)
    collisions = sum(bool(info["collision"]) for info in infos)
    successes = sum(bool(info["success"]) for info in infos)
    return {
        "success_rate": successes / n,
        "path_efficiency": sum(ratios) / len(ratios) if ratios else math.nan,
        "safety_rate": (n - collisions) / n,
        "collision_rate": collisions / n,
        "timeout_rate": (n - successes - collisions) / n,
    }
