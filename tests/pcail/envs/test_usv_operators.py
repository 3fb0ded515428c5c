"""The default simulated-operator demonstrations: calibration, structure, replay."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest

from pcail.data.dataset import Dataset
from pcail.data.generators.usv_operators import generate_operator_dataset
from pcail.envs import USV_ENV_ID
from pcail.envs.usv import USVReconEnv, usv_metrics
from pcail.envs.usv.layout import Layout
from pcail.envs.usv.operators import OperatorProfile
from pcail.envs.usv.planner import plan_route

PAPER = {"success_rate": 0.62, "path_efficiency": 1.48, "safety_rate": 0.82}
TOLERANCE = {"success_rate": 0.05, "path_efficiency": 0.05, "safety_rate": 0.05}


@pytest.fixture(scope="module")
def dataset() -> Dataset:
    return generate_operator_dataset()


def test_default_set_is_calibrated_to_the_paper(dataset: Dataset) -> None:
    metrics = usv_metrics(dataset.traj_meta)
    for key, target in PAPER.items():
        assert abs(metrics[key] - target) <= TOLERANCE[key], (key, metrics)
    outcomes = [meta["outcome"] for meta in dataset.traj_meta]
    assert outcomes.count("success") / 200 == metrics["success_rate"]
    assert 1 - outcomes.count("collision") / 200 == metrics["safety_rate"]
    assert 0.15 <= outcomes.count("timeout") / 200 <= 0.25


def test_trajectories_in_collection_order_with_learning_operators(
    dataset: Dataset,
) -> None:
    assert dataset.n_trajectories == 200 and dataset.env_id == USV_ENV_ID
    metas = dataset.traj_meta
    assert [m["operator"] for m in metas] == [k % 5 for k in range(200)]
    assert [m["episode"] for m in metas] == [k // 5 for k in range(200)]
    skills = np.array([m["skill"] for m in metas]).reshape(40, 5)
    assert np.all(skills[-10:].mean(axis=0) > skills[:5].mean(axis=0) + 0.2)
    success = np.array([m["outcome"] == "success" for m in metas]).reshape(40, 5)
    assert success[20:].mean() > success[:20].mean() + 0.2
    for meta, sl in zip(metas, dataset.trajectory_slices(), strict=True):
        np.testing.assert_allclose(dataset.confidence[sl], meta["skill"], rtol=1e-6)
    assert dataset.provenance["content_hash"] == dataset.content_hash()
    assert dataset.provenance["parameters"] == {
        "n_trajectories": 200,
        "n_operators": 5,
        "seed": 0,
    }


def test_arrays_line_up_and_terminals_mark_true_ends(dataset: Dataset) -> None:
    assert dataset.obs.shape[1] == 32 and dataset.acts.shape[1] == 2
    assert np.all(np.abs(dataset.acts) <= 1.0)
    for meta, sl in zip(dataset.traj_meta, dataset.trajectory_slices(), strict=True):
        np.testing.assert_array_equal(dataset.next_obs[sl][:-1], dataset.obs[sl][1:])
        np.testing.assert_allclose(dataset.qpos[sl][0], meta["layout"]["start"])
        terminals = dataset.terminals[sl]
        assert not terminals[:-1].any()
        assert terminals[-1] == (meta["outcome"] != "timeout")
        if meta["outcome"] == "timeout":
            assert sl.stop - sl.start == 400


def test_trajectories_replay_exactly_in_the_env(dataset: Dataset) -> None:
    slices = list(dataset.trajectory_slices())
    picked = {}
    for k, meta in enumerate(dataset.traj_meta):
        picked.setdefault(meta["outcome"], k)
    assert set(picked) == {"success", "collision", "timeout"}
    for k in picked.values():
        meta, sl = dataset.traj_meta[k], slices[k]
        env = USVReconEnv(layout=meta["layout"])
        obs, _ = env.reset(seed=0)
        np.testing.assert_array_equal(obs, dataset.obs[sl][0])
        for t, act in enumerate(dataset.acts[sl]):
            obs, rew, terminated, truncated, info = env.step(act)
            np.testing.assert_allclose(obs, dataset.next_obs[sl][t], atol=1e-6)
            assert rew == pytest.approx(dataset.rews[sl][t], abs=1e-5)
        assert terminated or truncated
        assert info["path_length"] == pytest.approx(meta["path_length"])
        np.testing.assert_allclose(info["pose"], meta["final_pose"])


def test_prefix_of_the_set_is_the_smaller_set_and_saves(
    dataset: Dataset, tmp_path: Path
) -> None:
    small = generate_operator_dataset(n_trajectories=10)
    n = int(dataset.episode_ends[9])
    np.testing.assert_array_equal(small.obs, dataset.obs[:n])
    np.testing.assert_array_equal(small.acts, dataset.acts[:n])
    assert small.traj_meta == dataset.traj_meta[:10]
    loaded = Dataset.load(small.save(tmp_path / "usv.npz"))
    assert loaded.content_hash() == small.content_hash()
    assert loaded.traj_meta == small.traj_meta


def test_skill_improves_every_part_of_the_profile() -> None:
    novice, expert = OperatorProfile.from_skill(0.0), OperatorProfile.from_skill(1.0)
    assert novice.delay > expert.delay and novice.noise > expert.noise
    assert novice.berth < expert.berth and novice.detour > expert.detour
    assert novice.throttle < expert.throttle


def test_planned_route_keeps_the_berth_around_a_blocking_obstacle() -> None:
    layout = Layout(
        obstacles=[[0.0, 0.0, 10.0]],
        start=[-50.0, 0.0, 0.0],
        target=[50.0, 0.0],
        current=[0.0, 0.0],
    )
    route = np.vstack([layout.start[:2], plan_route(layout, inflation=4.0)])
    np.testing.assert_array_equal(route[-1], layout.target)
    dense = np.concatenate(
        [np.linspace(a, b, 50) for a, b in itertools.pairwise(route)]
    )
    assert np.hypot(*dense.T).min() >= 14.0 - 1e-9
    length = np.hypot(*np.diff(route, axis=0).T).sum()
    assert length < 1.15 * 100.0
