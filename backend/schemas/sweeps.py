"""Sweeps: a grid of algorithms x environments x seeds over a base config."""

from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, ConfigDict, Field


class SweepBase(BaseModel):
    """A sweep's name."""

    name: str = Field(min_length=1, max_length=200)


class SweepCreate(SweepBase):
    """The grid: one run per (algo, env, seed) on ``base`` with those three set.

    ``datasets`` gives the dataset of each environment (default: ``base``'s).
    """

    base: dict[str, Any] = Field(default_factory=dict)
    algos: list[str] = Field(min_length=1, max_length=20)
    envs: list[str] = Field(min_length=1, max_length=20)
    seeds: list[int] = Field(default=[0], min_length=1, max_length=50)
    datasets: dict[str, str] = Field(default_factory=dict)


class SweepPublic(SweepBase):
    """A sweep with its runs' ids and how many are in each status."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    base_config: dict[str, Any]
    grid: dict[str, Any]
    created_at: datetime
    run_ids: list[int] = Field(default_factory=list)
    status_counts: dict[str, int] = Field(default_factory=dict)
