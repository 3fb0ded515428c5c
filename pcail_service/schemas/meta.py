"""Algorithms, environments and service health."""

from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, Field


class ConfigField(BaseModel):
    """One field of the training config, for generated forms.

    ``minimum``/``maximum`` are the range the config checks enforce
    (``exclusive_minimum``: the value must be above it); ``choices`` lists
    the values of a ``Literal`` field; ``required`` fields have no default.
    """

    name: str
    group: str
    type: str
    default: Any
    doc: str
    required: bool = False
    nullable: bool = False
    choices: list[str] | None = None
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: bool = False


class AlgorithmPublic(BaseModel):
    """A training method and the config fields its form sets (its own params only)."""

    name: str
    reads_labels: bool = Field(
        description="Reads labels: a label set, or labels simulated at "
        "label_fraction from ground-truth confidence."
    )
    needs_next_obs: bool = Field(description="Cannot train on bare state-action pairs.")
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
