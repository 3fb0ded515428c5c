"""Algorithms, environments and service health."""

from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel


class ConfigField(BaseModel):
    """One field of the training config, for generated forms."""

    name: str
    group: str
    type: str
    default: Any
    doc: str


class AlgorithmPublic(BaseModel):
    """A training method and every config field a form can set."""

    name: str
    fields: list[ConfigField]


class EnvPublic(BaseModel):
    """A task with its widths (when known) and its PPO defaults."""

    env_id: str
    obs_dim: int | None
    act_dim: int | None
    ppo_defaults: dict[str, Any]


class WorkerPublic(BaseModel):
    """A worker that heartbeats, and the run it is on."""

    hostname: str
    started_at: datetime
    heartbeat_at: datetime
    run_id: int | None
    alive: bool


class Health(BaseModel):
    """Whether the database and broker answer, and which workers are alive."""

    status: str
    database: str
    broker: str
    workers: list[WorkerPublic]
