"""The batched simulator and the SB3 VecEnv match single envs step for step."""

from __future__ import annotations

import numpy as np
import pytest
from stable_baselines3.common.vec_env import VecEnv

from pcail.envs.usv import USVReconEnv
from pcail.envs.usv.batched import TaskParams
from pcail.envs.usv.vec_env import USVVecEnv

N_ENVS, SEED, STEPS, MAX_STEPS = 4, 10, 300, 60


def test_vec_env_matches_single_envs_with_the_same_seeds() -> None:
    venv = USVVecEnv(N_ENVS, seed=SEED, task=TaskParams(max_steps=MAX_STEPS))
    assert isinstance(venv, VecEnv)
    envs = [USVReconEnv(max_steps=MAX_STEPS) for _ in range(N_ENVS)]
    single_obs = np.stack([env.reset(seed=SEED + i)[0] for i, env in enumerate(envs)])
    np.testing.assert_allclose(venv.reset(), single_obs, atol=1e-6)
    for i, env in enumerate(envs):
        assert venv.reset_infos[i]["layout"] == env.layout.to_dict()
    rng = np.random.default_rng(0)
    ends = {"success": 0, "collision": 0, "truncated": 0}
    for _ in range(STEPS):
        acts = np.clip(rng.uniform(-1, 1, (N_ENVS, 2)) + 0.6, -1, 1).astype(np.float32)
        obs, rews, dones, infos = venv.step(acts)
        assert obs.dtype == np.float32 and rews.dtype == np.float32
        for i, env in enumerate(envs):
            single, rew, terminated, truncated, info = env.step(acts[i])
            assert dones[i] == (terminated or truncated)
            assert rews[i] == pytest.approx(rew, abs=1e-5)
            assert infos[i]["path_length"] == pytest.approx(info["path_length"])
            if terminated or truncated:
                np.testing.assert_allclose(
                    infos[i]["terminal_observation"], single, atol=1e-6
                )
                assert infos[i]["TimeLimit.truncated"] == truncated
                ends["success"] += info["success"]
                ends["collision"] += info["collision"]
                ends["truncated"] += truncated
                single, _ = env.reset()
                assert venv.reset_infos[i]["layout"] == env.layout.to_dict()
            else:
                assert "terminal_observation" not in infos[i]
            np.testing.assert_allclose(obs[i], single, atol=1e-6)
    assert ends["collision"] > 0 and ends["truncated"] > 0, ends


def test_vec_env_seeding_and_attributes() -> None:
    first = USVVecEnv(2, seed=3).reset()
    np.testing.assert_array_equal(USVVecEnv(2, seed=3).reset(), first)
    venv = USVVecEnv(2)
    venv.seed(3)
    np.testing.assert_array_equal(venv.reset(), first)
    assert venv.get_attr("task") == [venv.task, venv.task]
    assert venv.env_is_wrapped(object) == [False, False]
    with pytest.raises(ValueError):
        venv.set_attr("task", TaskParams(), indices=[0])


def test_boats_do_not_interact_in_a_batch() -> None:
    venv = USVVecEnv(6, seed=1)
    venv.reset()
    pair = USVVecEnv(2, seed=1)
    pair.reset()
    acts = np.tile([[0.9, 0.7]], (6, 1))
    for _ in range(40):
        obs, rews, *_ = venv.step(acts)
        pair_obs, pair_rews, *_ = pair.step(acts[:2])
        np.testing.assert_allclose(obs[:2], pair_obs, atol=1e-6)
        np.testing.assert_allclose(rews[:2], pair_rews, atol=1e-6)
