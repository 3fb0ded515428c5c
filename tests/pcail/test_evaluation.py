"""The batched evaluator: the same episodes as one-at-a-time, the first recorded."""

from __future__ import annotations

import numpy as np

from pcail.envs.factory import make_env
from pcail.trainer.evaluation import EVAL_SEED_OFFSET, Evaluator, evaluate

W = np.random.default_rng(0).normal(size=(11, 3)) * 0.5


def policy(obs: np.ndarray) -> np.ndarray:
    """Deterministic, state-dependent, batched: Hopper falls at different times."""
    return np.tanh(obs @ W)


def one_at_a_time(episodes: int, seed: int) -> tuple[list[float], list[int]]:
    returns, lengths = [], []
    env = make_env("Hopper-v5")
    for i in range(episodes):
        obs, _ = env.reset(seed=seed + EVAL_SEED_OFFSET + i)
        total, steps, done = 0.0, 0, False
        while not done:
            obs, rew, terminated, truncated, _ = env.step(policy(obs[None])[0])
            total, steps = total + float(rew), steps + 1
            done = terminated or truncated
        returns.append(total)
        lengths.append(steps)
    env.close()
    return returns, lengths


def test_batched_episodes_equal_sequential_ones_and_the_first_is_recorded():
    result = evaluate("Hopper-v5", policy, lambda o: o, 4, seed=3)
    returns, lengths = one_at_a_time(4, seed=3)
    assert len(set(lengths)) > 1  # episodes end at different steps
    np.testing.assert_allclose(result.returns, returns, rtol=1e-5)
    assert result.lengths == lengths
    rec = result.recording
    assert rec["length"] == lengths[0] and len(rec["acts"]) == lengths[0]
    assert len(rec["obs"]) == lengths[0] + 1
    assert rec["states"]["qpos"].shape[0] == lengths[0] + 1
    assert np.isclose(rec["rews"].sum(), returns[0], rtol=1e-5)
    assert len(result.final_infos) == 4 and all(result.final_infos)


def test_an_evaluator_repeats_the_same_episodes():
    evaluator = Evaluator("Pendulum-v1", 2, seed=0)
    try:
        first = evaluator(lambda o: np.zeros((len(o), 1)), lambda o: o)
        again = evaluator(lambda o: np.zeros((len(o), 1)), lambda o: o)
    finally:
        evaluator.close()
    assert first.returns == again.returns and first.lengths == [200, 200]
    assert first.returns[0] != first.returns[1]
    m = first.metrics("Pendulum-v1", "eval/return_stochastic")
    assert set(m) == {"eval/return_stochastic_mean", "eval/return_stochastic_std"}


def test_every_episode_can_be_recorded_each_with_its_seed():
    result = evaluate("Hopper-v5", policy, lambda o: o, 3, seed=3, record_all=True)
    assert [r["seed"] for r in result.recordings] == [
        3 + EVAL_SEED_OFFSET + i for i in range(3)
    ]
    for rec, ret, length in zip(
        result.recordings, result.returns, result.lengths, strict=True
    ):
        assert rec["length"] == length and len(rec["obs"]) == length + 1
        assert np.isclose(rec["rews"].sum(), ret, rtol=1e-5)
    assert len(evaluate("Hopper-v5", policy, lambda o: o, 3, seed=3).recordings) == 1
