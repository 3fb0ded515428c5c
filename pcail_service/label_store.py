"""Label-set storage: segment edits that keep history, versions, coverage, export."""

from __future__ import annotations

from collections import Counter
from typing import Any

import numpy as np
from sqlalchemy import func, select
from sqlalchemy.orm import Session

from pcail.data import Dataset
from pcail.data.label_sets import LabelSet, Segment
from pcail_service import models
from pcail_service.models import utcnow
from pcail_service.schemas.labels import Coverage, LabelerCoverage, SegmentBase


def current_segments(session: Session, label_set_id: int) -> list[models.LabelSegment]:
    """The live segments of a label set, by trajectory then start."""
    stmt = (
        select(models.LabelSegment)
        .where(
            models.LabelSegment.label_set_id == label_set_id,
            models.LabelSegment.superseded_at.is_(None),
        )
        .order_by(models.LabelSegment.trajectory, models.LabelSegment.t0)
    )
    return list(session.scalars(stmt))


def supersede(segment: models.LabelSegment, user_id: int | None) -> None:
    """Close a segment; it stays as history."""
    segment.superseded_at = utcnow()
    segment.superseded_by_id = user_id


def new_version(
    session: Session, source: models.LabelSet, user_id: int | None
) -> models.LabelSet:
    """A new, editable version with a copy of the source's live segments."""
    top = session.scalar(
        select(func.max(models.LabelSet.version)).where(
            models.LabelSet.dataset_id == source.dataset_id,
            models.LabelSet.name == source.name,
        )
    )
    version = models.LabelSet(
        dataset_id=source.dataset_id,
        name=source.name,
        version=(top or 0) + 1,
        parent_id=source.id,
        target_fraction=source.target_fraction,
        created_by_id=user_id,
    )
    session.add(version)
    session.flush()
    for seg in current_segments(session, source.id):
        session.add(
            models.LabelSegment(
                label_set_id=version.id,
                trajectory=seg.trajectory,
                t0=seg.t0,
                t1=seg.t1,
                label=seg.label,
                created_by_id=seg.created_by_id,
            )
        )
    return version


def overlapping(
    session: Session, label_set_id: int, seg: SegmentBase, ignore: int | None = None
) -> models.LabelSegment | None:
    """A live segment of the same trajectory that ``seg`` would overlap."""
    for other in current_segments(session, label_set_id):
        if (
            other.id != ignore
            and other.trajectory == seg.trajectory
            and other.t0 < seg.t1
            and seg.t0 < other.t1
        ):
            return other
    return None


def coverage(session: Session, label_set: models.LabelSet, total: int) -> Coverage:
    """Transitions covered by live segments (which never overlap)."""
    segments = current_segments(session, label_set.id)
    labeled = sum(s.t1 - s.t0 for s in segments)
    optimal = sum(s.t1 - s.t0 for s in segments if s.label >= 0.5)
    fraction = labeled / total if total else 0.0
    steps: Counter[str | None] = Counter()
    counts: Counter[str | None] = Counter()
    for s in segments:
        steps[s.author] += s.t1 - s.t0
        counts[s.author] += 1
    return Coverage(
        labeled=labeled,
        total=total,
        fraction=fraction,
        target_fraction=label_set.target_fraction,
        reached=fraction >= label_set.target_fraction,
        optimal=optimal,
        suboptimal=labeled - optimal,
        labelers=[
            LabelerCoverage(author=author, segments=counts[author], labeled=n)
            for author, n in steps.most_common()
        ],
    )


def step_labels(data: Dataset, segments: list[models.LabelSegment]) -> np.ndarray:
    """Per-row labels of ``data``, shape (N,), NaN where no live segment covers it."""
    labels = np.full(len(data), np.nan)
    for s in segments:
        begin = int(data.episode_starts[s.trajectory])
        labels[begin + s.t0 : begin + s.t1] = s.label
    return labels


def export(session: Session, label_set: models.LabelSet) -> dict[str, Any]:
    """The label file a worker hands to training (``pcail.data.label_sets`` format)."""
    dataset = session.get(models.Dataset, label_set.dataset_id)
    segments = tuple(
        Segment(
            traj=s.trajectory,
            t0=s.t0,
            t1=s.t1,
            value=s.label,
            labeler=s.author or "unknown",
            labeled_at=s.created_at.isoformat(timespec="seconds").replace(
                "+00:00", "Z"
            ),
        )
        for s in current_segments(session, label_set.id)
    )
    return LabelSet(
        segments=segments,
        dataset_hash=dataset.content_hash if dataset else None,
        version=label_set.version,
        created_at=label_set.created_at.isoformat(timespec="seconds").replace(
            "+00:00", "Z"
        ),
        meta={"label_set_id": label_set.id, "name": label_set.name},
    ).to_dict()
