"""ARS: the linear export acts as ``clip(M s)``; a short search is publishable."""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import numpy as np

from pcail.experts.ars import ARSConfig, linear_policy, train
from pcail.experts.policy import ExpertPolicy


def test_linear_export_is_clipped_matrix_product(tmp_path: Path) -> None:
    space = gym.spaces.Box(-1.0, 1.0, shape=(2,))
    matrix = np.array([[1.0, -2.0, 0.5], [0.1, 0.2, 0.3]])
    policy = ExpertPolicy.from_file(
        linear_policy(matrix, space).save(tmp_path / "p.npz")
    )
    obs = np.array([[0.2, 0.1, 0.4], [3.0, 0.0, 0.0]])
    expected = np.clip(obs @ matrix.T, -1.0, 1.0)
    np.testing.assert_allclose(policy(obs), expected, atol=1e-6)


def test_short_search_writes_a_publishable_run(tmp_path: Path) -> None:
    summary = train(
        "Swimmer-v5",
        timesteps=4000,
        seed=0,
        out_dir=tmp_path,
        checkpoint_every=2000,
        n_eval=1,
        config=ARSConfig(n_directions=1, top_directions=1),
    )
    assert summary["timesteps"] == 4000  # two antithetic pairs of 1000 steps
    assert [c["step"] for c in summary["checkpoints"]] == [2000, 4000]
    assert json.loads((tmp_path / "summary.json").read_text()) == summary
    first = ExpertPolicy.from_file(tmp_path / "checkpoints/step_00002000.npz")
    last = ExpertPolicy.from_file(tmp_path / "checkpoints/step_00004000.npz")
    assert first.obs_dim == 8 and first.act_dim == 2
    assert not np.allclose(first.layers[0][0], last.layers[0][0])  # it moved
