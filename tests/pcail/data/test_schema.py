"""A user's demonstrations: one schema from arrays, trajectories and files."""

from __future__ import annotations

import json

import h5py
import numpy as np
import pytest

from pcail.data.dataset import DatasetError
from pcail.data.loading import load_dataset
from pcail.data.schema import from_arrays, from_trajectories
from pcail.run_inputs import step_labels

ENV = "MountainCarContinuous-v0"


def _arrays(n: int = 10) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(0)
    terminated = np.zeros(n, bool)
    truncated = np.zeros(n, bool)
    terminated[3], truncated[6] = True, True
    return {
        "obs": rng.normal(size=(n, 2)),
        "acts": rng.uniform(-1, 1, size=(n, 1)),
        "next_obs": rng.normal(size=(n, 2)),
        "terminated": terminated,
        "truncated": truncated,
        "rews": rng.normal(size=n),
        "confidence": np.linspace(0, 1, n),
        "labels": np.where(np.arange(n) < 4, 1.0, np.nan),
    }


def test_episode_ends_split_into_terminal_and_cut():
    data = from_arrays(env_id=ENV, **_arrays())
    assert data.episode_starts.tolist() == [0, 4, 7]
    assert data.terminals.tolist() == [i == 3 for i in range(10)]
    assert data.next_obs is not None and data.labels is not None
    assert np.isnan(data.labels[4:]).all() and (data.labels[:4] == 1).all()
    # Without end flags the set is one trajectory.
    one = from_arrays(np.arange(10.0).reshape(5, 2), np.zeros((5, 1)), env_id=ENV)
    assert one.episode_starts.tolist() == [0] and not one.terminals.any()
    # Without next_obs the next row's state, unknown (NaN) at an episode's end.
    np.testing.assert_array_equal(one.next_obs[0], [2, 3])
    assert np.isnan(one.next_obs[4]).all()


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"acts": np.zeros((9, 1))}, "acts: has 9 rows, obs has 10"),
        ({"obs": np.zeros((10, 2, 2))}, r"obs: expected shape \(N, obs_dim\)"),
        ({"terminated": np.full(10, 2)}, "terminated: must be true/false"),
        ({"truncated": np.zeros(4, bool)}, r"truncated: expected shape \(10,\)"),
        ({"confidence": np.full(10, 1.5)}, r"confidence: values must lie in \[0, 1\]"),
        ({"labels": np.full(10, -1.0)}, r"labels: values must lie in \[0, 1\]"),
        ({"next_obs": np.zeros((10, 3))}, "next_obs: width 3, obs has 2"),
        ({"acts": np.full((10, 1), np.nan)}, "acts: row 0 is not finite"),
        ({"rews": ["a"] * 10}, "rews: not a numeric array"),
    ],
)
def test_malformed_arrays_name_the_field(change, message):
    with pytest.raises(DatasetError, match=message):
        from_arrays(env_id=ENV, **{**_arrays(), **change})


def test_trajectory_objects_like_imitations():
    class Traj:  # imitation.data.types.TrajectoryWithRew's fields
        def __init__(self, steps: int, terminal: bool) -> None:
            self.obs = np.arange((steps + 1) * 2, dtype=float).reshape(-1, 2)
            self.acts = np.zeros((steps, 1))
            self.rews = np.ones(steps)
            self.terminal = terminal
            self.infos = None

    data = from_trajectories([Traj(3, True), Traj(2, False)], env_id=ENV)
    assert len(data) == 5 and data.episode_starts.tolist() == [0, 3]
    assert data.terminals.tolist() == [False, False, True, False, False]
    np.testing.assert_array_equal(data.next_obs[0], [2, 3])
    with pytest.raises(DatasetError, match="trajectory 1: obs must have one row more"):
        from_trajectories(
            [Traj(3, True), {"obs": np.zeros((2, 2)), "acts": np.zeros((2, 1))}],
            env_id=ENV,
        )
    with pytest.raises(DatasetError, match="rews: given for 1 of 2 trajectories"):
        from_trajectories(
            [Traj(3, True), {"obs": np.zeros((3, 2)), "acts": np.zeros((2, 1))}],
            env_id=ENV,
        )


def test_npz_and_hdf5_files_in_the_schema_load_with_aliases(tmp_path):
    arrays = _arrays()
    npz = tmp_path / "demos.npz"
    np.savez(npz, **arrays)
    h5 = tmp_path / "demos.h5"
    renamed = {"observations": "obs", "actions": "acts", "timeouts": "truncated"}
    with h5py.File(h5, "w") as fh:
        for name, value in arrays.items():
            alias = next((a for a, n in renamed.items() if n == name), name)
            fh.create_dataset(alias, data=value)
    for path in (npz, h5):
        data = load_dataset(path, env_id=ENV)
        assert data.env_id == ENV and len(data) == 10
        assert data.episode_starts.tolist() == [0, 4, 7]
        np.testing.assert_allclose(data.acts, arrays["acts"], rtol=1e-6)
    with pytest.raises(DatasetError, match="env_id: the file names no task"):
        load_dataset(npz)
    bad = tmp_path / "bad.npz"
    np.savez(bad, obs=np.zeros((4, 2)), actoins=np.zeros((4, 1)))
    with pytest.raises(DatasetError, match="actoins: unknown field"):
        load_dataset(bad, env_id=ENV)


def test_a_runs_labels_come_from_the_dataset_unless_a_label_file_is_given():
    from pcail.config import TrainConfig

    data = from_arrays(env_id=ENV, **_arrays())
    config = TrainConfig(algo="pcail", env_id=ENV, dataset="d.npz")
    labels = step_labels(config, data)
    np.testing.assert_array_equal(labels[:4], 1.0)
    assert np.isnan(labels[4:]).all()


def test_local_minari_folder_loads(tmp_path):
    from pcail.data.minari_io import export_minari

    data = from_arrays(env_id="InvertedPendulum-v5", **_arrays_for(4, 1))
    folder = export_minari(data, "user/pendulum-v0", datasets_path=tmp_path)
    loaded = load_dataset(folder)
    assert loaded.env_id == "InvertedPendulum-v5"
    np.testing.assert_allclose(loaded.obs, data.obs)
    assert loaded.episode_starts.tolist() == data.episode_starts.tolist()


def _arrays_for(obs_dim: int, act_dim: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(1)
    ends = np.zeros(12, bool)
    ends[5] = True
    return {
        "obs": rng.normal(size=(12, obs_dim)),
        "acts": rng.uniform(-1, 1, size=(12, act_dim)),
        "terminated": ends,
    }


def test_imitations_saved_trajectories_load(tmp_path):
    datasets = pytest.importorskip("datasets")
    # The folder imitation.data.serialize.save writes: one row per trajectory,
    # infos as JSON strings (imitation's huggingface_utils layout).
    rows = {
        "obs": [np.zeros((4, 2)).tolist(), np.ones((3, 2)).tolist()],
        "acts": [np.zeros((3, 1)).tolist(), np.ones((2, 1)).tolist()],
        "infos": [[json.dumps({})] * 3, [json.dumps({})] * 2],
        "terminal": [True, False],
        "rews": [[1.0, 1.0, 1.0], [0.5, 0.5]],
    }
    datasets.Dataset.from_dict(rows).save_to_disk(str(tmp_path / "trajs"))
    data = load_dataset(tmp_path / "trajs", env_id=ENV)
    assert len(data) == 5 and data.episode_starts.tolist() == [0, 3]
    assert data.terminals.tolist() == [False, False, True, False, False]
    np.testing.assert_allclose(data.rews, [1, 1, 1, 0.5, 0.5])
    with pytest.raises(DatasetError, match="env_id: imitation's files name no task"):
        load_dataset(tmp_path / "trajs")
