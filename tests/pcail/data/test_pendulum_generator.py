"""Scripted Pendulum demonstrators and the bundled 1:4 mixture."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from pcail.data import DatasetError, load_dataset
from pcail.data.bundle import BUNDLED, bundled_dataset_path
from pcail.data.generators import generate, resolve_generator
from pcail.data.generators.pendulum import (
    OPTIMAL,
    SUBOPTIMAL,
    ControllerParams,
    PendulumController,
)


def _mean_return(params: ControllerParams, episodes: int) -> float:
    env = gym.make("Pendulum-v1")
    rng = np.random.default_rng(123)
    returns = []
    for seed in range(episodes):
        controller = PendulumController(params, rng)
        obs, _ = env.reset(seed=1000 + seed)
        controller.reset(obs)
        total, done = 0.0, False
        while not done:
            obs, rew, terminated, truncated, _ = env.step(controller(obs))
            total += float(rew)
            done = terminated or truncated
        returns.append(total)
    return float(np.mean(returns))


def test_optimal_is_clearly_better_than_suboptimal() -> None:
    optimal = _mean_return(OPTIMAL, 20)
    suboptimal = _mean_return(SUBOPTIMAL, 20)
    assert optimal > -170  # measured: -155 on these 20 starts
    assert suboptimal < -450  # measured: -710
    assert optimal - suboptimal > 300


def test_mixture_structure_and_confidence() -> None:
    dataset = generate("pendulum-mixture", seed=3)
    assert dataset.env_id == "Pendulum-v1"
    assert len(dataset) == 1000
    np.testing.assert_array_equal(dataset.episode_starts, [0, 200, 400, 600, 800])
    kinds = [m["demonstrator"] for m in dataset.traj_meta]
    assert kinds == ["optimal"] + ["sub-optimal"] * 4
    per_traj = dataset.confidence[dataset.episode_starts]
    assert per_traj[0] == 1.0
    assert np.all((per_traj[1:] >= 0.0) & (per_traj[1:] < 1.0))
    returns = np.add.reduceat(dataset.rews, dataset.episode_starts)
    np.testing.assert_allclose(returns, [m["return"] for m in dataset.traj_meta])
    assert returns[0] > returns[1:].max()
    generated_by = dataset.provenance["generated_by"]
    assert generated_by == {"name": "pendulum-mixture", "seed": 3, "options": {}}
    assert not dataset.terminals.any()
    assert np.isfinite(dataset.next_obs).all()
    np.testing.assert_array_equal(dataset.next_obs[:199], dataset.obs[1:200])


def test_qpos_qvel_replay_the_steps() -> None:
    dataset = generate("pendulum-mixture", seed=1)
    np.testing.assert_allclose(np.cos(dataset.qpos[:, 0]), dataset.obs[:, 0], atol=1e-6)
    np.testing.assert_allclose(dataset.qvel[:, 0], dataset.obs[:, 2], atol=1e-5)
    env = gym.make("Pendulum-v1")
    env.reset(seed=0)
    for t in (0, 250, 999):
        env.unwrapped.state = np.array([dataset.qpos[t, 0], dataset.qvel[t, 0]])
        next_obs, rew, *_ = env.step(dataset.acts[t])
        np.testing.assert_allclose(next_obs, dataset.next_obs[t], atol=1e-5)
        assert rew == pytest.approx(dataset.rews[t], abs=1e-5)


def test_generation_is_deterministic_per_seed() -> None:
    a = generate("pendulum-mixture", seed=7)
    assert a.content_hash() == generate("pendulum-mixture", seed=7).content_hash()
    assert a.content_hash() != generate("pendulum-mixture", seed=8).content_hash()


def test_bundled_file_is_what_its_generator_makes() -> None:
    path = bundled_dataset_path("pendulum_mixture")
    bundled = load_dataset(path)
    name, seed = BUNDLED["pendulum_mixture"]
    assert bundled.content_hash() == generate(name, seed).content_hash(), (
        f"regenerate with: pcail data generate {name} --seed {seed} --out {path}"
    )
    assert path.stat().st_size < 200_000
    with pytest.raises(DatasetError, match="no bundled dataset 'nope'"):
        bundled_dataset_path("nope")


def test_bundled_name_loads_as_the_service_names_it(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)  # no folder "bundled" here
    by_name = load_dataset("bundled/pendulum_mixture", env_id="Pendulum-v1")
    by_path = load_dataset(bundled_dataset_path("pendulum_mixture"))
    assert by_name.content_hash() == by_path.content_hash()
    with pytest.raises(DatasetError, match="no bundled dataset 'nope'"):
        load_dataset("bundled/nope")


def test_unknown_generator_and_option_are_errors() -> None:
    with pytest.raises(DatasetError, match="known: pendulum-mixture"):
        resolve_generator("usv-operators", {"pendulum-mixture": "x:y"})
    with pytest.raises(DatasetError, match=r"'pendulum-mixture'.*n_experts"):
        generate("pendulum-mixture", seed=0, n_experts=2)
    small = generate("pendulum-mixture", seed=0, n_suboptimal=1)
    assert small.n_trajectories == 2


def test_registry_entries_resolve_lazily() -> None:
    table = {
        "direct": lambda seed: generate("pendulum-mixture", seed),
        "item": "pcail.data.bundle:BUNDLED[pendulum_mixture]",
    }
    assert resolve_generator("item", table) == ("pendulum-mixture", 0)
    assert generate("direct", 2, table).n_trajectories == 5


def test_every_registered_generator_resolves() -> None:
    from pcail.data.generators import GENERATORS

    for name in GENERATORS:
        assert callable(resolve_generator(name)), name
