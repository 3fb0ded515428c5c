"""The MuJoCo dataset generators on a tiny budget."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pcail.data.dataset import Dataset
from pcail.data.generators.mujoco import (
    GENERATORS,
    TASKS,
    generate_noise_dataset,
    generate_progression_dataset,
)
from pcail.envs.factory import make_env
from pcail.experts.policy import load_records

COMMITTED = [env_id for env_id in TASKS.values() if env_id in load_records()]


def _first_committed() -> str:
    if not COMMITTED:
        pytest.skip("no expert committed yet (experts.json)")
    return COMMITTED[0]


def _check_structure(dataset: Dataset, env_id: str) -> None:
    env = make_env(env_id)
    nq, nv = env.unwrapped.model.nq, env.unwrapped.model.nv
    assert dataset.obs_dim == env.observation_space.shape[0]
    assert dataset.act_dim == env.action_space.shape[0]
    assert dataset.qpos.shape == (len(dataset), nq)
    assert dataset.qvel.shape == (len(dataset), nv)
    assert np.isfinite(dataset.next_obs).all()
    first, second = dataset.consecutive_pairs()
    np.testing.assert_array_equal(dataset.next_obs[first], dataset.obs[second])
    assert len(dataset.traj_meta) == dataset.n_trajectories
    assert dataset.provenance["content_hash"] == dataset.content_hash()
    ends = dataset.episode_ends - 1
    assert not dataset.terminals[np.setdiff1d(np.arange(len(dataset)), ends)].any()


def test_progression_dataset(tmp_path: Path) -> None:
    env_id = _first_committed()
    dataset = generate_progression_dataset(env_id, n_per_level=1, seed=0)
    _check_structure(dataset, env_id)
    levels = [meta["level"] for meta in dataset.traj_meta]
    assert levels == sorted(levels)
    confidence = dataset.confidence[dataset.episode_starts]
    assert np.all(np.diff(confidence) >= 0) and confidence[-1] > confidence[0]
    assert confidence[-1] == 1.0
    steps = [meta["step"] for meta in dataset.traj_meta]
    assert steps == sorted(steps)
    loaded = Dataset.load(dataset.save(tmp_path / "d.npz"))
    assert loaded.content_hash() == dataset.content_hash()


def test_noise_dataset_and_registry() -> None:
    env_id = _first_committed()
    dataset = generate_noise_dataset(env_id, n_per_level=1, seed=0, noise_stds=(0, 0.6))
    _check_structure(dataset, env_id)
    assert [m["noise_std"] for m in dataset.traj_meta] == [0.0, 0.6]
    assert dataset.confidence[0] == 1.0
    assert set(GENERATORS) == {
        f"{task}-{kind}" for task in TASKS for kind in ("progression", "noise")
    }
    assert all(fn.__doc__ for fn in GENERATORS.values())
