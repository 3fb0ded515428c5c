"""Sweeps: a grid of algorithms x environments x seeds x any config fields."""

from __future__ import annotations

from datetime import datetime
from typing import Annotated, Any

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    StringConstraints,
    field_validator,
)


class SweepBase(BaseModel):
    """A sweep's name."""

    name: str = Field(min_length=1, max_length=200)


SWEPT_FIELD = r"^[a-z][a-z0-9_]*(\.[a-z][a-z0-9_]*)?$"
"""A swept config field: a TrainConfig field or ``ppo.<field>`` /
``params.<field>``."""

NOT_SWEPT = frozenset({"algo", "env_id", "seed", "dataset", "label_file"})
"""Fields with their own axis (algos, envs, seeds, datasets) or none."""

Scalar = str | int | float | bool | None


class SweepCreate(SweepBase):
    """The grid: one run per (algo, env, seed, values of ``fields``) on ``base``.

    ``datasets`` gives the dataset of each environment (default: ``base``'s).
    ``fields`` sweeps any other config field, dotted for the nested groups
    (``params.disc_lr``, ``ppo.n_steps``, ``label_fraction``), over a list of
    values; several fields make a grid of every combination.
    """

    base: dict[str, Any] = Field(default_factory=dict)
    algos: list[str] = Field(min_length=1, max_length=20)
    envs: list[str] = Field(min_length=1, max_length=20)
    seeds: list[int] = Field(default=[0], min_length=1, max_length=50)
    datasets: dict[str, str] = Field(default_factory=dict)
    fields: dict[
        Annotated[str, StringConstraints(pattern=SWEPT_FIELD, max_length=80)],
        Annotated[list[Scalar], Field(min_length=1, max_length=20)],
    ] = Field(default_factory=dict, max_length=6)

    @field_validator("fields")
    @classmethod
    def _own_axes(cls, value: dict[str, list[Scalar]]) -> dict[str, list[Scalar]]:
        for name in value:
            if name in NOT_SWEPT:
                raise ValueError(
                    f"{name} is not swept through fields (algo, env_id, seed and "
                    "dataset have their own lists; label files are refused)"
                )
        return value


class SweepPublic(SweepBase):
    """A sweep with its runs' ids and how many are in each status."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    base_config: dict[str, Any]
    grid: dict[str, Any]
    created_at: datetime
    run_ids: list[int] = Field(default_factory=list)
    status_counts: dict[str, int] = Field(default_factory=dict)
