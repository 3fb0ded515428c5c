"""Behavioural cloning run: no environment interaction, periodic evaluation.

``bc_steps`` Adam steps of :class:`~pcail.algorithms.bc.BCLearner` (``bc``) or
:class:`~pcail.algorithms.bc_conf.ConfidenceWeightedBC` (``bc-conf``); an
"iteration" is ``bc_eval_every`` steps, after which the policy is evaluated
with the shared protocol. Observations are normalised with the
demonstrations' statistics (frozen).
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
from stable_baselines3.common.policies import ActorCriticPolicy

from pcail.algorithms.bc import BCLearner
from pcail.algorithms.bc_conf import ConfidenceWeightedBC, confidence_weights
from pcail.algorithms.demos import DemoTensors
from pcail.config import TrainConfig
from pcail.reporting import Reporter
from pcail.trainer import checkpoint as ckpt
from pcail.trainer.evaluation import evaluate, run_score
from pcail.trainer.setup import policy_kwargs, spaces_of


class BCTrainer:
    """Fits the shared Gaussian MLP policy to all demonstrations (a
    :class:`~pcail.trainer.interface.Trainer`)."""

    def __init__(
        self,
        config: TrainConfig,
        demos: DemoTensors,
        rng: np.random.Generator,
        out_dir: Path,
        reporter: Reporter,
        device: torch.device,
        log: Any = print,
    ) -> None:
        self.config, self.out_dir, self.reporter, self.rng = (
            config,
            out_dir,
            reporter,
            rng,
        )
        obs_space, act_space = spaces_of(config.env_id)
        self.policy = ActorCriticPolicy(
            obs_space, act_space, lambda _: 3e-4, **policy_kwargs()
        ).to(device)
        self.mean = demos.obs.mean(0)
        self.std = demos.obs.std(0).clamp_min(1e-3)
        self.learner = self.make_learner((demos.obs - self.mean) / self.std, demos)
        self.iteration = 0
        self.eval_returns: list[float] = []
        self.wall_s = 0.0

    def make_learner(self, obs: torch.Tensor, demos: DemoTensors) -> BCLearner:
        """The learner over normalised ``obs``; variants override this."""
        p = self.config.params
        return BCLearner(
            self.policy, obs, demos.acts, p.bc_lr, p.bc_batch_size, self.rng
        )

    def prepare(self) -> dict[str, float]:
        return {}

    def _normalize(self, obs: np.ndarray) -> np.ndarray:
        mean, std = self.mean.cpu().numpy(), self.std.cpu().numpy()
        return (obs - mean) / std

    def train(self) -> bool:
        p = self.config.params
        n_iter = math.ceil(p.bc_steps / p.bc_eval_every)
        while self.iteration < n_iter:
            if self.reporter.should_stop():
                return True
            start = time.perf_counter()
            losses = [self.learner.step() for _ in range(p.bc_eval_every)]
            self.wall_s += time.perf_counter() - start
            k = self.iteration
            self.iteration += 1

            def policy(obs: np.ndarray) -> np.ndarray:
                return self.policy.predict(obs, deterministic=True)[0]

            result = evaluate(
                self.config.env_id,
                policy,
                self._normalize,
                self.config.eval_episodes,
                self.config.seed,
                self.config.record_all_episodes,
            )
            self.eval_returns.append(float(np.mean(result.returns)))
            metrics = {
                "time/iteration": float(k),
                "time/timesteps": 0.0,
                "time/wall_s": self.wall_s,
                "bc/nll": float(np.mean(losses)),
                **result.metrics(self.config.env_id),
            }
            for episode, recording in enumerate(result.recordings):
                self.reporter.on_rollout(
                    {**recording, "iteration": k, "episode": episode, "timesteps": 0}
                )
            self.reporter.on_metrics(k, metrics)
            self.reporter.on_progress(
                self.iteration * p.bc_eval_every, self.config.progress_total
            )
            ce = self.config.checkpoint_every
            if ce and self.iteration % ce == 0 and self.iteration < n_iter:
                self.save_checkpoint()
        return False

    @property
    def score(self) -> float:
        return run_score(self.eval_returns)

    @property
    def num_timesteps(self) -> int:
        return 0  # no environment interaction

    def save_checkpoint(self) -> None:
        state = {
            "iteration": self.iteration,
            "eval_returns": self.eval_returns,
            "wall_s": self.wall_s,
            "policy": self.policy.state_dict(),
            "optimizer": self.learner.opt.state_dict(),
            "rng": ckpt.rng_state(self.rng),
        }
        ckpt.write_checkpoint(
            self.out_dir, lambda folder: torch.save(state, folder / "state.pt")
        )

    def restore(self, state: dict[str, Any]) -> None:
        self.policy.load_state_dict(state["policy"])
        self.learner.opt.load_state_dict(state["optimizer"])
        self.iteration, self.wall_s = state["iteration"], state["wall_s"]
        self.eval_returns = list(state["eval_returns"])
        ckpt.restore_rng(self.rng, state["rng"])

    def save_final(self) -> None:
        self.policy.save(str(self.out_dir / "policy.pt"))
        np.savez(
            self.out_dir / "obs_norm.npz",
            mean=self.mean.cpu().numpy(),
            std=self.std.cpu().numpy(),
        )


class ConfidenceBCTrainer(BCTrainer):
    """``bc-conf``: BC weighted by the 2IWIL confidence (see ``bc_conf``)."""

    learner: ConfidenceWeightedBC

    def make_learner(self, obs: torch.Tensor, demos: DemoTensors) -> BCLearner:
        p = self.config.params
        conf = confidence_weights(demos, self.config.label_fraction, p, self.rng)
        return ConfidenceWeightedBC(
            self.policy, obs, demos.acts, conf, p.bc_lr, p.bc_batch_size, self.rng
        )

    def prepare(self) -> dict[str, float]:
        return {"assess/conf_mean": float(self.learner.confidence.mean())}
