"""Launch presets per task, with expected durations (``backend.presets``)."""

from __future__ import annotations

import dataclasses

from fastapi import APIRouter
from pydantic import BaseModel

from backend import presets
from backend.deps import Labeler
from pcail.config import ENV_IDS, PPO_DEFAULTS, AlgoParams

router = APIRouter(prefix="/presets", tags=["envs"])


class PresetPublic(BaseModel):
    """A budget of a task: what to fill in and about how long it takes."""

    name: str
    label: str
    total_timesteps: int
    eval_every: int
    iterations: int
    expected_s: float
    explanation: str


class TaskPresets(BaseModel):
    """A task's presets, its speed and PCAIL's schedule window."""

    env_id: str
    steps_per_s: float
    speed_source: str
    steps_per_iteration: int
    schedule_window: int
    presets: list[PresetPublic]


@router.get("", response_model=list[TaskPresets])
def list_presets(_: Labeler) -> list[TaskPresets]:
    """Every task's launch presets (quick, standard, paper) at its PPO defaults.

    Expected times come from the measured training speed (``steps_per_s``,
    ``speed_source`` says whether it was measured on that task).
    """
    out = []
    for env_id in ENV_IDS:
        rate, _measured, source = presets.speed_of(env_id)
        ppo = PPO_DEFAULTS[env_id]
        out.append(
            TaskPresets(
                env_id=env_id,
                steps_per_s=rate,
                speed_source=source,
                steps_per_iteration=ppo.n_envs * ppo.n_steps,
                schedule_window=AlgoParams().window,
                presets=[
                    PresetPublic(**dataclasses.asdict(p))
                    for p in presets.presets_for(env_id)
                ],
            )
        )
    return out
