"""Minari export and import round trips (local directory only, no network)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pcail.data import Dataset, DatasetError, load_dataset
from pcail.data.minari_io import export_minari, import_minari


@pytest.fixture(autouse=True)
def _minari_root(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    root = tmp_path / "minari"
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(root))
    return root


def _assert_same(a: Dataset, b: Dataset) -> None:
    assert a.content_hash() == b.content_hash()
    assert (a.env_id, a.structured) == (b.env_id, b.structured)
    assert a.traj_meta == b.traj_meta
    assert a.provenance == b.provenance


def test_pendulum_round_trip(peer_demos: Path, _minari_root: Path) -> None:
    dataset = load_dataset(peer_demos / "pn-gail/Pendulum-v1_mixture.npy")
    path = export_minari(dataset, "pcail/pendulum-mixture-v0")
    assert path == _minari_root / "pcail/pendulum-mixture-v0"
    assert (path / "data/main_data.hdf5").is_file()
    again = import_minari("pcail/pendulum-mixture-v0")
    _assert_same(dataset, again)
    assert np.isnan(again.next_obs[199]).all()


def test_minari_sees_episodes_and_env_spec(peer_demos: Path) -> None:
    import minari

    dataset = load_dataset(peer_demos / "uid/TRAJ_h5_D1/Ant-v2/Ant-v2_TRAJ-N1000_t1.h5")
    export_minari(dataset, "ant-t1-v0", author="tester")
    stored = minari.load_dataset("ant-t1-v0")
    assert stored.total_episodes == 3 and stored.total_steps == 1740
    assert stored.env_spec.id == "Ant-v5"
    assert stored.env_spec.kwargs["include_cfrc_ext_in_observation"] is False
    episode = stored[0]
    assert episode.observations.shape == (696, 27)
    assert episode.terminations[-1] and not episode.truncations[-1]
    np.testing.assert_allclose(episode.rewards, dataset.rews[:695])
    _assert_same(dataset, import_minari("ant-t1-v0"))


def test_unknown_arrays_stay_unknown(peer_demos: Path) -> None:
    dataset = load_dataset(peer_demos / "wgail/Hopper-v2_stage1.npy")
    export_minari(dataset, "hopper-stage1-v0")
    again = import_minari("hopper-stage1-v0", env_id="Hopper-v5")
    assert again.rews is None and again.confidence is None
    _assert_same(dataset, again)


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_foreign_minari_dataset_imports() -> None:
    import minari
    from minari.data_collector import EpisodeBuffer

    rng = np.random.default_rng(0)
    buffers = [
        EpisodeBuffer(
            id=k,
            observations=rng.normal(size=(length + 1, 3)).astype(np.float32),
            actions=rng.uniform(-2, 2, size=(length, 1)).astype(np.float32),
            rewards=list(rng.normal(size=length)),
            terminations=[False] * length,
            truncations=[False] * (length - 1) + [True],
            infos={"qpos": rng.normal(size=(length + 1, 1))},
        )
        for k, length in enumerate([4, 6])
    ]
    minari.create_dataset_from_buffers(
        "other/pendulum-v0", buffers, env="Pendulum-v1", author="someone else"
    )
    dataset = import_minari("other/pendulum-v0")
    assert dataset.env_id == "Pendulum-v1"
    assert (len(dataset), dataset.n_trajectories) == (10, 2)
    np.testing.assert_array_equal(dataset.next_obs[:4], buffers[0].observations[1:])
    np.testing.assert_array_equal(dataset.qpos[4:], buffers[1].infos["qpos"][:6])
    assert dataset.confidence is None
    assert dataset.provenance["source"] == "minari"
    with pytest.raises(DatasetError, match="holds Pendulum-v1 data, not Hopper-v5"):
        import_minari("other/pendulum-v0", env_id="Hopper-v5")


def test_export_errors(peer_demos: Path) -> None:
    pairs = load_dataset(peer_demos / "2iwil/Swimmer-v2_mixture.npy")
    with pytest.raises(DatasetError, match="no trajectories"):
        export_minari(pairs, "swimmer-v0")
    dataset = load_dataset(peer_demos / "pn-gail/Pendulum-v1_mixture.npy")
    export_minari(dataset, "twice-v0")
    with pytest.raises(DatasetError, match=r"'twice-v0'.*already exists"):
        export_minari(dataset, "twice-v0")
    with pytest.raises(DatasetError, match=r"'absent-v0'.*not found"):
        import_minari("absent-v0")
