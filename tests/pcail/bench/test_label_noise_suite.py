"""The label-noise suite's matrix, its noisy label sets and its report section
(the suite itself is long and is not run here)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pcail.bench import label_noise as ln
from pcail.bench.suites import PAPER_CORE
from pcail.data.bundle import bundled_dataset_path
from pcail.data.loading import load_dataset
from pcail.run_inputs import step_labels


def test_matrix_has_every_condition_and_shares_clean_cells_with_paper_core():
    cells = ln.cells()
    assert len(cells) == 4 * 2 * 4 * 5
    ids = [c.run_id for c in cells]
    assert len(set(ids)) == len(ids)
    assert "hopper-2iwil/pcail/lf200-flip20/s0" in ids
    assert "usv-operators/pngail/lf200-2x85-majority/s4" in ids
    clean = {c.run_id for c in cells if c.condition.clean}
    assert len(clean) == 40
    assert clean <= {spec.run_id for spec in PAPER_CORE.runs()}
    assert [c.key for c in ln.CONDITIONS] == [
        "clean",
        "flip20",
        "flip40",
        "2x85-majority",
    ]


def test_noisy_cells_read_their_label_file_and_clean_ones_simulate(tmp_path):
    cells = {c.run_id: c for c in ln.cells()}
    clean = ln.cell_config(
        ln.SUITE, cells["hopper-2iwil/2iwil/lf200/s1"], "d.npy", tmp_path
    )
    assert clean.label_file is None and clean.label_fraction == 0.2
    noisy_cell = cells["hopper-2iwil/2iwil/lf200-flip40/s1"]
    noisy = ln.cell_config(ln.SUITE, noisy_cell, "d.npy", tmp_path)
    assert noisy.label_file == str(tmp_path / "labels" / f"{noisy_cell.run_id}.json")
    assert noisy.tags[-1] == noisy_cell.run_id
    assert noisy.total_timesteps == 1_000_000 and noisy.seed == 1


@pytest.fixture(scope="module")
def pendulum():
    path = str(bundled_dataset_path("pendulum_mixture"))
    spec = dataclasses.replace(
        ln.SUITE.runs()[0], seed=3
    )  # any cell; only its seed and fraction matter here
    config = dataclasses.replace(
        ln.SUITE.config(spec, path), env_id="Pendulum-v1", algo="2iwil"
    )
    return config, load_dataset(path, env_id="Pendulum-v1")


def test_clean_labels_are_the_ones_training_simulates(pendulum):
    config, dataset = pendulum
    labels = ln.noisy_labels(config, ln.LabelCondition())
    np.testing.assert_array_equal(
        labels.to_step_labels(dataset), step_labels(config, dataset)
    )


@pytest.mark.parametrize("flip", [0.2, 0.4])
def test_flipped_conditions_flip_that_share_of_the_same_segments(pendulum, flip):
    config, dataset = pendulum
    clean = ln.noisy_labels(config, ln.LabelCondition())
    noisy = ln.noisy_labels(config, ln.LabelCondition(flip=flip))
    assert [(s.traj, s.t0, s.t1) for s in noisy.segments] == [
        (s.traj, s.t0, s.t1) for s in clean.segments
    ]
    changed = sum(
        a.value != b.value for a, b in zip(clean.segments, noisy.segments, strict=True)
    )
    assert changed == round(flip * len(clean)) > 0
    assert noisy.meta["condition"] == f"flip{round(100 * flip)}"
    noisy.check(dataset)


def test_two_labelers_keep_only_their_agreements(pendulum, tmp_path):
    config, _ = pendulum
    clean = ln.noisy_labels(config, ln.LabelCondition())
    two = ln.noisy_labels(config, ln.LabelCondition(labelers=2, accuracy=0.85))
    assert len(two) + two.meta["dropped_to_review"] == len(clean)
    assert 0 < len(two) < len(clean)
    truth = {(s.traj, s.t0): s.value for s in clean.segments}
    assert (
        sum(s.value != truth[(s.traj, s.t0)] for s in two.segments) == two.meta["wrong"]
    )
    saved = two.save(tmp_path / "two.json")
    assert saved.is_file()


def test_loss_per_20_percent_is_minus_the_slope_times_a_fifth():
    assert ln.loss_per_20({0.0: 100.0, 0.2: 90.0, 0.4: 80.0}) == pytest.approx(10.0)
    assert ln.loss_per_20({0.0: 50.0, 0.4: 58.0}) == pytest.approx(-4.0)
    assert ln.loss_per_20({0.0: 1.0}) is None


def test_report_section_tables_every_method_and_condition():
    measured = {
        ("hopper-2iwil", "pcail", "clean"): [3000.0, 3100.0, 2900.0],
        ("hopper-2iwil", "pcail", "flip20"): [2500.0, 2600.0, 2400.0],
        ("hopper-2iwil", "pcail", "flip40"): [2000.0, 2100.0, 1900.0],
    }
    lines = ln.report_section(ln.SUITE, measured)
    text = "\n".join(lines)
    assert "### hopper-2iwil (Hopper-v5)" in text and "### usv-operators" in text
    row = next(line for line in lines if line.startswith("| pcail |"))
    assert row.endswith("| 500.0 |")
    assert "3000.0 [" in row and "(n=3)" in row
    pngail = next(line for line in lines if line.startswith("| pngail |"))
    assert pngail.count("not yet measured") == 5
