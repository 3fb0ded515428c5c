"""Label sets: simulation, masks, overlap errors, JSON round trip."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from pcail.data import Dataset, load_dataset
from pcail.data.label_sets import (
    LabelError,
    LabelSet,
    Segment,
    label_set_for,
    simulate_labels,
)


def _toy(lengths: list[int], confidence: bool = True) -> Dataset:
    n = sum(lengths)
    starts = np.concatenate([[0], np.cumsum(lengths)[:-1]])
    conf = np.repeat(np.linspace(0, 1, len(lengths)), lengths) if confidence else None
    return Dataset(
        obs=np.arange(n, dtype=np.float32).reshape(n, 1),
        acts=np.zeros((n, 1), dtype=np.float32),
        episode_starts=starts,
        env_id="Pendulum-v1",
        confidence=conf,
    )


@pytest.fixture(scope="module")
def pendulum(peer_demos: Path) -> Dataset:
    return load_dataset(peer_demos / "pn-gail/Pendulum-v1_mixture.npy")


def test_simulated_fraction_and_values(pendulum: Dataset) -> None:
    labels = simulate_labels(pendulum, 0.2, rng=np.random.default_rng(0))
    assert labels.coverage(pendulum) == pytest.approx(0.2, abs=0.005)
    steps = labels.to_step_labels(pendulum)
    assert steps.shape == (1000,)
    labeled = ~np.isnan(steps)
    assert labeled.sum() == 200
    # binary, as in Eq. 5: optimal where the segment's mean confidence >= 0.9
    np.testing.assert_array_equal(
        steps[labeled], (pendulum.confidence[labeled] >= 0.9).astype(np.float32)
    )
    soft = simulate_labels(pendulum, 0.2, rng=np.random.default_rng(0), threshold=None)
    np.testing.assert_allclose(
        soft.to_step_labels(pendulum)[labeled], pendulum.confidence[labeled]
    )
    with pytest.raises(LabelError, match="threshold must lie in"):
        simulate_labels(pendulum, 0.2, rng=np.random.default_rng(0), threshold=0.0)
    assert all(s.length <= 20 and s.labeler == "simulated" for s in labels.segments)
    assert labels.dataset_hash == pendulum.content_hash()


def test_threshold_is_relative_to_the_best_confidence() -> None:
    """Skill topping out at 0.82 (the USV operators) still has an optimal class:
    segments at >= 0.9 * 0.82 of it; an all-zero set has none."""
    toy = _toy([20] * 6)
    capped = dataclasses.replace(toy, confidence=toy.confidence * 0.82)
    labels = simulate_labels(capped, 1.0, rng=np.random.default_rng(0))
    values = {s.traj: s.value for s in labels.segments}
    # trajectory k has confidence 0.164 k, the cut is 0.738: only k = 5 is over it
    assert values == {k: float(k == 5) for k in range(6)}
    zero = dataclasses.replace(toy, confidence=np.zeros_like(toy.confidence))
    labels = simulate_labels(zero, 1.0, rng=np.random.default_rng(0))
    assert {s.value for s in labels.segments} == {0.0}


def test_simulated_is_deterministic_per_seed(pendulum: Dataset) -> None:
    a = simulate_labels(pendulum, 0.3, rng=np.random.default_rng(5))
    b = simulate_labels(pendulum, 0.3, rng=np.random.default_rng(5))
    c = simulate_labels(pendulum, 0.3, rng=np.random.default_rng(6))

    def key(labels: LabelSet) -> list[tuple[int, int, int, float]]:
        return [(s.traj, s.t0, s.t1, s.value) for s in labels.segments]

    assert key(a) == key(b)
    assert key(a) != key(c)
    assert a.content_hash() == b.content_hash()
    assert a.content_hash() != c.content_hash()


def test_stratified_draw_labels_both_classes_in_their_shares(pendulum: Dataset) -> None:
    # PN-GAIL's five trajectories, one optimal: the plain draw of seed [1, 1]
    # (a run's seed 1) labels no optimal segment
    plain = simulate_labels(
        pendulum, 0.2, rng=np.random.default_rng([1, 1]), stratified=False
    )
    assert sum(s.value for s in plain.segments) == 0
    rng = np.random.default_rng([1, 1])
    labels = simulate_labels(pendulum, 0.2, rng=rng)  # stratified by default
    steps = labels.to_step_labels(pendulum)
    optimal = pendulum.confidence >= 0.9
    assert np.sum(steps[optimal] == 1) == 40  # 20 % of the optimal 200 steps
    assert np.sum(steps[~optimal] == 0) == 160  # and of the other 800
    assert labels.coverage(pendulum) == pytest.approx(0.2)
    assert labels.meta["stratified"] is True
    soft = simulate_labels(
        pendulum,
        0.2,
        rng=np.random.default_rng([1, 1]),
        threshold=None,
        stratified=True,
    )
    labeled = ~np.isnan(soft.to_step_labels(pendulum))
    assert labeled[optimal].sum() == 40  # classes by the binary threshold


def test_unstructured_rows_are_single_step_segments(peer_demos: Path) -> None:
    hopper = load_dataset(peer_demos / "2iwil/Hopper-v2_mixture.npy")
    labels = simulate_labels(
        hopper, 0.2, rng=np.random.default_rng(0), segment_length=50
    )
    assert all(s.t0 == 0 and s.t1 == 1 for s in labels.segments)
    assert len(labels) == round(0.2 * len(hopper))
    assert len({s.traj for s in labels.segments}) == len(labels)


def test_segments_are_whole_and_last_one_trimmed() -> None:
    dataset = _toy([7, 30, 13])
    labels = simulate_labels(  # one draw: 25 of the 50 steps
        dataset, 0.5, rng=np.random.default_rng(1), segment_length=10, stratified=False
    )
    assert sum(s.length for s in labels.segments) == 25
    assert all(s.t0 % 10 == 0 for s in labels.segments)
    lengths = [7, 30, 13]
    full = [s for s in labels.segments if s.t1 % 10 == 0 or s.t1 == lengths[s.traj]]
    assert len(labels) - len(full) <= 1


def test_no_confidence_is_an_error() -> None:
    with pytest.raises(LabelError, match="no ground-truth confidence"):
        simulate_labels(_toy([5], confidence=False), rng=np.random.default_rng(0))


def test_overlap_is_an_error() -> None:
    with pytest.raises(LabelError, match=r"trajectory 1: \[0, 10\) and \[5, 8\)"):
        LabelSet((Segment(1, 0, 10, 1.0), Segment(1, 5, 8, 0.0)))
    labels = LabelSet((Segment(1, 0, 10, 1.0), Segment(2, 5, 8, 0.0)))
    with pytest.raises(LabelError, match="overlapping"):
        labels.add([Segment(2, 7, 9, 1.0)])
    with pytest.raises(LabelError, match="outside"):
        Segment(0, 0, 1, 1.5)
    with pytest.raises(LabelError, match="t0 < t1"):
        Segment(0, 4, 4, 1.0)


def test_versions_and_bounds() -> None:
    dataset = _toy([10, 10])
    labels = LabelSet((Segment(0, 0, 5, 1.0, "alice"),))
    more = labels.add([Segment(1, 2, 4, 0.0, "bob")])
    assert (labels.version, more.version) == (1, 2)
    less = more.remove([Segment(0, 0, 5, 1.0)])
    assert less.version == 3 and len(less) == 1
    steps = more.to_step_labels(dataset)
    np.testing.assert_array_equal(
        np.isnan(steps), [False] * 5 + [True] * 7 + [False] * 2 + [True] * 6
    )
    assert more.coverage(dataset) == pytest.approx(0.35)
    np.testing.assert_array_equal(more.rows(dataset), [0, 1, 2, 3, 4, 12, 13])
    with pytest.raises(LabelError, match="ends past the trajectory's 10 steps"):
        LabelSet((Segment(0, 5, 11, 1.0),)).to_step_labels(dataset)
    with pytest.raises(LabelError, match="has 2 trajectories"):
        LabelSet((Segment(2, 0, 1, 1.0),)).coverage(dataset)
    bound = LabelSet((Segment(0, 0, 1, 1.0),), dataset_hash="0" * 64)
    with pytest.raises(LabelError, match="label set is for dataset 000000000000"):
        bound.check(dataset)


def test_json_round_trip(pendulum: Dataset, tmp_path: Path) -> None:
    labels = simulate_labels(pendulum, 0.2, rng=np.random.default_rng(0))
    labels = labels.add([Segment(0, 0, 3, 1.0, "alice", "2025-01-02T03:04:05Z")])
    path = labels.save(tmp_path / "labels.json")
    again = LabelSet.load(path)
    assert again == labels
    assert again.content_hash() == labels.content_hash()
    np.testing.assert_array_equal(
        again.to_step_labels(pendulum), labels.to_step_labels(pendulum)
    )
    data = json.loads(path.read_text())
    assert data["version"] == 2 and data["format"] == "pcail-labels"
    assert {"traj", "t0", "t1", "value", "labeler", "labeled_at"} <= set(
        data["segments"][0]
    )
    data["segments"][0]["colour"] = "red"
    path.write_text(json.dumps(data))
    with pytest.raises(LabelError, match=r"labels\.json: segments\[0\]"):
        LabelSet.load(path)
    with pytest.raises(LabelError, match="no such label file"):
        LabelSet.load(tmp_path / "absent.json")


def test_label_set_for_run(pendulum: Dataset, tmp_path: Path) -> None:
    simulated = label_set_for(
        pendulum, label_file=None, fraction=0.1, rng=np.random.default_rng(0)
    )
    assert simulated.coverage(pendulum) == pytest.approx(0.1)
    path = simulated.save(tmp_path / "l.json")
    loaded = label_set_for(
        pendulum, label_file=path, fraction=0.5, rng=np.random.default_rng(0)
    )
    assert loaded.content_hash() == simulated.content_hash()
    other = pendulum.replace(acts=pendulum.acts * 0)
    with pytest.raises(LabelError, match=r"l\.json: label set is for dataset"):
        label_set_for(
            other, label_file=path, fraction=0.1, rng=np.random.default_rng(0)
        )
