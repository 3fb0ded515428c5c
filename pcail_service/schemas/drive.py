"""Drive sessions, recording datasets and the practice summary."""

from __future__ import annotations

from datetime import datetime

from pydantic import BaseModel, ConfigDict, Field

MAX_TIME_SCALE = 20.0
"""Fastest allowed simulation clock (x the task's control rate)."""


class DriveTaskPublic(BaseModel):
    """A task that can be driven from the browser."""

    env_id: str
    control_period: float = Field(description="Seconds of simulated time per step.")
    max_steps: int
    inputs: list[str] = Field(description="What the operator controls.")


class RecordingDatasetCreate(BaseModel):
    """A new, empty dataset that driven episodes are recorded into."""

    name: str = Field(min_length=1, max_length=200)
    env_id: str = Field(min_length=1, max_length=64)


class DriveSessionCreate(BaseModel):
    """What to drive and where to record it."""

    env_id: str = Field(min_length=1, max_length=64)
    dataset_id: int = Field(ge=1, le=2**31 - 1)
    layout_seed: int | None = Field(
        default=None,
        ge=0,
        le=2**31 - 1,
        description="Seed of the scene; every episode of the session gets the "
        "same lake. None: a fresh scene per episode.",
    )
    time_scale: float = Field(
        default=1.0,
        ge=0.25,
        le=MAX_TIME_SCALE,
        description="Simulation speed: 1 steps at the task's control rate.",
    )


class DriveSessionPublic(BaseModel):
    """A drive session; connect its websocket to drive."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    user_id: int
    dataset_id: int
    env_id: str
    layout_seed: int | None
    time_scale: float
    created_at: datetime
    connected_at: datetime | None
    ended_at: datetime | None
    websocket: str = Field(
        description="Path of the websocket (add ?access_token=<bearer token>)."
    )


class PracticeEpisode(BaseModel):
    """One driven episode in an operator's practice."""

    session_id: int
    episode: int
    dataset_id: int
    trajectory: int | None
    outcome: str
    steps: int
    ret: float
    success: bool
    safe: bool = Field(description="No collision.")
    path_efficiency: float | None = Field(
        description="Path length / straight-line distance (successes only)."
    )
    min_clearance: float
    ended_at: datetime


class PracticeSummary(BaseModel):
    """An operator's episodes in order, and the task metrics over the finished ones.

    The rates leave out truncated episodes (stopped or interrupted).
    """

    user_id: int
    operator: str
    episodes: list[PracticeEpisode]
    finished: int
    success_rate: float | None
    path_efficiency: float | None
    safety_rate: float | None
