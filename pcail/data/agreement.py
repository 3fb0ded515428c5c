"""How far labelers agree, and what their answers resolve to.

Answers are a ratings matrix ``R`` of shape (items, labelers), 0 (sub-optimal)
or 1 (optimal), NaN where a labeler did not label an item.

Consensus rules (:func:`consensus`), per item with answers ``a_1..a_k``:

- ``majority``: the value more than half of the answers give; a tie goes to
  review (two labelers who disagree are a tie);
- ``unanimous``: the value when every answer gives it, else review.

An item with one answer resolves to it under both rules. A reviewer's
decision overrides the rule.

Agreement (:func:`agreement`), computed with maintained libraries:

- Cohen's kappa per pair of labelers on the items both answered,
  ``kappa = (p_o - p_e) / (1 - p_e)`` (``sklearn.metrics.cohen_kappa_score``);
- Krippendorff's alpha (nominal) over all labelers and items, missing
  answers allowed, ``alpha = 1 - D_o / D_e`` (the ``krippendorff`` package);
- each labeler's agreement with the consensus: the share of their answers on
  overlapped items (two or more answers) whose consensus is decided that
  equal it, and the 2 x 2 confusion matrix of consensus (rows) against their
  answer (columns) on those items (``sklearn.metrics.confusion_matrix``);
- accuracy on gold items: the share of their gold answers equal to the
  ground-truth label.

A statistic that is undefined (fewer than two shared items, or no variation
at all, where kappa is 0/0) is None, never NaN.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Sequence
from typing import Literal

import numpy as np

Rule = Literal["majority", "unanimous"]
RULES: tuple[Rule, ...] = ("majority", "unanimous")


def consensus(answers: Sequence[float], rule: Rule) -> float | None:
    """The label ``answers`` resolve to under ``rule``; None: to review.

    Args:
        answers: One item's binary answers (0 or 1), at least one.
        rule: ``majority`` or ``unanimous``.

    Raises:
        ValueError: For an unknown rule or no answers.
    """
    if rule not in RULES:
        raise ValueError(f"rule: expected one of {', '.join(RULES)}, got {rule!r}")
    if not answers:
        raise ValueError("consensus of no answers")
    ones = sum(1 for a in answers if a >= 0.5)
    zeros = len(answers) - ones
    if rule == "unanimous":
        return 1.0 if zeros == 0 else 0.0 if ones == 0 else None
    return 1.0 if ones > zeros else 0.0 if zeros > ones else None


def consensus_of(ratings: np.ndarray, rule: Rule) -> np.ndarray:
    """:func:`consensus` of every row of ``ratings``; NaN: unanswered or review."""
    out = np.full(len(ratings), np.nan)
    for i, row in enumerate(ratings):
        given = row[~np.isnan(row)]
        if len(given):
            value = consensus(given.tolist(), rule)
            out[i] = np.nan if value is None else value
    return out


@dataclasses.dataclass(frozen=True)
class PairKappa:
    """Cohen's kappa of two labelers on the items both answered."""

    a: str
    b: str
    items: int
    kappa: float | None
    observed: float | None
    """Share of those items with equal answers."""


@dataclasses.dataclass(frozen=True)
class LabelerAgreement:
    """One labeler against the consensus (and the gold items, if any)."""

    labeler: str
    answered: int
    overlapped: int
    """Answered items with two or more answers and a decided consensus."""
    with_consensus: float | None
    confusion: list[list[int]]
    """Rows: consensus 0, 1; columns: this labeler's answer 0, 1."""
    gold_items: int
    gold_accuracy: float | None


@dataclasses.dataclass(frozen=True)
class Agreement:
    """A campaign's agreement figures (module docstring)."""

    labelers: list[str]
    items: int
    overlapped: int
    """Items with two or more answers."""
    pairs: list[PairKappa]
    krippendorff_alpha: float | None
    per_labeler: list[LabelerAgreement]

    def to_dict(self) -> dict[str, object]:
        return dataclasses.asdict(self)


def _defined(x: float) -> float | None:
    return None if x is None or math.isnan(x) else float(x)


def _alpha(ratings: np.ndarray) -> float | None:
    import krippendorff

    pairable = (~np.isnan(ratings)).sum(1) >= 2
    if pairable.sum() < 1:
        return None
    values = ratings[pairable]
    if len(np.unique(values[~np.isnan(values)])) < 2:
        return None
    alpha = krippendorff.alpha(
        reliability_data=values.T, level_of_measurement="nominal"
    )
    return _defined(float(alpha))


def agreement(
    ratings: np.ndarray,
    labelers: Sequence[str],
    rule: Rule = "majority",
    *,
    resolved: np.ndarray | None = None,
    gold: np.ndarray | None = None,
) -> Agreement:
    """Every figure of the module docstring.

    Args:
        ratings: Answers, shape (items, labelers), 0/1 or NaN.
        labelers: Their names, one per column.
        rule: The consensus rule.
        resolved: The consensus to compare with, shape (items,), NaN where
            undecided (default: ``consensus_of(ratings, rule)``); a campaign
            passes its reviewers' decisions in.
        gold: Ground-truth labels, shape (items,), NaN for non-gold items.
    """
    from sklearn.metrics import cohen_kappa_score, confusion_matrix

    ratings = np.asarray(ratings, dtype=float).reshape(-1, len(labelers))
    answered = ~np.isnan(ratings)
    multi = answered.sum(1) >= 2
    cons = consensus_of(ratings, rule) if resolved is None else np.asarray(resolved)
    pairs = []
    for i, j in itertools.combinations(range(len(labelers)), 2):
        both = answered[:, i] & answered[:, j]
        a, b = ratings[both, i], ratings[both, j]
        kappa = None
        if both.sum() >= 2 and len(np.unique(np.concatenate([a, b]))) > 1:
            kappa = _defined(float(cohen_kappa_score(a, b, labels=[0.0, 1.0])))
        pairs.append(
            PairKappa(
                labelers[i],
                labelers[j],
                int(both.sum()),
                kappa,
                float(np.mean(a == b)) if both.any() else None,
            )
        )
    per = []
    for j, name in enumerate(labelers):
        mine = answered[:, j] & multi & ~np.isnan(cons)
        confusion = (
            confusion_matrix(cons[mine], ratings[mine, j], labels=[0.0, 1.0])
            if mine.any()
            else np.zeros((2, 2), dtype=int)
        )
        on_gold = (
            answered[:, j] & ~np.isnan(gold)
            if gold is not None
            else np.zeros(len(ratings), bool)
        )
        per.append(
            LabelerAgreement(
                labeler=name,
                answered=int(answered[:, j].sum()),
                overlapped=int(mine.sum()),
                with_consensus=float(np.mean(ratings[mine, j] == cons[mine]))
                if mine.any()
                else None,
                confusion=confusion.astype(int).tolist(),
                gold_items=int(on_gold.sum()),
                gold_accuracy=float(np.mean(ratings[on_gold, j] == gold[on_gold]))
                if gold is not None and on_gold.any()
                else None,
            )
        )
    return Agreement(
        labelers=list(labelers),
        items=len(ratings),
        overlapped=int(multi.sum()),
        pairs=pairs,
        krippendorff_alpha=_alpha(ratings),
        per_labeler=per,
    )
