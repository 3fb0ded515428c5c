"""The suite's dataset cache when two cells make the same file at once."""

from __future__ import annotations

import numpy as np

from pcail.bench import datasets
from pcail.bench.suites import PENDULUM_BUNDLED
from pcail.data.bundle import bundled_dataset_path
from pcail.data.dataset import Dataset
from pcail.data.loading import load_dataset


def test_a_cell_finishing_the_same_file_between_save_and_rename(tmp_path, monkeypatch):
    """Seen in `bench peer`: two hopper-expert cells made the dataset together;
    the slower one's rename found its temporary file already renamed away."""
    made = load_dataset(str(bundled_dataset_path(PENDULUM_BUNDLED.ref)))
    original_save = Dataset.save
    raced: list[bool] = []

    def save_while_another_cell_finishes(self, path):
        out = original_save(self, path)
        if not raced:  # the other cell saves and renames before we rename
            raced.append(True)
            datasets._cached(PENDULUM_BUNDLED, tmp_path, lambda: made)
        return out

    monkeypatch.setattr(Dataset, "save", save_while_another_cell_finishes)
    path = datasets._cached(PENDULUM_BUNDLED, tmp_path, lambda: made)
    assert raced and path.is_file()
    assert list(path.parent.glob("*.tmp.npz")) == []
    np.testing.assert_array_equal(load_dataset(str(path)).obs, made.obs)
