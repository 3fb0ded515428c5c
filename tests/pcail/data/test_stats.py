"""Summary statistics and their table."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pcail.data import load_dataset
from pcail.data.label_sets import simulate_labels
from pcail.data.stats import format_summary, summarize


def test_pendulum_summary_with_labels(peer_demos: Path) -> None:
    dataset = load_dataset(peer_demos / "pn-gail/Pendulum-v1_mixture.npy")
    labels = simulate_labels(dataset, 0.2, rng=np.random.default_rng(0))
    summary = summarize(dataset, labels)
    assert (summary.trajectories, summary.transitions) == (5, 1000)
    assert summary.returns is not None and summary.returns[0] == pytest.approx(
        -114, abs=2
    )
    assert summary.confidence_above_half == pytest.approx(0.4)
    assert summary.confidence_histogram == (0, 600, 200, 0, 200)
    assert summary.label_coverage == pytest.approx(0.2)
    text = format_summary(summary)
    assert "Pendulum-v1" in text and "[0.2,0.4): 600" in text
    assert "label coverage" in text and "0.200" in text


def test_groups_by_demonstrator(peer_demos: Path) -> None:
    folder = peer_demos / "uid/TRAJ_h5_D2/Walker2d-v2"
    summary = summarize(load_dataset(folder / "Walker2d-v2_TRAJ-N1000_normal0.40.h5"))
    (group,) = summary.groups
    assert group.name == "demonstrator normal0.40"
    assert (group.trajectories, group.transitions) == (5, 1058)
    assert group.mean_return == pytest.approx(468, abs=1)

    wgail = summarize(load_dataset(peer_demos / "wgail/HalfCheetah-v2_stage2.npy"))
    assert [(g.name, g.transitions) for g in wgail.groups] == [
        ("demonstrator 0", 5000),
        ("demonstrator 1", 5000),
    ]
    assert wgail.returns is None and wgail.confidence_mean is None
    text = format_summary(wgail)
    assert "no rewards" in text and "no ground truth" in text
    assert "demonstrator 1" in text


def test_unstructured_has_no_returns(peer_demos: Path) -> None:
    summary = summarize(load_dataset(peer_demos / "2iwil/Swimmer-v2_mixture.npy"))
    assert summary.returns is None and not summary.structured
    assert summary.length_max == 1
    assert summary.confidence_above_half == pytest.approx(0.454, abs=0.001)
