"""The policy export: same actions as SB3, and a lossless file round trip."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from pcail.experts.hyperparams import CONFIGS
from pcail.experts.policy import ExpertPolicy
from pcail.experts.train import build_model, export_policy


@pytest.mark.parametrize("env_id", ["Hopper-v5", "HalfCheetah-v5"])
def test_export_matches_sb3_and_round_trips(env_id: str, tmp_path: Path) -> None:
    torch.set_num_threads(1)
    model = build_model(env_id, CONFIGS[env_id], seed=0)
    venv = model.get_env()
    venv.obs_rms.mean[:] = np.linspace(-1, 1, venv.obs_rms.mean.size)
    venv.obs_rms.var[:] = np.linspace(0.5, 2, venv.obs_rms.var.size)
    policy = export_policy(model)
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(32, policy.obs_dim)).astype(np.float32)
    expected, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
    np.testing.assert_allclose(policy(obs), expected, atol=1e-5)

    loaded = ExpertPolicy.from_file(policy.save(tmp_path / "p.npz"))
    np.testing.assert_allclose(loaded(obs), policy(obs), atol=1e-6)
    assert loaded.activation == CONFIGS[env_id].activation
    assert loaded.act_dim == venv.action_space.shape[0]


def test_load_unknown_checkpoint_fails() -> None:
    with pytest.raises(FileNotFoundError):
        ExpertPolicy.load("Hopper-v5", "no_such_checkpoint")
