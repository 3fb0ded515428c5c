"""The label-noise simulation: flipped segments, simulated labelers."""

from __future__ import annotations

import numpy as np
import pytest

from pcail.data.label_noise import flip_labels, labeler_consensus, simulated_answers
from pcail.data.label_sets import LabelError, LabelSet, Segment

LABELED_AT = "2026-01-01T00:00:00Z"
"""One time for every segment: sets made a second apart must compare equal."""


def _labels(n: int = 200) -> LabelSet:
    return LabelSet(
        segments=tuple(
            Segment(k, 0, 20, float(k % 2), "simulated", LABELED_AT) for k in range(n)
        )
    )


@pytest.mark.parametrize("share", [0.0, 0.2, 0.4])
def test_flip_changes_exactly_the_share_of_segments(share):
    clean = _labels()
    noisy = flip_labels(clean, share, rng=np.random.default_rng(3))
    changed = [
        a.value != b.value for a, b in zip(clean.segments, noisy.segments, strict=True)
    ]
    assert sum(changed) == round(share * 200)
    assert noisy.meta["flipped"] == round(share * 200)
    assert [(s.traj, s.t0, s.t1) for s in noisy.segments] == [
        (s.traj, s.t0, s.t1) for s in clean.segments
    ]
    assert all(s.value in (0.0, 1.0) for s in noisy.segments)


def test_flip_is_seeded_and_checks_its_share():
    a = flip_labels(_labels(), 0.2, rng=np.random.default_rng(0))
    b = flip_labels(_labels(), 0.2, rng=np.random.default_rng(0))
    c = flip_labels(_labels(), 0.2, rng=np.random.default_rng(1))
    assert a.segments == b.segments != c.segments
    with pytest.raises(LabelError, match="label_flip must lie in"):
        flip_labels(_labels(), 1.5, rng=np.random.default_rng(0))


def test_simulated_labelers_are_right_at_their_accuracy():
    truth = np.tile([0.0, 1.0], 20_000)
    answers = simulated_answers(truth, 3, 0.85, rng=np.random.default_rng(0))
    assert answers.shape == (40_000, 3)
    assert np.mean(answers == truth[:, None]) == pytest.approx(0.85, abs=0.005)
    with pytest.raises(LabelError, match="labelers must be >= 1"):
        simulated_answers(truth, 0, 0.85, rng=np.random.default_rng(0))


def test_two_labelers_at_85_percent_keep_their_agreements_by_majority():
    clean = _labels(20_000)
    noisy = labeler_consensus(
        clean, 2, 0.85, rule="majority", rng=np.random.default_rng(0)
    )
    kept = len(noisy) / len(clean)
    # kept when both agree: p^2 + (1-p)^2 = 0.745
    assert kept == pytest.approx(0.85**2 + 0.15**2, abs=0.01)
    truth = {(s.traj, s.t0): s.value for s in clean.segments}
    wrong = np.mean([s.value != truth[(s.traj, s.t0)] for s in noisy.segments])
    # wrong among kept: (1-p)^2 / (p^2 + (1-p)^2) = 0.030
    assert wrong == pytest.approx(0.15**2 / (0.85**2 + 0.15**2), abs=0.005)
    assert noisy.meta["wrong"] == round(wrong * len(noisy))
    assert noisy.meta["dropped_to_review"] == len(clean) - len(noisy)
