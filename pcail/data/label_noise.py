"""Wrong labels on purpose: flipped segments and simulated labelers.

Two ways a simulated label set (:func:`pcail.data.label_sets.simulate_labels`)
is made noisy, both seeded by the caller's ``rng``:

- :func:`flip_labels`: ``round(share * n)`` of its ``n`` segments, drawn
  without replacement, get the other label (``y -> 1 - y``);
- :func:`labeler_consensus`: every segment is answered by ``labelers``
  simulated labelers, each right with probability ``accuracy``
  independently, and resolved by a consensus rule
  (:func:`pcail.data.agreement.consensus`); segments the rule sends to review
  are left out (nobody reviews a simulation). With two labelers at accuracy
  ``p`` and the majority rule, a segment is kept when both agree,
  ``p^2 + (1 - p)^2`` (0.745 at 0.85), and a kept label is wrong with
  probability ``(1 - p)^2 / (p^2 + (1 - p)^2)`` (0.030 at 0.85).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from pcail.data.agreement import Rule, consensus
from pcail.data.label_sets import LabelError, LabelSet


def flip_labels(
    labels: LabelSet, share: float, *, rng: np.random.Generator
) -> LabelSet:
    """A copy of ``labels`` with ``round(share * len(labels))`` segments flipped.

    Raises:
        LabelError: When ``share`` lies outside [0, 1].
    """
    if not 0.0 <= share <= 1.0:
        raise LabelError(f"label_flip must lie in [0, 1], got {share}")
    n_flip = round(share * len(labels))
    flipped = set(rng.choice(len(labels), size=n_flip, replace=False).tolist())
    segments = tuple(
        dataclasses.replace(s, value=1.0 - s.value) if k in flipped else s
        for k, s in enumerate(labels.segments)
    )
    return dataclasses.replace(
        labels,
        segments=segments,
        meta={**labels.meta, "flipped": n_flip, "flip_share": share},
    )


def simulated_answers(
    truth: np.ndarray, labelers: int, accuracy: float, *, rng: np.random.Generator
) -> np.ndarray:
    """Answers of ``labelers`` labelers to binary ``truth``, shape (n, labelers).

    Each answer equals the truth with probability ``accuracy``, independently.

    Raises:
        LabelError: For fewer than one labeler or an accuracy outside [0, 1].
    """
    if labelers < 1:
        raise LabelError(f"labelers must be >= 1, got {labelers}")
    if not 0.0 <= accuracy <= 1.0:
        raise LabelError(f"labeler_accuracy must lie in [0, 1], got {accuracy}")
    truth = (np.asarray(truth, dtype=float) >= 0.5).astype(float)
    right = rng.random((len(truth), labelers)) < accuracy
    return np.where(right, truth[:, None], 1.0 - truth[:, None])


def labeler_consensus(
    labels: LabelSet,
    labelers: int,
    accuracy: float,
    *,
    rule: Rule = "majority",
    rng: np.random.Generator,
) -> LabelSet:
    """``labels`` relabeled by simulated labelers and a consensus rule.

    Segments the rule leaves undecided are dropped (module docstring).
    """
    truth = np.array([s.value for s in labels.segments])
    answers = simulated_answers(truth, labelers, accuracy, rng=rng)
    kept, wrong = [], 0
    for seg, row in zip(labels.segments, answers, strict=True):
        value = consensus(row.tolist(), rule)
        if value is not None:
            kept.append(dataclasses.replace(seg, value=value, labeler="consensus"))
            wrong += value != (seg.value >= 0.5)
    return dataclasses.replace(
        labels,
        segments=tuple(kept),
        meta={
            **labels.meta,
            "labelers": labelers,
            "labeler_accuracy": accuracy,
            "rule": rule,
            "dropped_to_review": len(labels) - len(kept),
            "wrong": int(wrong),
        },
    )
