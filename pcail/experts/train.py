"""Train one task's expert with SB3 PPO and export its checkpoints.

Usage::

    python -m pcail.experts.train Hopper-v5 --timesteps 1000000 --seed 0 \
        --out runs/experts/Hopper-v5

Every ``--checkpoint-every`` steps the current policy is exported
(``DIR/checkpoints/step_<n>.npz``, see :mod:`pcail.experts.policy`) and
evaluated on a few deterministic episodes; these checkpoints form the quality
progression of the imperfect datasets. Training stops early once a checkpoint
reaches ``--stop-return``. ``DIR`` also receives the full SB3 model, the
VecNormalize statistics and ``summary.json`` (settings, command, wall time,
checkpoint returns), which :mod:`pcail.experts.publish` turns into committed
weights. SIGTERM ends a run cleanly after its last checkpoint; its summary
then records the command that stops there.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import shlex
import signal
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize
from tqdm import tqdm

from pcail.envs.factory import make_env
from pcail.experts.hyperparams import CONFIGS, ExpertConfig
from pcail.experts.policy import ExpertPolicy
from pcail.experts.rollout import save_checkpoint

_TORCH_ACTIVATIONS = {"tanh": torch.nn.Tanh, "relu": torch.nn.ReLU}


def build_model(env_id: str, config: ExpertConfig, seed: int) -> PPO:
    """The PPO learner on a normalised vector of ``config.n_envs`` envs."""

    def factory(rank: int) -> Callable[[], gym.Env]:
        def thunk() -> gym.Env:
            env = Monitor(make_env(env_id))
            env.reset(seed=seed * 1_000 + rank)
            env.action_space.seed(seed * 1_000 + rank)
            return env

        return thunk

    venv = VecNormalize(
        DummyVecEnv([factory(i) for i in range(config.n_envs)]),
        norm_obs=True,
        norm_reward=config.norm_reward,
        gamma=config.ppo.get("gamma", 0.99),
    )
    arch = list(config.net_arch)
    return PPO(
        "MlpPolicy",
        venv,
        seed=seed,
        device="cpu",
        policy_kwargs={
            "net_arch": {"pi": arch, "vf": arch},
            "activation_fn": _TORCH_ACTIVATIONS[config.activation],
            "log_std_init": config.log_std_init,
            "ortho_init": config.activation == "tanh",
        },
        **config.ppo,
    )


def export_policy(model: BaseAlgorithm) -> ExpertPolicy:
    """The deterministic actor of a PPO ``model`` with its VecNormalize statistics."""
    policy = model.policy
    assert isinstance(policy, ActorCriticPolicy)
    assert isinstance(policy.action_net, torch.nn.Linear)
    linears = [
        m for m in policy.mlp_extractor.policy_net if isinstance(m, torch.nn.Linear)
    ]
    linears.append(policy.action_net)
    venv = model.get_env()
    assert isinstance(venv, VecNormalize)
    obs_rms = venv.obs_rms
    assert isinstance(obs_rms, RunningMeanStd)
    space = venv.action_space
    assert isinstance(space, gym.spaces.Box)
    return ExpertPolicy(
        layers=[
            (m.weight.detach().numpy().copy(), m.bias.detach().numpy().copy())
            for m in linears
        ],
        activation="relu"
        if isinstance(policy.activation_fn(), torch.nn.ReLU)
        else "tanh",
        obs_mean=obs_rms.mean.copy(),
        obs_var=obs_rms.var.copy(),
        clip_obs=venv.clip_obs,
        epsilon=venv.epsilon,
        act_low=space.low,
        act_high=space.high,
    )


class CheckpointCallback(BaseCallback):
    """Exports, evaluates and logs the policy at fixed step intervals.

    Args:
        env_id: task id, for the evaluation episodes.
        out_dir: run folder; exports go to ``out_dir/checkpoints``.
        every: steps between checkpoints.
        n_eval: evaluation episodes per checkpoint.
        stop_return: stop training once a checkpoint's mean return reaches it.
        total: planned steps, for the progress bar.
    """

    def __init__(
        self,
        env_id: str,
        out_dir: Path,
        every: int,
        n_eval: int,
        stop_return: float | None,
        total: int,
    ) -> None:
        super().__init__()
        self.env_id = env_id
        self.out_dir = out_dir
        self.every = every
        self.n_eval = n_eval
        self.stop_return = stop_return
        self.total = total
        self.records: list[dict[str, Any]] = []
        self._next = every
        self._bar: tqdm | None = None
        self.interrupted = False

    def request_stop(self, *_: Any) -> None:
        """Stop at the next step (a signal handler: SIGTERM ends a run cleanly)."""
        self.interrupted = True

    def _on_training_start(self) -> None:
        self._bar = tqdm(
            total=self.total, desc=self.env_id, mininterval=20, unit="step"
        )

    def _on_step(self) -> bool:
        assert self._bar is not None
        self._bar.update(self.training_env.num_envs)
        if self.interrupted:
            return False
        if self.num_timesteps < self._next:
            return True
        self._next += self.every
        record = self.checkpoint()
        return self.stop_return is None or record["eval_mean"] < self.stop_return

    def _on_training_end(self) -> None:
        if self._bar is not None:
            self._bar.close()

    def checkpoint(self) -> dict[str, Any]:
        """Export and evaluate the current policy; returns its record."""
        record = save_checkpoint(
            self.env_id,
            export_policy(self.model),
            self.out_dir,
            self.num_timesteps,
            self.n_eval,
        )
        self.records.append(record)
        tqdm.write(
            f"[{self.env_id}] {record['name']}: return {record['eval_mean']:.1f} "
            f"+- {record['eval_std']:.1f}"
        )
        return record


def train(
    env_id: str,
    *,
    timesteps: int,
    seed: int,
    out_dir: Path,
    checkpoint_every: int,
    n_eval: int = 5,
    stop_return: float | None = None,
    command: str = "",
) -> dict[str, Any]:
    """Train, checkpoint and summarise one expert; returns ``summary.json``."""
    torch.set_num_threads(1)
    config = CONFIGS[env_id]
    out_dir.mkdir(parents=True, exist_ok=True)
    model = build_model(env_id, config, seed)
    callback = CheckpointCallback(
        env_id, out_dir, checkpoint_every, n_eval, stop_return, timesteps
    )
    signal.signal(signal.SIGTERM, callback.request_stop)
    start = time.perf_counter()
    model.learn(total_timesteps=timesteps, callback=callback)
    last = callback.records[-1]["step"] if callback.records else None
    if not callback.interrupted and last != model.num_timesteps:
        callback.checkpoint()
    wall = time.perf_counter() - start
    model.save(out_dir / "model.zip")
    venv = model.get_env()
    assert isinstance(venv, VecNormalize)
    venv.save(str(out_dir / "vecnormalize.pkl"))
    summary = {
        "env_id": env_id,
        "algorithm": config.algorithm,
        "config": dataclasses.asdict(config),
        "timesteps": int(model.num_timesteps),
        "seed": seed,
        "command": command,
        "wall_time_s": round(wall, 1),
        "checkpoints": callback.records,
        "interrupted_at": model.num_timesteps if callback.interrupted else None,
    }
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


def _command(args: argparse.Namespace, timesteps: int) -> str:
    return shlex.join(
        ["python", "-m", "pcail.experts.train", args.env_id]
        + [f"--timesteps={timesteps}", f"--seed={args.seed}"]
        + [f"--out={args.out}", f"--checkpoint-every={args.checkpoint_every}"]
        + [f"--n-eval={args.n_eval}"]
        + ([f"--stop-return={args.stop_return}"] if args.stop_return else [])
    )


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("env_id", choices=sorted(CONFIGS))
    parser.add_argument("--timesteps", type=int, required=True)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--checkpoint-every", type=int, default=50_000)
    parser.add_argument("--n-eval", type=int, default=5)
    parser.add_argument("--stop-return", type=float, default=None)
    args = parser.parse_args(argv)
    summary = train(
        args.env_id,
        timesteps=args.timesteps,
        seed=args.seed,
        out_dir=args.out,
        checkpoint_every=args.checkpoint_every,
        n_eval=args.n_eval,
        stop_return=args.stop_return,
        command=_command(args, args.timesteps),
    )
    if summary["interrupted_at"] is not None and summary["checkpoints"]:
        # Constant schedules: a run told to stop at its last checkpoint
        # reproduces every checkpoint of the interrupted one.
        summary["command"] = _command(args, summary["checkpoints"][-1]["step"])
        (args.out / "summary.json").write_text(json.dumps(summary, indent=2))
    print(json.dumps({k: summary[k] for k in ("env_id", "timesteps", "wall_time_s")}))


if __name__ == "__main__":
    main()
