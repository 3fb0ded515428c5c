"""Labeling campaigns: items with overlap, answers, agreement, review, freezing."""

from __future__ import annotations

from datetime import datetime
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from pcail_service.models import CampaignRule

ItemStatus = Literal["pending", "agreed", "review", "resolved"]


class CampaignBase(BaseModel):
    """What a researcher chooses when opening a campaign."""

    name: str = Field(min_length=1, max_length=200)
    fraction: float = Field(
        default=0.2, gt=0.0, le=1.0, description="Share of transitions to label."
    )
    segment_length: int = Field(default=20, ge=1, le=100_000)
    overlap: float = Field(
        default=0.2,
        ge=0.0,
        le=1.0,
        description="Share of items that `raters` labelers label (the rest: one).",
    )
    raters: int = Field(
        default=2, ge=2, le=20, description="Labelers per overlapped item."
    )
    rule: CampaignRule = CampaignRule.majority
    use_suggestion: bool = Field(
        default=True,
        description=(
            "Order each queue by the uncertainty suggestion (pcail_service.suggest)."
        ),
    )
    seed: int = Field(default=0, ge=0, le=2**31 - 1)


class CampaignCreate(CampaignBase):
    """A new campaign on a dataset, its labelers and its hidden gold items."""

    dataset_id: int = Field(ge=1, le=2**31 - 1)
    labelers: list[int] = Field(min_length=1, max_length=100, description="User ids.")
    gold_items: int = Field(
        default=0,
        ge=0,
        le=10_000,
        description="Hidden gold items, labeled by every labeler, scored against "
        "the dataset's ground truth (researchers see the scores, labelers never).",
    )


class Progress(BaseModel):
    """One labeler's assigned and answered items."""

    labeler: str
    assigned: int
    answered: int


class CampaignPublic(CampaignBase):
    """A campaign as its labelers and researchers see it."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    dataset_id: int
    created_at: datetime
    frozen_at: datetime | None
    label_set_id: int | None
    items: int = 0
    labelers: list[str] = []
    progress: list[Progress] = Field(
        default=[], description="Your own row for a labeler; every labeler's else."
    )
    status: dict[str, int] = Field(
        default={}, description="Items per status (researchers only)."
    )


class Answer(BaseModel):
    """One labeler's answer to an item."""

    labeler: str
    label: float | None
    answered_at: datetime | None


class ItemPublic(BaseModel):
    """An item: whoever it is assigned to sees the others' answers only once
    they answered it; a labeler never sees its status or gold label;
    researchers see everything on items they are not waiting to answer."""

    id: int
    trajectory: int
    t0: int
    t1: int
    your_label: float | None = None
    others: list[Answer] | None = Field(
        default=None, description="Other labelers' answers; None until you answer."
    )
    status: ItemStatus | None = Field(
        default=None, description="Researchers only (labelers: None)."
    )
    consensus: float | None = None
    gold: float | None = Field(default=None, description="Researchers only.")
    resolution: float | None = None


class AnswerCreate(BaseModel):
    """An answer: 1 optimal, 0 sub-optimal."""

    label: Literal[0, 1]


class Resolution(BaseModel):
    """A reviewer's decision on an item."""

    label: Literal[0, 1]


class PairKappaPublic(BaseModel):
    a: str
    b: str
    items: int
    kappa: float | None
    observed: float | None


class LabelerAgreementPublic(BaseModel):
    labeler: str
    answered: int
    overlapped: int
    with_consensus: float | None
    confusion: list[list[int]] = Field(
        description="Rows: consensus 0, 1; columns: the labeler's answer 0, 1."
    )
    gold_items: int
    gold_accuracy: float | None


class AgreementPublic(BaseModel):
    """A campaign's agreement figures (``pcail.data.agreement``)."""

    labelers: list[str]
    items: int
    overlapped: int
    pairs: list[PairKappaPublic]
    krippendorff_alpha: float | None
    per_labeler: list[LabelerAgreementPublic]
    status: dict[str, int]
    method: str


class LabelerOption(BaseModel):
    """A user a campaign can be assigned to."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    email: str
    role: str
