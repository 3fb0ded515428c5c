"""Algorithms, environments and service health."""

from __future__ import annotations

from datetime import datetime
from typing import Any, Literal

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
    """A task: its widths, episode end and PPO defaults (None where unknown)."""

    env_id: str
    obs_dim: int | None
    act_dim: int | None
    max_episode_steps: int | None = Field(
        description="The time limit in steps; None when the task has none."
    )
    can_terminate: bool | None = Field(
        description="Whether episodes can end before the time limit (a fall, a "
        "goal reached); None when the task does not say."
    )
    ppo_source: Literal["tuned", "generic"] = Field(
        description="tuned: the project's PPO settings for this task; generic: "
        "GENERIC_PPO, for tasks without tuned ones."
    )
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
