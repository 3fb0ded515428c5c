"""The adversarial training loop shared by every method except BC.

One iteration ``k``: PPO collects ``n_steps * n_envs`` transitions under the
learned reward (:class:`~pcail.trainer.reward_wrapper.LearnedRewardVecEnv`);
at the end of the rollout the method updates its scores and discriminator on
them (SB3 callback ``on_rollout_end``, before PPO's own update); then PPO
updates. Every ``eval_every`` iterations the policy is evaluated; every
``checkpoint_every`` iterations a checkpoint is written.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.vec_env import VecNormalize

from pcail.algorithms import METHODS, MethodContext
from pcail.algorithms.base import AdversarialMethod
from pcail.algorithms.demos import DemoTensors, PolicyBatch
from pcail.config import TrainConfig
from pcail.reporting import Reporter
from pcail.trainer import checkpoint as ckpt
from pcail.trainer.absorbing import (
    absorbing_rows,
    demos_with_absorbing,
    terminal_rewards,
    transitions_with_absorbing,
    with_flag,
)
from pcail.trainer.evaluation import Evaluator, run_score
from pcail.trainer.reward_wrapper import (
    RewardScaler,
    TransitionRecorder,
    relabel_rollout,
)
from pcail.trainer.setup import make_ppo, make_vec_env

DEMO_SCORE_ROWS = 4096
"""At most this many demonstration samples are scored into each recording."""


def demo_rows(n: int) -> np.ndarray:
    """Evenly spaced row indices of ``min(n, DEMO_SCORE_ROWS)`` demonstrations."""
    return np.unique(np.linspace(0, n - 1, min(n, DEMO_SCORE_ROWS)).astype(np.int64))


GEN_KEYS = (
    "policy_gradient_loss",
    "value_loss",
    "entropy_loss",
    "approx_kl",
    "clip_fraction",
    "loss",
    "explained_variance",
    "std",
)


class _RolloutEnd(BaseCallback):
    """Calls the trainer's discriminator step between collection and PPO's update."""

    def __init__(self, trainer: AdversarialTrainer) -> None:
        super().__init__()
        self.trainer = trainer

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        self.trainer.on_rollout_end(self.locals["values"], self.locals["dones"])


class AdversarialTrainer:
    """PPO generator + an :class:`AdversarialMethod` discriminator (a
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
        return_range: tuple[float, float] | None = None,
    ) -> None:
        self.config, self.rng, self.out_dir = config, rng, out_dir
        self.reporter, self.device, self.log = reporter, device, log
        ppo = config.ppo_params
        self.recorder = TransitionRecorder(
            make_vec_env(config.env_id, ppo.n_envs, config.seed), device
        )
        self.act_low = torch.as_tensor(self.recorder.action_low, device=device)
        self.act_high = torch.as_tensor(self.recorder.action_high, device=device)
        self.venv = VecNormalize(
            self.recorder, norm_obs=True, norm_reward=False, gamma=ppo.gamma
        )
        self.scaler = RewardScaler(ppo.n_envs, ppo.gamma, enabled=ppo.norm_reward)
        self.model = make_ppo(self.venv, ppo, config.seed, device)
        ctx = MethodContext(
            params=config.params,
            label_fraction=config.label_fraction,
            gamma=ppo.gamma,
            policy_log_prob=self._policy_log_prob,
            rng=rng,
            log=log,
            return_range=return_range,
        )
        self.absorbing = config.absorbing
        self.by_end = config.absorbing_by_end
        if self.absorbing:
            demos = demos_with_absorbing(demos, self.by_end)
        self.method: AdversarialMethod = METHODS[config.algo](demos, ctx).to(device)
        self.iteration = 0
        self.last_return: float | None = None  # no training episode has ended yet
        self.eval_returns: list[float] = []
        self.wall_s = 0.0
        self._iter_metrics: dict[str, float] = {}

    # -- hooks the method and the wrapper call --------------------------------
    @torch.no_grad()
    def _policy_log_prob(self, obs: torch.Tensor, acts: torch.Tensor) -> torch.Tensor:
        if self.absorbing:  # the policy never sees the absorbing flag
            obs = obs[:, :-1]
        norm = self.venv.normalize_obs(obs.cpu().numpy())
        obs_t = torch.as_tensor(norm, dtype=torch.float32, device=self.model.device)
        dist = self.model.policy.get_distribution(obs_t)
        return dist.log_prob(acts.to(self.model.device)).to(obs.device)

    def on_rollout_end(self, last_values: torch.Tensor, dones: np.ndarray) -> None:
        """Learned rewards for the rollout, then the method's update (before PPO's)."""
        transitions, returns = self.recorder.pop_transitions()
        rews, batch = self._learned_rewards(transitions)
        if self.absorbing:
            self._iter_metrics.update(self._absorbing_d(batch))
            terminations = float(transitions["dones"].sum())
            self._iter_metrics["rollout/terminations"] = terminations
        relabel_rollout(
            self.model.rollout_buffer, rews, self.scaler, last_values, dones
        )
        if returns:
            self.last_return = float(np.mean(returns))
            self._iter_metrics["rollout/return_mean"] = self.last_return
        step_rews = batch.rews[: len(rews)]  # per step, no terminal value
        progress: float | None = self.last_return
        if self.config.params.progress_signal == "disc_reward":
            progress = float(step_rews.mean())
        self._iter_metrics.update(self.method.update(batch, progress))
        self._iter_metrics["rollout/learned_reward_mean"] = float(step_rews.mean())

    def _learned_rewards(
        self, transitions: dict[str, torch.Tensor]
    ) -> tuple[torch.Tensor, PolicyBatch]:
        """PPO's reward for each step, and the discriminator's batch (with one
        absorbing row per termination where ``self.absorbing``)."""
        if not self.absorbing:
            rews = self.method.reward(**transitions)
            return rews, PolicyBatch(**transitions, rews=rews)
        terminated = transitions["dones"]
        rows = transitions_with_absorbing(
            transitions["obs"],
            transitions["acts"],
            transitions["next_obs"],
            terminated,
            self.by_end,
        )
        rews = self.method.reward(**rows)
        gamma = self.config.ppo_params.gamma
        return terminal_rewards(rews, terminated, gamma), PolicyBatch(**rows, rews=rews)

    @torch.no_grad()
    def _absorbing_d(self, batch: PolicyBatch) -> dict[str, float]:
        """D on the absorbing state(s), before this iteration's update (as the
        rewards saw it): ``disc/absorbing``, DAC's one ``s_a`` or, by end, the
        mean over this rollout's ends (absent without one); by end also
        ``disc/absorbing_demo``, the mean over the demonstrations' ends."""
        demos = self.method.demos
        if not self.by_end:
            obs, acts = absorbing_rows(
                1, demos.obs.shape[1], demos.acts.shape[1], demos.obs
            )
            return {"disc/absorbing": self._mean_d(obs, acts)}
        out: dict[str, float] = {}
        ends = batch.obs[:, -1] > 0.5
        if ends.any():
            out["disc/absorbing"] = self._mean_d(batch.obs[ends], batch.acts[ends])
        if demos.n_absorbing:
            out["disc/absorbing_demo"] = self._mean_d(
                demos.obs[demos.n_steps :], demos.acts[demos.n_steps :]
            )
        return out

    def _mean_d(self, obs: torch.Tensor, acts: torch.Tensor) -> float:
        """The mean of D over absorbing rows (each its own next state)."""
        dones = torch.zeros(len(obs), device=obs.device)
        return float(
            torch.sigmoid(self.method.disc_logits(obs, acts, obs, dones)).mean()
        )

    # -- the loop ------------------------------------------------------------
    def prepare(self) -> dict[str, float]:
        return self.method.prepare()

    def train(self) -> bool:
        """Run the remaining iterations; returns True if stopped early."""
        self.evaluator = Evaluator(
            self.config.env_id,
            self.config.eval_episodes,
            self.config.seed,
            self.config.record_all_episodes,
        )
        try:
            return self._train()
        finally:
            self.evaluator.close()

    def _train(self) -> bool:
        cfg = self.config
        callback = _RolloutEnd(self)
        n_iter = cfg.n_iterations
        while self.iteration < n_iter:
            if self.reporter.should_stop():
                return True
            start = time.perf_counter()
            self._iter_metrics = {}
            self.model.learn(
                cfg.steps_per_iteration,
                callback=callback,
                reset_num_timesteps=False,
                progress_bar=False,
            )
            elapsed = time.perf_counter() - start
            self.wall_s += elapsed
            k = self.iteration
            metrics = dict(self._iter_metrics)
            metrics.update(self._gen_metrics())
            metrics.update(
                {
                    "time/iteration": float(k),
                    "time/timesteps": float(self.model.num_timesteps),
                    "time/wall_s": self.wall_s,
                    "perf/steps_per_s": cfg.steps_per_iteration / elapsed,
                }
            )
            self.iteration += 1
            last = self.iteration == n_iter
            if self.iteration % cfg.eval_every == 0 or last:
                metrics.update(self._evaluate(k))
            self.reporter.on_metrics(k, metrics)
            self.reporter.on_progress(int(self.model.num_timesteps), cfg.progress_total)
            if (
                cfg.checkpoint_every
                and self.iteration % cfg.checkpoint_every == 0
                and not last
            ):
                self.save_checkpoint()
        return False

    def _gen_metrics(self) -> dict[str, float]:
        logger: Logger = self.model.logger
        values = logger.name_to_value
        return {
            f"gen/{key}": float(values[f"train/{key}"])
            for key in GEN_KEYS
            if f"train/{key}" in values
        }

    def _evaluate(self, iteration: int) -> dict[str, float]:
        def policy(obs: np.ndarray) -> np.ndarray:
            return self.model.predict(obs, deterministic=True)[0]

        def sampled(obs: np.ndarray) -> np.ndarray:
            return self.model.predict(obs, deterministic=False)[0]

        def normalize(obs: np.ndarray) -> np.ndarray:
            return np.asarray(self.venv.normalize_obs(obs))

        result = self.evaluator(policy, normalize)
        metrics = result.metrics(self.config.env_id)
        if self.config.eval_stochastic:
            stochastic = self.evaluator(sampled, normalize)
            metrics.update(
                stochastic.metrics(self.config.env_id, "eval/return_stochastic")
            )
        self.eval_returns.append(float(np.mean(result.returns)))
        for episode, recording in enumerate(result.recordings):
            recording.update(self._recorded_scores(recording, demos=episode == 0))
            self.reporter.on_rollout(
                {
                    **recording,
                    "iteration": iteration,
                    "episode": episode,
                    "timesteps": int(self.model.num_timesteps),
                }
            )
        return metrics

    def _recorded_scores(
        self, recording: dict[str, Any], demos: bool
    ) -> dict[str, np.ndarray]:
        """Learned reward (and PCAIL's c, p) of every step of a recorded episode,
        and with ``demos`` PCAIL's c, p of the demonstrations at this iteration
        (``demo_*``; once per evaluation, with its first episode)."""
        obs = torch.as_tensor(recording["obs"], device=self.device)
        acts = torch.as_tensor(recording["acts"], device=self.device)
        acts = torch.clamp(acts, self.act_low, self.act_high)
        dones = torch.zeros(len(acts), device=self.device)
        dones[-1] = float(recording["terminated"])
        step = {"obs": obs[:-1], "acts": acts, "next_obs": obs[1:], "dones": dones}
        out = {"learned_rews": self._learned_rewards(step)[0]}
        steps_obs = with_flag(obs[:-1]) if self.absorbing else obs[:-1]
        out.update(self.method.step_scores(steps_obs, acts))
        if not demos:
            return {k: v.cpu().numpy().astype(np.float32) for k, v in out.items()}
        demos_t = self.method.demos
        rows = torch.as_tensor(demo_rows(demos_t.n_steps), device=self.device)
        scores = self.method.step_scores(demos_t.obs[rows], demos_t.acts[rows])
        out.update({f"demo_{k}": v for k, v in scores.items()})
        return {k: v.cpu().numpy().astype(np.float32) for k, v in out.items()}

    @property
    def score(self) -> float:
        return run_score(self.eval_returns)

    @property
    def num_timesteps(self) -> int:
        return int(self.model.num_timesteps)

    # -- checkpoints ---------------------------------------------------------
    def save_checkpoint(self) -> None:
        ckpt.save_checkpoint(
            self.out_dir,
            self.model,
            self.venv,
            {
                "iteration": self.iteration,
                "last_return": self.last_return,
                "eval_returns": self.eval_returns,
                "wall_s": self.wall_s,
                "method": self.method.checkpoint(),
                "reward_scaler": self.scaler.state(),
                "rng": ckpt.rng_state(self.rng),
            },
        )

    def restore(self, state: dict[str, Any]) -> None:
        folder = ckpt.checkpoint_dir(self.out_dir)
        self.venv = VecNormalize.load(str(folder / "vecnormalize.pkl"), self.recorder)
        self.model = PPO.load(folder / "ppo.zip", env=self.venv, device=self.device)
        self.model.set_logger(Logger(folder=None, output_formats=[]))
        self.method.restore(state["method"])
        self.scaler.load_state(state["reward_scaler"])
        self.iteration = state["iteration"]
        self.last_return = state["last_return"]
        self.eval_returns = list(state["eval_returns"])
        self.wall_s = state["wall_s"]
        ckpt.restore_rng(self.rng, state["rng"])

    def save_final(self) -> None:
        self.model.save(self.out_dir / "policy.zip")
        self.venv.save(str(self.out_dir / "vecnormalize.pkl"))
        torch.save(self.method.state_dict(), self.out_dir / "discriminator.pt")
