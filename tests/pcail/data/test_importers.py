"""Importers on the real public files (facts from peer-demos/README.md)."""

from __future__ import annotations

import shutil
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from pcail.data import Dataset, DatasetError, load_dataset, validate_for_env


def test_2iwil_hopper_is_unstructured_pairs_with_confidence(peer_demos: Path) -> None:
    dataset = load_dataset(peer_demos / "2iwil/Hopper-v2_mixture.npy")
    assert dataset.env_id == "Hopper-v5"
    assert len(dataset) == 11014
    assert (dataset.obs_dim, dataset.act_dim) == (11, 3)
    assert not dataset.structured
    assert dataset.n_trajectories == 11014
    np.testing.assert_array_equal(dataset.episode_starts, np.arange(11014))
    assert dataset.next_obs is None and dataset.rews is None
    assert dataset.consecutive_pairs()[0].size == 0
    assert dataset.confidence is not None
    assert np.mean(dataset.confidence > 0.5) == pytest.approx(0.453, abs=0.001)
    raw = np.load(peer_demos / "2iwil/Hopper-v2_mixture.npy")
    np.testing.assert_allclose(dataset.acts, raw[:, 11:], rtol=1e-6)
    assert dataset.provenance["source"] == "2iwil"
    assert dataset.provenance["original_env_id"] == "Hopper-v2"


@pytest.mark.parametrize(
    ("env", "rows", "dims", "share"),
    [
        ("Walker2d", 14079, (17, 6), 0.279),
        ("HalfCheetah", 13000, (17, 6), 0.306),
        ("Swimmer", 11000, (8, 2), 0.454),
    ],
)
def test_2iwil_other_tasks(
    peer_demos: Path, env: str, rows: int, dims: tuple[int, int], share: float
) -> None:
    dataset = load_dataset(peer_demos / f"2iwil/{env}-v2_mixture.npy")
    assert dataset.env_id == f"{env}-v5"
    assert len(dataset) == rows
    assert (dataset.obs_dim, dataset.act_dim) == dims
    assert dataset.confidence is not None
    assert np.mean(dataset.confidence > 0.5) == pytest.approx(share, abs=0.001)


def test_pngail_pendulum(peer_demos: Path) -> None:
    path = peer_demos / "pn-gail/Pendulum-v1_mixture.npy"
    dataset = load_dataset(path)
    raw = np.load(path)
    assert dataset.env_id == "Pendulum-v1"
    assert dataset.structured
    assert len(dataset) == 1000
    np.testing.assert_array_equal(dataset.episode_starts, [0, 200, 400, 600, 800])
    np.testing.assert_allclose(dataset.acts[:, 0], 2.0 * raw[:, 3])
    assert dataset.confidence is not None
    per_traj = dataset.confidence[dataset.episode_starts]
    np.testing.assert_allclose(
        per_traj, [1.0, 0.3999, 0.5006, 0.3829, 0.3688], atol=1e-4
    )
    for sl, conf in zip(dataset.trajectory_slices(), per_traj, strict=True):
        assert np.all(dataset.confidence[sl] == conf)
    assert dataset.next_obs is not None
    np.testing.assert_array_equal(dataset.next_obs[:199], dataset.obs[1:200])
    assert np.isnan(dataset.next_obs[dataset.episode_ends - 1]).all()
    assert dataset.rews is not None
    returns = np.add.reduceat(dataset.rews, dataset.episode_starts)
    assert returns[0] == pytest.approx(-114, abs=2)
    assert np.all((returns[1:] < -650) & (returns[1:] > -810))
    assert dataset.qpos is not None and dataset.qpos.shape == (1000, 1)
    np.testing.assert_allclose(np.cos(dataset.qpos[:, 0]), dataset.obs[:, 0], atol=1e-5)


def test_pngail_rewards_match_gymnasium(peer_demos: Path) -> None:
    dataset = load_dataset(peer_demos / "pn-gail/Pendulum-v1_mixture.npy")
    env = gym.make("Pendulum-v1")
    env.reset(seed=0)
    base = env.unwrapped
    for t in (0, 57, 433, 999):
        base.state = np.array([dataset.qpos[t, 0], dataset.qvel[t, 0]])
        _, rew, *_ = env.step(dataset.acts[t])
        assert rew == pytest.approx(dataset.rews[t], abs=1e-4)


def test_uid_halfcheetah_progression_returns(peer_demos: Path) -> None:
    folder = peer_demos / "uid/TRAJ_h5_D1/HalfCheetah-v2"
    returns = []
    for k in range(1, 5):
        dataset = load_dataset(folder / f"HalfCheetah-v2_TRAJ-N1000_t{k}.h5")
        assert dataset.env_id == "HalfCheetah-v5"
        assert dataset.structured and dataset.rews is not None
        returns.append(dataset.rews.sum() / dataset.n_trajectories)
        assert dataset.traj_meta[0]["demonstrator"] == f"t{k}"
    np.testing.assert_allclose(returns, [634, 391, 2218, 3263], atol=1)


def test_uid_walker_episodes_and_terminals(peer_demos: Path) -> None:
    path = (
        peer_demos / "uid/TRAJ_h5_D2/Walker2d-v2/Walker2d-v2_TRAJ-N1000_normal0.40.h5"
    )
    dataset = load_dataset(path)
    assert len(dataset) == 1058
    assert dataset.n_trajectories == 5
    lengths = dataset.episode_ends - dataset.episode_starts
    assert lengths.tolist() == [269, 160, 150, 178, 301]
    assert dataset.terminals is not None
    np.testing.assert_array_equal(
        np.flatnonzero(dataset.terminals), dataset.episode_ends - 1
    )
    returns = np.add.reduceat(dataset.rews, dataset.episode_starts)
    assert returns.mean() == pytest.approx(468, abs=1)
    assert dataset.next_obs is not None
    np.testing.assert_array_equal(dataset.next_obs[0], dataset.obs[1])


def test_uid_full_length_episodes_are_not_terminal(peer_demos: Path) -> None:
    path = (
        peer_demos / "uid/TRAJ_h5_D2/Walker2d-v2/Walker2d-v2_TRAJ-N1000_normal0.00.h5"
    )
    dataset = load_dataset(path)
    assert (len(dataset), dataset.n_trajectories) == (10000, 10)
    assert not dataset.terminals.any()
    returns = np.add.reduceat(dataset.rews, dataset.episode_starts)
    assert returns.mean() == pytest.approx(4653, abs=1)


def test_uid_ant_sliced_to_27(peer_demos: Path) -> None:
    path = peer_demos / "uid/TRAJ_h5_D1/Ant-v2/Ant-v2_TRAJ-N1000_t1.h5"
    dataset = load_dataset(path)
    assert dataset.env_id == "Ant-v5"
    assert dataset.obs.shape == (1740, 27)
    assert dataset.acts.shape == (1740, 8)
    assert dataset.n_trajectories == 3
    assert dataset.rews.sum() / 3 == pytest.approx(-33, abs=1)
    import h5py

    with h5py.File(path) as h5:
        np.testing.assert_allclose(dataset.obs, h5["expert_states"][:, :27], rtol=1e-6)


def test_wgail_stage_files(peer_demos: Path) -> None:
    cheetah = load_dataset(peer_demos / "wgail/HalfCheetah-v2_stage1.npy")
    assert (len(cheetah), cheetah.n_trajectories) == (10000, 10)
    np.testing.assert_array_equal(cheetah.episode_starts, np.arange(0, 10000, 1000))
    assert [m["demonstrator"] for m in cheetah.traj_meta] == [0] * 5 + [1] * 5
    assert cheetah.confidence is None and cheetah.rews is None

    walker = load_dataset(peer_demos / "wgail/Walker2d-v2_stage2.npy")
    assert walker.env_id == "Walker2d-v5"
    assert 5000 in walker.episode_starts
    lengths = walker.episode_ends - walker.episode_starts
    assert lengths.tolist() == [1000] * 5 + [672, 1000, 1000, 1000, 1000, 328]
    assert np.flatnonzero(walker.terminals).tolist() == [5671]

    hopper = load_dataset(peer_demos / "wgail/Hopper-v2_stage1.npy")
    assert hopper.n_trajectories == 26
    assert hopper.episode_starts[:3].tolist() == [0, 237, 475]
    assert hopper.episode_starts[-5:].tolist() == [5000, 6000, 7000, 8000, 9000]
    assert hopper.terminals.sum() == 20
    assert hopper.terminals[236] and not hopper.terminals[4999]


def test_wgail_reads_confidence_beside_it(peer_demos: Path, tmp_path: Path) -> None:
    shutil.copy(peer_demos / "wgail/Walker2d-v2_stage1_conf.npy", tmp_path)
    np.save(tmp_path / "Walker2d-v2_stage1.npy", np.zeros((10000, 23)))
    dataset = load_dataset(tmp_path / "Walker2d-v2_stage1.npy")
    assert dataset.confidence is not None
    assert np.unique(dataset.confidence[:5000]).tolist() == [0.39]
    assert np.unique(dataset.confidence[5000:]).tolist() == [0.85]


def test_env_id_validates_and_overrides(peer_demos: Path, tmp_path: Path) -> None:
    path = peer_demos / "2iwil/Swimmer-v2_mixture.npy"
    assert load_dataset(path, env_id="Swimmer-v4").env_id == "Swimmer-v4"
    with pytest.raises(DatasetError, match="Swimmer-v2 data, not Hopper-v5"):
        load_dataset(path, env_id="Hopper-v5")
    renamed = tmp_path / "pairs_mixture.npy"
    shutil.copy(path, renamed)
    with pytest.raises(DatasetError, match="pass env_id"):
        load_dataset(renamed)
    assert load_dataset(renamed, env_id="Swimmer-v5").obs_dim == 8
    with pytest.raises(DatasetError, match="10 wide, expected"):
        load_dataset(renamed, env_id="Hopper-v5")


def test_unrecognised_and_missing_files(peer_demos: Path, tmp_path: Path) -> None:
    with pytest.raises(DatasetError, match="no such file"):
        load_dataset(tmp_path / "absent.npz")
    other = tmp_path / "notes.txt"
    other.write_text("hello")
    with pytest.raises(DatasetError, match=r"notes\.txt: unrecognised.*\*\.h5"):
        load_dataset(other)
    with pytest.raises(DatasetError, match="confidence file"):
        load_dataset(peer_demos / "2iwil/Ant-v2_mixture_conf.npy")
    bad_h5 = tmp_path / "Hopper-v2_bad.h5"
    import h5py

    with h5py.File(bad_h5, "w") as h5:
        h5["states"] = np.zeros((3, 11))
    with pytest.raises(DatasetError, match="missing HDF5 datasets expert_states"):
        load_dataset(bad_h5)


def test_npz_round_trip_keeps_content_hash(peer_demos: Path, tmp_path: Path) -> None:
    dataset = load_dataset(peer_demos / "pn-gail/Pendulum-v1_mixture.npy")
    first = dataset.save(tmp_path / "a.npz")
    again = load_dataset(first)
    assert again.content_hash() == dataset.content_hash()
    assert again.save(tmp_path / "b.npz") and (
        load_dataset(tmp_path / "b.npz").content_hash() == dataset.content_hash()
    )
    assert again.provenance == dataset.provenance
    assert again.traj_meta == dataset.traj_meta
    changed = dataset.replace(acts=dataset.acts + 1)
    assert changed.content_hash() != dataset.content_hash()
    with pytest.raises(DatasetError, match="Pendulum-v1 data, not Hopper-v5"):
        load_dataset(first, env_id="Hopper-v5")


def test_validate_for_env_names_both_shapes(peer_demos: Path) -> None:
    dataset = load_dataset(peer_demos / "pn-gail/Pendulum-v1_mixture.npy")
    pendulum = gym.make("Pendulum-v1")
    validate_for_env(dataset, pendulum.observation_space, pendulum.action_space)
    box = gym.spaces.Box(-1, 1, shape=(11,))
    with pytest.raises(DatasetError, match=r"has \(3,\).*space has \(11,\)"):
        validate_for_env(dataset, box, pendulum.action_space)
    with pytest.raises(DatasetError, match=r"action.*\(1,\).*\(3,\)"):
        validate_for_env(
            dataset, pendulum.observation_space, gym.spaces.Box(-1, 1, shape=(3,))
        )
    assert isinstance(dataset, Dataset)
