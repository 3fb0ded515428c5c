"""Registered demonstration datasets and their trajectories."""

from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, ConfigDict, Field


class DatasetBase(BaseModel):
    """A dataset's name and, when the file does not say, its task."""

    name: str = Field(min_length=1, max_length=200)
    env_id: str | None = Field(
        default=None, description="Task; required when the file does not name one."
    )


class DatasetCreate(DatasetBase):
    """Register a file the server can read."""

    path: str = Field(min_length=1, max_length=4096)


class DatasetPublic(BaseModel):
    """A registered dataset with its statistics."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    name: str
    env_id: str
    source: str
    path: str
    content_hash: str
    n_transitions: int
    n_trajectories: int
    obs_dim: int
    act_dim: int
    structured: bool
    stats: dict[str, Any]
    provenance: dict[str, Any]
    created_at: datetime


class TrajectoryPublic(BaseModel):
    """Where a trajectory lies in its dataset, and its summary."""

    model_config = ConfigDict(from_attributes=True)

    index: int
    start: int
    length: int
    ret: float | None
    confidence_mean: float | None
    meta: dict[str, Any]


class TrajectoryArrays(BaseModel):
    """A trajectory's per-step arrays, every ``stride``-th step when downsampled."""

    index: int
    stride: int
    steps: list[int]
    obs: list[list[float]]
    acts: list[list[float]]
    rews: list[float] | None = None
    confidence: list[float] | None = None


class SourceSummary(BaseModel):
    """The trajectories of one demonstrator (``traj_meta`` names it)."""

    model_config = ConfigDict(from_attributes=True)

    name: str
    trajectories: int
    transitions: int
    mean_return: float | None
    mean_confidence: float | None = Field(
        description="Ground-truth confidence; None for labelers."
    )


class DatasetSummary(BaseModel):
    """Figures of a dataset as a whole and per source (``pcail data info``)."""

    trajectories: int
    transitions: int
    length_min: int
    length_mean: float
    length_max: int
    return_mean: float | None
    return_std: float | None
    return_min: float | None
    return_max: float | None
    sources: list[SourceSummary]
    confidence_mean: float | None = Field(
        description="Ground-truth confidence; None for labelers."
    )
