"""Labeling campaigns: plan and assign items, queues, consensus, agreement, freezing.

Planning (:func:`plan`): every trajectory is cut into consecutive segments
of ``segment_length`` steps; a seeded shuffle of them is taken until
``fraction`` of the transitions is covered (whole segments). The first
``round(overlap * n)`` items of that order go to ``raters`` labelers each,
the rest to one, labelers taken round-robin so that the load is even.
``gold_items`` more segments (drawn from the rest) are hidden gold: every
labeler gets them, their label is the dataset's ground truth (a segment is
optimal when its mean confidence is at least
``pcail.data.label_sets.BINARY_THRESHOLD`` of the highest, as simulated labels
are), and only researchers ever see it.

An item is *pending* until every labeler assigned to it answered, then
*agreed* when the campaign's rule decides it
(:func:`pcail.data.agreement.consensus`), else *review* until a reviewer
*resolved* it. Freezing writes the decided items into a new, frozen
label-set version whose ``provenance`` names the rule and the labelers.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Sequence

import numpy as np
from sqlalchemy import func, select
from sqlalchemy.orm import Session

from pcail.data import Dataset
from pcail.data.agreement import Agreement, agreement, consensus
from pcail.data.label_formats import Item
from pcail.data.label_sets import BINARY_THRESHOLD
from pcail_service import models, suggest
from pcail_service.models import CampaignAnswer, CampaignItem, utcnow

MAX_ITEMS = 100_000
"""Most items a campaign may hold (planned or imported)."""


def segments_of(data: Dataset, segment_length: int) -> np.ndarray:
    """Every ``(trajectory, t0, t1)`` of consecutive segments, shape (n, 3)."""
    lengths = data.episode_ends - data.episode_starts
    rows = [
        (k, t0, min(t0 + segment_length, int(n)))
        for k, n in enumerate(lengths.tolist())
        for t0 in range(0, int(n), segment_length)
    ]
    return np.array(rows, dtype=np.int64).reshape(-1, 3)


def truth_label(data: Dataset, traj: int, t0: int, t1: int) -> float:
    """The ground-truth binary label of a segment (module docstring)."""
    assert data.confidence is not None
    begin = int(data.episode_starts[traj])
    best = float(data.confidence.max()) or 1.0
    mean = float(np.mean(data.confidence[begin + t0 : begin + t1]))
    return float(mean >= BINARY_THRESHOLD * best)


def plan(
    data: Dataset,
    *,
    fraction: float,
    segment_length: int,
    overlap: float,
    raters: int,
    labelers: Sequence[str],
    gold_items: int,
    seed: int,
) -> list[tuple[tuple[int, int, int], list[str], float | None]]:
    """The items of a new campaign: ``(span, labelers, gold label or None)``.

    Raises:
        ValueError: Naming the field when the plan cannot be made.
    """
    if raters > len(labelers):
        raise ValueError(
            f"raters: {raters} labelers per overlapped item, but only "
            f"{len(labelers)} labeler(s) are assigned"
        )
    if gold_items and data.confidence is None:
        raise ValueError(
            "gold_items: the dataset has no ground-truth confidence to score against"
        )
    segs = segments_of(data, segment_length)
    order = np.random.default_rng(seed).permutation(len(segs))
    sizes = segs[order, 2] - segs[order, 1]
    target = max(1, math.ceil(fraction * len(data)))
    n_take = int(np.searchsorted(np.cumsum(sizes), target, side="left")) + 1
    n_take = min(n_take, len(segs))
    if n_take + gold_items > min(len(segs), MAX_ITEMS):
        raise ValueError(
            f"gold_items: {n_take} items plus {gold_items} gold exceed the "
            f"{min(len(segs), MAX_ITEMS)} segments available"
        )
    n_overlap = round(overlap * n_take)
    out: list[tuple[tuple[int, int, int], list[str], float | None]] = []
    turn = 0
    for rank, k in enumerate(order[:n_take]):
        count = raters if rank < n_overlap else 1
        who = [labelers[(turn + j) % len(labelers)] for j in range(count)]
        turn += count
        out.append((tuple(int(x) for x in segs[k]), who, None))  # type: ignore[arg-type]
    for k in order[n_take : n_take + gold_items]:
        span = tuple(int(x) for x in segs[k])
        out.append((span, list(labelers), truth_label(data, *span)))  # type: ignore[arg-type]
    return out


def items_of(session: Session, campaign_id: int) -> list[CampaignItem]:
    """A campaign's items in queue order."""
    stmt = (
        select(CampaignItem)
        .where(CampaignItem.campaign_id == campaign_id)
        .order_by(CampaignItem.position)
    )
    return list(session.scalars(stmt))


def answers_of(session: Session, campaign_id: int) -> dict[int, list[CampaignAnswer]]:
    """Every assignment of a campaign, by item id."""
    stmt = (
        select(CampaignAnswer)
        .join(CampaignItem, CampaignAnswer.item_id == CampaignItem.id)
        .where(CampaignItem.campaign_id == campaign_id)
        .order_by(CampaignAnswer.id)
    )
    out: dict[int, list[CampaignAnswer]] = defaultdict(list)
    for row in session.scalars(stmt):
        out[row.item_id].append(row)
    return out


def decide(
    item: CampaignItem, answers: Sequence[CampaignAnswer], rule: str
) -> tuple[str, float | None]:
    """An item's status and decided label (module docstring)."""
    if item.resolution is not None:
        return "resolved", item.resolution
    given = [a.label for a in answers if a.label is not None]
    if not answers or len(given) < len(answers):
        return "pending", None
    value = consensus(given, rule)  # type: ignore[arg-type]
    return ("agreed", value) if value is not None else ("review", None)


def status_counts(
    items: Sequence[CampaignItem], answers: dict[int, list[CampaignAnswer]], rule: str
) -> dict[str, int]:
    """Items per status."""
    counts = dict.fromkeys(("pending", "agreed", "review", "resolved"), 0)
    for item in items:
        counts[decide(item, answers.get(item.id, []), rule)[0]] += 1
    return counts


def labelers_of(answers: dict[int, list[CampaignAnswer]]) -> list[str]:
    """Every labeler of a campaign, in order of first assignment."""
    seen: dict[str, None] = {}
    for rows in answers.values():
        for a in rows:
            seen.setdefault(a.labeler, None)
    return list(seen)


def progress(answers: dict[int, list[CampaignAnswer]]) -> dict[str, tuple[int, int]]:
    """``labeler -> (assigned, answered)``."""
    out: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    for rows in answers.values():
        for a in rows:
            out[a.labeler][0] += 1
            out[a.labeler][1] += a.label is not None
    return {k: (v[0], v[1]) for k, v in out.items()}


def queue_order(
    data: Dataset | None,
    items: Sequence[CampaignItem],
    answers: dict[int, list[CampaignAnswer]],
    content_hash: str,
) -> dict[int, int]:
    """Rank of every trajectory in the uncertainty suggestion (``suggest``)
    given the campaign's answers so far (an item's label: the mean of its
    answers); empty without the dataset."""
    if data is None:
        return {}
    labels = np.full(len(data), np.nan)
    key_rows = []
    for item in items:
        given = [a.label for a in answers.get(item.id, []) if a.label is not None]
        if item.resolution is not None:
            given = [item.resolution]
        if given:
            begin = int(data.episode_starts[item.trajectory])
            labels[begin + item.t0 : begin + item.t1] = float(np.mean(given))
            key_rows.append((item.trajectory, item.t0, item.t1, float(np.mean(given))))
    ranking = suggest.cached_rank(
        (content_hash, "campaign", tuple(key_rows)), data, labels
    )
    return {r.trajectory: rank for rank, r in enumerate(ranking)}


def next_for(
    labeler: str,
    items: Sequence[CampaignItem],
    answers: dict[int, list[CampaignAnswer]],
    ranks: dict[int, int],
) -> CampaignItem | None:
    """The labeler's next unanswered item: the most uncertain trajectory first
    (``ranks``; unranked ones last), then queue position."""
    mine = [
        item
        for item in items
        if any(
            a.labeler == labeler and a.label is None for a in answers.get(item.id, [])
        )
    ]
    if not mine:
        return None
    return min(mine, key=lambda i: (ranks.get(i.trajectory, len(ranks)), i.position))


def ratings(
    items: Sequence[CampaignItem],
    answers: dict[int, list[CampaignAnswer]],
    labelers: Sequence[str],
    rule: str,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Answers (items x labelers, NaN missing), decided labels and gold labels."""
    column = {name: j for j, name in enumerate(labelers)}
    table = np.full((len(items), len(labelers)), np.nan)
    decided = np.full(len(items), np.nan)
    gold = np.full(len(items), np.nan)
    for i, item in enumerate(items):
        rows = answers.get(item.id, [])
        for a in rows:
            if a.label is not None:
                table[i, column[a.labeler]] = a.label
        value = decide(item, rows, rule)[1]
        decided[i] = np.nan if value is None else value
        gold[i] = np.nan if item.gold is None else item.gold
    return table, decided, gold


def campaign_agreement(session: Session, campaign: models.Campaign) -> Agreement:
    """:func:`pcail.data.agreement.agreement` of a campaign's answers, against
    its decided labels (reviewers' decisions included) and its gold items."""
    items = items_of(session, campaign.id)
    answers = answers_of(session, campaign.id)
    names = labelers_of(answers)
    table, decided, gold = ratings(items, answers, names, campaign.rule)
    return agreement(table, names, campaign.rule, resolved=decided, gold=gold)  # type: ignore[arg-type]


def export_items(session: Session, campaign: models.Campaign) -> list[Item]:
    """A campaign's items with every answer, as ``pcail.data.label_formats`` items."""
    answers = answers_of(session, campaign.id)
    return [
        Item(
            item.trajectory,
            item.t0,
            item.t1,
            {
                a.labeler: a.label
                for a in answers.get(item.id, [])
                if a.label is not None
            },
            item.gold,
            item.resolution,
        )
        for item in items_of(session, campaign.id)
    ]


def freeze(
    session: Session, campaign: models.Campaign, user_id: int
) -> models.LabelSet:
    """Write the decided items into a new frozen label-set version.

    Raises:
        ValueError: When items await review or none is decided.
    """
    items = items_of(session, campaign.id)
    answers = answers_of(session, campaign.id)
    decided = [
        (item, *decide(item, answers.get(item.id, []), campaign.rule)) for item in items
    ]
    review = sum(1 for _, status, _ in decided if status == "review")
    if review:
        raise ValueError(
            f"{review} item(s) await review: a reviewer resolves them before freezing"
        )
    kept = [(item, value) for item, _, value in decided if value is not None]
    if not kept:
        raise ValueError("no item is decided yet: nothing to freeze")
    top = session.scalar(
        select(func.max(models.LabelSet.version)).where(
            models.LabelSet.dataset_id == campaign.dataset_id,
            models.LabelSet.name == campaign.name,
        )
    )
    counts = status_counts(items, answers, campaign.rule)
    label_set = models.LabelSet(
        dataset_id=campaign.dataset_id,
        name=campaign.name,
        version=(top or 0) + 1,
        frozen=True,
        target_fraction=campaign.fraction,
        created_by_id=user_id,
        provenance={
            "campaign_id": campaign.id,
            "campaign": campaign.name,
            "rule": campaign.rule,
            "labelers": labelers_of(answers),
            "overlap": campaign.overlap,
            "raters": campaign.raters,
            "items": len(items),
            "labeled_items": len(kept),
            "left_out_pending": counts["pending"],
            "resolved_by_review": counts["resolved"],
        },
    )
    session.add(label_set)
    session.flush()
    for item, value in kept:
        session.add(
            models.LabelSegment(
                label_set_id=label_set.id,
                trajectory=item.trajectory,
                t0=item.t0,
                t1=item.t1,
                label=value,
                created_by_id=user_id,
            )
        )
    campaign.frozen_at = utcnow()
    campaign.label_set_id = label_set.id
    return label_set


def add_items(
    session: Session,
    campaign: models.Campaign,
    planned: Sequence[tuple[tuple[int, int, int], Sequence[str], float | None]],
    users: dict[str, int],
    given: Sequence[dict[str, float]] | None = None,
    resolutions: Sequence[float | None] | None = None,
) -> None:
    """Store planned (or imported) items and their assignments (and answers)."""
    now = utcnow()
    for position, (span, who, gold) in enumerate(planned):
        row = CampaignItem(
            campaign_id=campaign.id,
            position=position,
            trajectory=span[0],
            t0=span[1],
            t1=span[2],
            gold=gold,
            resolution=None if resolutions is None else resolutions[position],
        )
        session.add(row)
        session.flush()
        for name in who:
            label = None if given is None else given[position].get(name)
            session.add(
                CampaignAnswer(
                    item_id=row.id,
                    user_id=users.get(name),
                    labeler=name,
                    label=label,
                    answered_at=now if label is not None else None,
                )
            )
