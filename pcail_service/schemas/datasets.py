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
    path: str | None = Field(
        default=None, description="The file on the server; absent for labelers."
    )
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
    ret: float | None = Field(
        default=None, description="The trajectory's return; absent for labelers."
    )
    confidence_mean: float | None
    meta: dict[str, Any]


class TrajectoryArrays(BaseModel):
    """A trajectory's per-step arrays, every ``stride``-th step when downsampled."""

    index: int
    stride: int
    steps: list[int]
    obs: list[list[float]]
    acts: list[list[float]]
    rews: list[float] | None = Field(
        default=None, description="True per-step rewards; absent for labelers."
    )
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
    return_mean: float | None = Field(default=None, description="Absent for labelers.")
    return_std: float | None = Field(default=None, description="Absent for labelers.")
    return_min: float | None = Field(default=None, description="Absent for labelers.")
    return_max: float | None = Field(default=None, description="Absent for labelers.")
    sources: list[SourceSummary]
    confidence_mean: float | None = Field(
        description="Ground-truth confidence; None for labelers."
    )
