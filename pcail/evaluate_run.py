"""Evaluate a finished run's saved policy: ``pcail eval RUN_DIR``.

Adversarial runs saved ``policy.zip`` (SB3 PPO) and ``vecnormalize.pkl``;
BC runs saved ``policy.pt`` and ``obs_norm.npz``. The episodes follow the
shared protocol (:mod:`pcail.trainer.evaluation`), with ``seed`` in place of
the run's own; USV runs also report the task metrics.
"""

from __future__ import annotations

import pickle
from collections.abc import Callable
from pathlib import Path

import numpy as np

from pcail.config import TrainConfig
from pcail.trainer.evaluation import Policy, evaluate


def load_policy(run_dir: Path) -> tuple[Policy, Callable[[np.ndarray], np.ndarray]]:
    """The run's deterministic policy and its observation normaliser."""
    if (run_dir / "policy.zip").exists():
        from stable_baselines3 import PPO

        model = PPO.load(run_dir / "policy.zip", device="cpu")
        with (run_dir / "vecnormalize.pkl").open("rb") as fh:
            vecnorm = pickle.load(fh)
        rms, eps, clip = vecnorm.obs_rms, vecnorm.epsilon, vecnorm.clip_obs

        def normalize(obs: np.ndarray) -> np.ndarray:
            return np.clip((obs - rms.mean) / np.sqrt(rms.var + eps), -clip, clip)

        return (lambda obs: model.predict(obs, deterministic=True)[0]), normalize
    if (run_dir / "policy.pt").exists():
        from stable_baselines3.common.policies import ActorCriticPolicy

        policy = ActorCriticPolicy.load(str(run_dir / "policy.pt"), device="cpu")
        stats = np.load(run_dir / "obs_norm.npz")
        mean, std = stats["mean"], stats["std"]
        return (lambda obs: policy.predict(obs, deterministic=True)[0]), (
            lambda obs: (obs - mean) / std
        )
    raise FileNotFoundError(
        f"{run_dir}: no policy.zip or policy.pt; is it a finished run?"
    )


def evaluate_run(run_dir: Path, episodes: int = 10, seed: int = 0) -> dict[str, float]:
    config_path = run_dir / "config.json"
    if not config_path.exists():
        raise FileNotFoundError(f"{run_dir}: no config.json; is it a run folder?")
    config = TrainConfig.from_json(config_path.read_text())
    policy, normalize = load_policy(run_dir)
    return evaluate(config.env_id, policy, normalize, episodes, seed).metrics(
        config.env_id
    )
