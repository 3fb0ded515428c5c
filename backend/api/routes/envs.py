"""The tasks runs can train on."""

from __future__ import annotations

import dataclasses

from fastapi import APIRouter, HTTPException, status

from backend.deps import Labeler
from backend.schemas.meta import EnvPublic
from pcail.config import ENV_IDS, PPO_DEFAULTS
from pcail.data.env_ids import env_dims

router = APIRouter(prefix="/envs", tags=["envs"])


def _public(env_id: str) -> EnvPublic:
    dims = env_dims(env_id)
    return EnvPublic(
        env_id=env_id,
        obs_dim=dims[0] if dims else None,
        act_dim=dims[1] if dims else None,
        ppo_defaults=dataclasses.asdict(PPO_DEFAULTS[env_id]),
    )


@router.get("", response_model=list[EnvPublic])
def list_envs(_: Labeler) -> list[EnvPublic]:
    """Every task, with its widths and PPO defaults."""
    return [_public(e) for e in ENV_IDS]


@router.get("/{env_id:path}", response_model=EnvPublic)
def get_env(env_id: str, _: Labeler) -> EnvPublic:
    """One task (ids may contain ``/``, e.g. ``pcail/USVRecon-v0``)."""
    if env_id not in ENV_IDS:
        raise HTTPException(
            status.HTTP_404_NOT_FOUND,
            f"unknown environment {env_id!r}; choose from {', '.join(ENV_IDS)}",
        )
    return _public(env_id)
