"""Environment ids of demonstration files and the shapes of every task.

The public files name their task in the file name with the old ``-v2``
MuJoCo versions (``Hopper-v2_mixture.npy``); the project runs gymnasium's
``-v5`` versions, whose observation layouts are the same except Ant's (see
:data:`ANT_V2_OBS_DIM`).
"""

from __future__ import annotations

import re

ENV_DIMS: dict[str, tuple[int, int]] = {
    "Pendulum-v1": (3, 1),
    "Hopper-v5": (11, 3),
    "Walker2d-v5": (17, 6),
    "HalfCheetah-v5": (17, 6),
    "Swimmer-v5": (8, 2),
    "Ant-v5": (27, 8),
}
"""(observation width, action width) of each task the importers know."""

ANT_V2_OBS_DIM = 111
"""Ant-v2 observations: 13 qpos + 14 qvel + 84 contact forces. The first 27
entries are Ant-v5's observation with ``include_cfrc_ext_in_observation=False``."""

MAX_EPISODE_STEPS: dict[str, int] = {"Pendulum-v1": 200}
"""Time limits that differ from the MuJoCo default of 1000 steps."""

_ENV_IN_NAME = re.compile(r"(Pendulum|Hopper|Walker2d|HalfCheetah|Swimmer|Ant)-v\d+")
_MODERN_VERSION = {"Pendulum": "v1"}


def env_family(env_id: str) -> str:
    """The task name without its version: ``Hopper-v2`` -> ``Hopper``."""
    return env_id.rsplit("-v", 1)[0]


def modern_env_id(env_id: str) -> str:
    """The version the project runs: ``Hopper-v2`` -> ``Hopper-v5``.

    Ids of tasks the importers do not know are returned unchanged.
    """
    family = env_family(env_id)
    if family not in {env_family(known) for known in ENV_DIMS}:
        return env_id
    return f"{family}-{_MODERN_VERSION.get(family, 'v5')}"


def env_dims(env_id: str) -> tuple[int, int] | None:
    """(observation width, action width) of a task at any version, if known."""
    return ENV_DIMS.get(modern_env_id(env_id))


def env_id_in_name(name: str) -> str | None:
    """The task id written in a file name (as written, e.g. ``Hopper-v2``)."""
    match = _ENV_IN_NAME.search(name)
    return match.group(0) if match else None


def max_episode_steps(env_id: str) -> int:
    """The time limit of a task in steps."""
    return MAX_EPISODE_STEPS.get(modern_env_id(env_id), 1000)
