"""Label sets (versioned) and their segments (history kept)."""

from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, model_validator

MAX_ID = 2**31 - 1
"""Largest id or step index (PostgreSQL's integer)."""


class LabelSetBase(BaseModel):
    """A label set's name and the labeled fraction it aims at."""

    name: str = Field(min_length=1, max_length=200)
    target_fraction: float = Field(default=0.2, ge=0.0, le=1.0)


class LabelSetCreate(LabelSetBase):
    """A new, empty label set of a dataset."""

    dataset_id: int


class LabelSetPublic(LabelSetBase):
    """A label-set version."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    dataset_id: int
    version: int
    parent_id: int | None
    frozen: bool
    provenance: dict[str, Any] = Field(
        default={},
        description="A frozen campaign's rule and labelers, or an imported file.",
    )
    created_by_id: int | None
    created_at: datetime


class SegmentBase(BaseModel):
    """Steps ``[t0, t1)`` of trajectory ``trajectory`` carry ``label``."""

    trajectory: int = Field(ge=0, le=MAX_ID)
    t0: int = Field(ge=0, le=MAX_ID)
    t1: int = Field(gt=0, le=MAX_ID)
    label: float = Field(ge=0.0, le=1.0, description="1 optimal, 0 sub-optimal")

    @model_validator(mode="after")
    def _span(self) -> SegmentBase:
        if self.t1 <= self.t0:
            raise ValueError("t1 must be greater than t0")
        return self


class SegmentCreate(SegmentBase):
    """A segment to add."""


class SegmentUpdate(BaseModel):
    """An edit of a segment; absent fields keep their value."""

    t0: int | None = Field(default=None, ge=0, le=MAX_ID)
    t1: int | None = Field(default=None, gt=0, le=MAX_ID)
    label: float | None = Field(default=None, ge=0.0, le=1.0)


class SegmentPublic(SegmentBase):
    """A segment and who made it when; superseded ones are history."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    label_set_id: int
    replaces_id: int | None
    created_by_id: int | None
    author: str | None = Field(description="E-mail of the user who made this row.")
    created_at: datetime
    superseded_at: datetime | None


class LabelerCoverage(BaseModel):
    """One labeler's share of the live segments."""

    author: str | None
    segments: int
    labeled: int


class Coverage(BaseModel):
    """How much of the dataset the label set covers, against its target."""

    labeled: int
    total: int
    fraction: float
    target_fraction: float
    reached: bool
    optimal: int
    suboptimal: int
    labelers: list[LabelerCoverage] = Field(
        description="Labeled steps per author, most first."
    )


class TrajectoryUncertainty(BaseModel):
    """How unsure the current confidence estimate is about one trajectory."""

    model_config = ConfigDict(from_attributes=True)

    trajectory: int
    length: int
    labeled: int = Field(description="Labeled steps.")
    uncertainty: float = Field(
        description="Mean binary entropy (bits) of the estimate over its steps."
    )
    estimate: float | None = Field(
        description="Mean estimated confidence of its unlabeled steps."
    )


class Suggestion(BaseModel):
    """The trajectory to label next and the ranking it heads."""

    trajectory: int | None = Field(
        description="Most uncertain trajectory; None when all are labeled."
    )
    rule: str
    ranking: list[TrajectoryUncertainty]
