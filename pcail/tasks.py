"""Which gymnasium tasks a run may use, and what a task looks like.

Any registered gymnasium id whose observation and action spaces are both
``Box`` can be trained on: the paper's seven (:data:`pcail.config.ENV_IDS`),
gymnasium's own (``InvertedPendulum-v5``, ``MountainCarContinuous-v0``, ...)
and a user's, either already registered when the run starts or named
``module:EnvId``, gymnasium's syntax for "import ``module``, whose import
registers ``EnvId``".

Two checks, at two moments:

- :func:`pcail.envs.ids.check_env_id` (every :class:`~pcail.config.TrainConfig`) runs no
  code of the task: a plain id must be in gymnasium's registry, a
  ``module:EnvId`` id must be well formed. Importing a module is running its
  code, so the run service decides which ids it accepts before any of this
  (``PCAIL_ALLOWED_ENVS``, docs/deploy.md).
- :func:`describe_task` (start of a run, :func:`pcail.api.train`) imports and
  builds the task and refuses non-``Box`` spaces, naming the space.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from pcail.envs.ids import check_env_id
from pcail.params import ConfigError, PPOParams
from pcail.task_defaults import GENERIC_PPO, NEVER_TERMINATES, PPO_DEFAULTS


def ppo_defaults(env_id: str) -> tuple[PPOParams, str]:
    """The task's PPO defaults and where they come from.

    Returns:
        ``(params, "tuned")`` for a task in :data:`~pcail.config.PPO_DEFAULTS`,
        else ``(GENERIC_PPO, "generic")``.
    """
    if env_id in PPO_DEFAULTS:
        return PPO_DEFAULTS[env_id], "tuned"
    return GENERIC_PPO, "generic"


TERMINATION: dict[str, bool] = {
    **dict.fromkeys(NEVER_TERMINATES, False),
    "InvertedPendulum-v5": True,  # the pole falls
    "InvertedDoublePendulum-v5": True,
    "MountainCarContinuous-v0": True,  # the car reaches the flag
    "Reacher-v5": False,
    "Pusher-v5": False,
    "HumanoidStandup-v5": False,
}
"""Whether a known task's episodes can end before the time limit, for tasks
that do not say so themselves. A task says so with a ``can_terminate`` bool
attribute (the USV task), or gymnasium's ``_terminate_when_unhealthy``
(Hopper, Walker2d, Ant, Humanoid: true unless made with
``terminate_when_unhealthy=False``)."""


def _can_terminate(env_id: str, env: Any) -> bool | None:
    for name in ("can_terminate", "_terminate_when_unhealthy"):
        flag = getattr(env, name, None)
        if isinstance(flag, bool):
            return flag
    return TERMINATION.get(env_id)


def _episode_limit(spec: Any, env: Any) -> int | None:
    limit = spec.max_episode_steps if spec is not None else None
    own = getattr(env, "max_episode_steps", None)  # a task that truncates itself
    return limit if limit is not None else own if isinstance(own, int) else None


@dataclasses.dataclass(frozen=True)
class TaskInfo:
    """What a run, the launch form and the run page need to know of a task."""

    env_id: str
    obs_shape: tuple[int, ...]
    act_shape: tuple[int, ...]
    act_low: list[float]
    act_high: list[float]
    max_episode_steps: int | None
    """The time limit in steps (None: the task has none): the registered one,
    or the task's own ``max_episode_steps`` attribute."""
    can_terminate: bool | None
    """Whether episodes can end before the time limit (a fall, a goal
    reached); None when the task does not say (:data:`TERMINATION`)."""
    ppo_defaults: str
    """``tuned`` (PPO_DEFAULTS) or ``generic`` (GENERIC_PPO)."""

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


def describe_task(env_id: str) -> TaskInfo:
    """Build the task once (importing its module) and read its spaces.

    Raises:
        ConfigError: On ``env_id`` when the task cannot be made or a space is
            not ``Box``.
    """
    import gymnasium as gym

    from pcail.envs.factory import make_env

    check_env_id(env_id)
    try:
        env = make_env(env_id)
    except ModuleNotFoundError as exc:
        raise ConfigError(
            "env_id", f"cannot import the module of {env_id!r}: {exc}"
        ) from exc
    except gym.error.Error as exc:
        raise ConfigError("env_id", f"cannot make {env_id!r}: {exc}") from exc
    try:
        spaces = {"observation": env.observation_space, "action": env.action_space}
        for what, space in spaces.items():
            if not isinstance(space, gym.spaces.Box):
                raise ConfigError(
                    "env_id",
                    f"{env_id!r} has a {type(space).__name__} {what} space "
                    f"({space}); every method here needs Box (continuous) "
                    "observation and action spaces",
                )
        act = env.action_space
        assert isinstance(act, gym.spaces.Box)
        return TaskInfo(
            env_id=env_id,
            obs_shape=tuple(int(d) for d in spaces["observation"].shape or ()),
            act_shape=tuple(int(d) for d in act.shape or ()),
            act_low=[float(x) for x in act.low.ravel()],
            act_high=[float(x) for x in act.high.ravel()],
            max_episode_steps=_episode_limit(env.spec, env.unwrapped),
            can_terminate=_can_terminate(env_id, env.unwrapped),
            ppo_defaults=ppo_defaults(env_id)[1],
        )
    finally:
        env.close()
