"""Which tasks the run service accepts: an administrator's list.

A run may name any gymnasium task (:mod:`pcail.tasks`), and ``module:EnvId``
makes the worker import ``module``: running its code. So the service accepts
only the ids in ``PCAIL_ALLOWED_ENVS`` (a JSON list), each entry an exact id,
``module:*`` (every id that module registers, e.g. ``my_robots:*``) or ``*``
(everything, for a trusted single-user install). The default is the paper's
seven and gymnasium's MuJoCo and classic-control tasks with Box spaces.
"""

from __future__ import annotations

from collections.abc import Sequence

from pcail.config import ENV_IDS, ConfigError

GYMNASIUM_BOX_TASKS = (
    "InvertedPendulum-v5",
    "InvertedDoublePendulum-v5",
    "Reacher-v5",
    "Pusher-v5",
    "Humanoid-v5",
    "HumanoidStandup-v5",
    "MountainCarContinuous-v0",
)
"""gymnasium's MuJoCo and classic-control tasks with Box spaces beyond the
seven (Box2D's need an extra package the service does not install)."""

DEFAULT_ALLOWED_ENVS = (*ENV_IDS, *GYMNASIUM_BOX_TASKS)


def env_allowed(env_id: str, allowed: Sequence[str]) -> bool:
    """Whether ``env_id`` matches an entry of ``allowed`` (see module docstring)."""
    for entry in allowed:
        if entry == "*" or entry == env_id:
            return True
        if entry.endswith(":*") and env_id.startswith(entry[:-1]):
            return True
    return False


def check_env_allowed(env_id: object, allowed: Sequence[str]) -> None:
    """Refuse a task the administrator has not allowed, before anything else.

    Raises:
        ConfigError: On ``env_id``, naming the setting.
    """
    if not isinstance(env_id, str) or not env_id:
        raise ConfigError("env_id", "an environment id is required")
    if not env_allowed(env_id, allowed):
        listed = [e for e in allowed if "*" not in e]
        raise ConfigError(
            "env_id",
            f"{env_id!r} is not allowed on this service; allowed: "
            f"{', '.join(listed) or 'none'}"
            f"{' (and patterns)' if len(listed) < len(allowed) else ''}. An "
            "administrator adds tasks with PCAIL_ALLOWED_ENVS",
        )


def listed_envs(allowed: Sequence[str]) -> list[str]:
    """The exact ids of ``allowed`` (patterns cannot be listed), in order."""
    return [e for e in dict.fromkeys(allowed) if "*" not in e]
