"""Runs, their metric series and rollouts."""

from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, field_validator

from pcail_service.models import RunStatus


class RunBase(BaseModel):
    """What a person names a run by."""

    name: str = Field(default="", max_length=200)


class RunCreate(RunBase):
    """A run to launch: a TrainConfig as JSON, optionally on a registered dataset.

    With ``dataset_id`` the config's ``dataset`` may be left out; with
    ``label_set_id`` the run trains on that label-set version (frozen by it).
    """

    config: dict[str, Any]
    dataset_id: int | None = Field(default=None, ge=1, le=2**31 - 1)
    label_set_id: int | None = Field(default=None, ge=1, le=2**31 - 1)


class RunClone(RunBase):
    """A copy of a run with changes merged into its config (nested objects merge)."""

    changes: dict[str, Any] = Field(default_factory=dict)


class RunState(RunBase):
    """What both the run list and a run's page show: where the run is in its
    lifecycle and its result."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    algo: str
    env_id: str
    status: RunStatus
    tags: list[str]
    dataset_id: int | None
    label_set_id: int | None
    sweep_id: int | None
    parent_id: int | None
    created_by_id: int | None
    created_at: datetime
    queued_at: datetime | None
    started_at: datetime | None
    finished_at: datetime | None
    heartbeat_at: datetime | None
    worker: str | None
    attempt: int
    cancel_requested: bool
    progress_done: int
    progress_total: int
    error: str | None
    score: float | None
    iterations: int | None
    timesteps: int | None

    @field_validator("tags", mode="before")
    @classmethod
    def _tag_names(cls, value: Any) -> Any:
        return [getattr(t, "tag", t) for t in value]


class RunPublic(RunState):
    """A run in full: its config, traceback and note besides its state."""

    config: dict[str, Any]
    resume: bool
    traceback: str | None
    notes: str = ""


class RunSummary(RunState):
    """A run as the run list shows it: no config, traceback or notes (those are
    on ``GET /runs/{id}``), its seed lifted out of the config."""

    seed: int | None


class RunNotes(BaseModel):
    """A run's note (plain text, shown on its page)."""

    notes: str = Field(max_length=20_000)


class MetricSeries(BaseModel):
    """One metric's points after ``since``; bucket means and extremes if downsampled."""

    key: str
    steps: list[int]
    values: list[float]
    mins: list[float] | None = None
    maxs: list[float] | None = None
    downsampled: bool = False


class RunMetrics(BaseModel):
    """Series of one run; ``last_step`` is the ``since`` of the next poll."""

    run_id: int
    series: list[MetricSeries]
    last_step: int | None


class RunLog(BaseModel):
    """The last part of a run's log file."""

    run_id: int
    size: int
    truncated: bool
    text: str


class RolloutPublic(BaseModel):
    """A recorded evaluation episode."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    run_id: int
    step: int
    episode: int
    ret: float | None
    length: int | None
    info: dict[str, Any]
    created_at: datetime
