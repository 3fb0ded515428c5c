"""Consensus rules and agreement figures (pcail.data.agreement)."""

from __future__ import annotations

import numpy as np
import pytest

from pcail.data.agreement import agreement, consensus, consensus_of

nan = np.nan


@pytest.mark.parametrize(
    ("answers", "rule", "expected"),
    [
        ([1.0], "majority", 1.0),
        ([0.0], "unanimous", 0.0),
        ([1.0, 1.0, 0.0], "majority", 1.0),
        ([1.0, 1.0, 0.0], "unanimous", None),
        ([1.0, 0.0], "majority", None),
        ([0.0, 0.0], "unanimous", 0.0),
    ],
)
def test_consensus_rules(answers, rule, expected):
    assert consensus(answers, rule) == expected


def test_consensus_refuses_an_unknown_rule():
    with pytest.raises(ValueError, match="rule: expected one of majority"):
        consensus([1.0], "plurality")  # type: ignore[arg-type]


def test_kappa_alpha_and_consensus_agreement_match_hand_computation():
    # a and b rate 6 items; they agree on 4 (p_o = 4/6); each says 1 half the
    # time, so p_e = 0.5 and kappa = (2/3 - 1/2) / (1/2) = 1/3.
    ratings = np.array(
        [
            [1, 1, 1],
            [1, 1, 1],
            [0, 0, 0],
            [0, 0, nan],
            [1, 0, 1],
            [0, 1, nan],
        ],
        dtype=float,
    )
    result = agreement(ratings, ["a", "b", "c"], "majority")
    ab = result.pairs[0]
    assert (ab.a, ab.b, ab.items) == ("a", "b", 6)
    assert ab.kappa == pytest.approx(1 / 3)
    assert ab.observed == pytest.approx(4 / 6)
    ac = result.pairs[1]
    assert ac.items == 4 and ac.kappa == pytest.approx(1.0)
    assert result.overlapped == 6
    cons = consensus_of(ratings, "majority")
    np.testing.assert_array_equal(cons, [1, 1, 0, 0, 1, nan])
    a = result.per_labeler[0]
    # a's 5 items with a decided consensus: all equal it
    assert a.overlapped == 5 and a.with_consensus == 1.0
    assert a.confusion == [[2, 0], [0, 3]]
    b = result.per_labeler[1]
    assert b.with_consensus == pytest.approx(4 / 5)
    assert b.confusion == [[2, 0], [1, 2]]
    import krippendorff

    expected = krippendorff.alpha(
        reliability_data=ratings.T, level_of_measurement="nominal"
    )
    assert result.krippendorff_alpha == pytest.approx(expected)
    assert 0 < result.krippendorff_alpha < 1


def test_undefined_statistics_are_none_and_gold_accuracy_is_counted():
    ratings = np.array([[1, 1], [1, 1], [0, nan]], dtype=float)
    gold = np.array([nan, 1.0, 1.0])
    result = agreement(ratings, ["a", "b"], gold=gold)
    assert result.pairs[0].kappa is None  # no variation: 0/0
    assert result.krippendorff_alpha is None
    a, b = result.per_labeler
    assert (a.gold_items, a.gold_accuracy) == (2, 0.5)
    assert (b.gold_items, b.gold_accuracy) == (1, 1.0)


def test_reviewer_decisions_replace_the_rule():
    ratings = np.array([[1, 0], [1, 1]], dtype=float)
    result = agreement(ratings, ["a", "b"], resolved=np.array([0.0, 1.0]))
    assert result.per_labeler[0].with_consensus == 0.5
    assert result.per_labeler[1].with_consensus == 1.0
