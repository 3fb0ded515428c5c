"""The tasks runs can train on: the ones ``PCAIL_ALLOWED_ENVS`` lists."""

from __future__ import annotations

import dataclasses
import functools

from fastapi import APIRouter, HTTPException, status

from pcail.config import ConfigError
from pcail.data.env_ids import env_dims
from pcail.tasks import ppo_defaults
from pcail_service.deps import Labeler, SettingsDep
from pcail_service.env_policy import env_allowed, listed_envs
from pcail_service.schemas.meta import EnvPublic

router = APIRouter(prefix="/envs", tags=["envs"])


@functools.lru_cache(maxsize=256)
def _public(env_id: str) -> EnvPublic:
    """The task as building it once shows (an allowed id is trusted): widths,
    time limit, termination; the widths table when it cannot be built."""
    from pcail.tasks import describe_task

    dims, limit, terminates = env_dims(env_id), None, None
    try:
        task = describe_task(env_id)
        dims = (int(task.obs_shape[0]), int(task.act_shape[0]))
        limit, terminates = task.max_episode_steps, task.can_terminate
    except (ConfigError, IndexError):
        pass
    params, source = ppo_defaults(env_id)
    return EnvPublic(
        env_id=env_id,
        obs_dim=dims[0] if dims else None,
        act_dim=dims[1] if dims else None,
        max_episode_steps=limit,
        can_terminate=terminates,
        ppo_source="tuned" if source == "tuned" else "generic",
        ppo_defaults=dataclasses.asdict(params),
    )


@router.get("", response_model=list[EnvPublic])
def list_envs(settings: SettingsDep, _: Labeler) -> list[EnvPublic]:
    """Every allowed task (patterns such as ``my_robots:*`` are not listed),
    with its widths, time limit, termination and PPO defaults."""
    return [_public(e) for e in listed_envs(settings.allowed_envs)]


@router.get("/{env_id:path}", response_model=EnvPublic)
def get_env(env_id: str, settings: SettingsDep, _: Labeler) -> EnvPublic:
    """One allowed task (ids may contain ``/``, e.g. ``pcail/USVRecon-v0``)."""
    allowed = settings.allowed_envs
    if not env_allowed(env_id, allowed) or "*" in env_id:
        raise HTTPException(
            status.HTTP_404_NOT_FOUND,
            f"unknown environment {env_id!r}; choose from "
            f"{', '.join(listed_envs(allowed))}",
        )
    return _public(env_id)
