"""Which gymnasium ids a run may name, checked without running the task's code.

A plain id must be in gymnasium's registry (this package registers the USV
task on import); ``module:EnvId``, gymnasium's syntax for "import ``module``,
whose import registers ``EnvId``", must be well formed. Importing the module
is running its code, so that waits for :func:`pcail.tasks.describe_task`.
"""

from __future__ import annotations

import re

import gymnasium as gym

from pcail.params import ConfigError
from pcail.task_defaults import ENV_IDS

USER_ENV_ID = re.compile(r"^(?P<module>[A-Za-z_]\w*(?:\.[A-Za-z_]\w*)*):(?P<id>\S+)$")
"""``module:EnvId``: a dotted module path, a colon, a gymnasium id."""

_PLAIN_ID = re.compile(r"^[\w./-]+$")


def check_env_id(env_id: str) -> None:
    """Refuse an id that cannot name a gymnasium task, without running its code.

    Raises:
        ConfigError: On ``env_id``, saying what a valid id looks like.
    """
    if env_id in ENV_IDS:
        return
    if not isinstance(env_id, str) or not env_id:
        raise ConfigError("env_id", "an environment id is required")
    if ":" in env_id:
        if not USER_ENV_ID.match(env_id):
            raise ConfigError(
                "env_id",
                f"{env_id!r} is not module:EnvId (a dotted module path, a colon "
                "and the id the module registers)",
            )
        return
    if not _PLAIN_ID.match(env_id) or env_id not in gym.registry:
        raise ConfigError(
            "env_id",
            f"unknown environment {env_id!r}: give a registered gymnasium id "
            f"(the paper's tasks: {', '.join(ENV_IDS)}; any other with Box "
            "observation and action spaces) or module:EnvId for a task your "
            "own package registers",
        )
