"""The learned reward's scaling (``ppo.norm_reward``)."""

from __future__ import annotations

import numpy as np
import pytest

from pcail.trainer.reward_wrapper import RewardScaler


def _rewards() -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(0)
    rews = rng.uniform(0.0, 5.0, size=(256, 4))
    starts = np.zeros_like(rews)
    starts[::100] = 1.0
    return rews, starts


def test_scaling_divides_by_the_discounted_returns_std():
    rews, starts = _rewards()
    scaler = RewardScaler(4, 0.99)
    scaled = scaler(rews, starts)
    ratio = rews / scaled
    assert np.allclose(ratio, ratio[0, 0]) and ratio[0, 0] == pytest.approx(
        np.sqrt(scaler.rms.var + 1e-8)
    )
    assert ratio[0, 0] > 5.0  # returns over ~100 steps are far wider than a step


def test_off_passes_rewards_through():
    rews, starts = _rewards()
    off, on = RewardScaler(4, 0.99, enabled=False), RewardScaler(4, 0.99)
    assert np.array_equal(off(rews, starts), rews)
    assert not np.allclose(on(rews, starts), rews)
