"""Train a linear expert with Augmented Random Search (Mania et al., 2018).

Usage::

    python -m pcail.experts.ars Swimmer-v5 --timesteps 400000 --seed 0 \
        --out runs/experts/Swimmer-v5

PPO plateaus near 240 on Swimmer (its gradient signal is dominated by the
discount), while a linear policy found by random search reaches over 300 in
about a hundred episodes (ARS paper, Table 1). ARS V1-t keeps a matrix ``M``
and per iteration draws ``N`` directions ``delta_k ~ N(0, I)``, rolls out the
two policies ``a = (M +- nu delta_k) s``, keeps the ``b`` directions with the
largest ``max(r+, r-)`` and steps

    M <- M + alpha / (b sigma_R) * sum_k (r+_k - r-_k) delta_k,

``sigma_R`` the std of the ``2b`` kept returns. Checkpoints, their
evaluation and ``summary.json`` follow :mod:`pcail.experts.train`, so
:mod:`pcail.experts.publish` publishes the run unchanged; the export is a
one-layer :class:`~pcail.experts.policy.ExpertPolicy` (identity
normalisation).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import shlex
import sys
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from tqdm import tqdm

from pcail.envs.factory import make_env
from pcail.experts.policy import ExpertPolicy
from pcail.experts.rollout import save_checkpoint


@dataclasses.dataclass(frozen=True)
class ARSConfig:
    """ARS V1-t settings (the paper's Swimmer values by default)."""

    step_size: float = 0.02
    """``alpha``, the step size."""
    noise: float = 0.01
    """``nu``, the exploration noise of a direction."""
    n_directions: int = 1
    """``N``, directions drawn per iteration."""
    top_directions: int = 1
    """``b``, directions kept per iteration."""
    algorithm: str = "ARS"
    """Recorded in ``summary.json``."""


def linear_policy(matrix: np.ndarray, space: gym.spaces.Box) -> ExpertPolicy:
    """``a = clip(M s)`` as a one-layer export with identity normalisation."""
    obs_dim = matrix.shape[1]
    return ExpertPolicy(
        layers=[(matrix.astype(np.float32), np.zeros(matrix.shape[0], np.float32))],
        activation="tanh",
        obs_mean=np.zeros(obs_dim),
        obs_var=np.ones(obs_dim),
        clip_obs=np.inf,
        epsilon=0.0,
        act_low=space.low,
        act_high=space.high,
    )


def _episode(env: gym.Env, matrix: np.ndarray, seed: int) -> tuple[float, int]:
    space = env.action_space
    assert isinstance(space, gym.spaces.Box)
    obs, _ = env.reset(seed=seed)
    total, steps, done = 0.0, 0, False
    while not done:
        act = np.clip(matrix @ obs, space.low, space.high)
        obs, rew, terminated, truncated, _ = env.step(act)
        total, steps = total + float(rew), steps + 1
        done = terminated or truncated
    return total, steps


def train(
    env_id: str,
    *,
    timesteps: int,
    seed: int,
    out_dir: Path,
    checkpoint_every: int,
    n_eval: int = 5,
    stop_return: float | None = None,
    config: ARSConfig | None = None,
    command: str = "",
) -> dict[str, Any]:
    """Search, checkpoint and summarise one linear expert; returns ``summary.json``."""
    config = config or ARSConfig()
    rng = np.random.default_rng(seed)
    env = make_env(env_id)
    space = env.action_space
    assert isinstance(space, gym.spaces.Box) and env.observation_space.shape
    matrix = np.zeros((space.shape[0], env.observation_space.shape[0]))
    records: list[dict[str, Any]] = []
    steps, next_checkpoint, episode_seed = 0, checkpoint_every, seed * 1_000_000
    start = time.perf_counter()

    def checkpoint() -> dict[str, Any]:
        record = save_checkpoint(
            env_id, linear_policy(matrix, space), out_dir, steps, n_eval
        )
        records.append(record)
        tqdm.write(f"[{env_id}] {record['name']}: return {record['eval_mean']:.1f}")
        return record

    with tqdm(total=timesteps, desc=env_id, unit="step") as bar:
        while steps < timesteps:
            deltas = rng.standard_normal((config.n_directions, *matrix.shape))
            returns = np.empty((config.n_directions, 2))
            for k, delta in enumerate(deltas):
                for j, sign in enumerate((1.0, -1.0)):
                    perturbed = matrix + sign * config.noise * delta
                    returns[k, j], n = _episode(env, perturbed, episode_seed)
                    steps += n
                    bar.update(n)
                episode_seed += 1  # one start state per antithetic pair
            keep = np.argsort(returns.max(axis=1))[::-1][: config.top_directions]
            sigma = returns[keep].std() or 1.0
            diff = returns[keep, 0] - returns[keep, 1]
            matrix = matrix + config.step_size / (len(keep) * sigma) * np.tensordot(
                diff, deltas[keep], axes=1
            )
            if steps >= next_checkpoint:
                next_checkpoint += checkpoint_every
                record = checkpoint()
                if stop_return is not None and record["eval_mean"] >= stop_return:
                    break
    if not records or records[-1]["step"] != steps:
        checkpoint()
    env.close()
    summary = {
        "env_id": env_id,
        "algorithm": config.algorithm,
        "config": dataclasses.asdict(config),
        "timesteps": steps,
        "seed": seed,
        "command": command,
        "wall_time_s": round(time.perf_counter() - start, 1),
        "checkpoints": records,
        "interrupted_at": None,
    }
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("env_id")
    parser.add_argument("--timesteps", type=int, required=True)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--checkpoint-every", type=int, default=20_000)
    parser.add_argument("--n-eval", type=int, default=5)
    parser.add_argument("--stop-return", type=float, default=None)
    args = parser.parse_args(argv)
    command = shlex.join(
        ["python", "-m", "pcail.experts.ars", *(sys.argv[1:] if argv is None else argv)]
    )
    summary = train(
        args.env_id,
        timesteps=args.timesteps,
        seed=args.seed,
        out_dir=args.out,
        checkpoint_every=args.checkpoint_every,
        n_eval=args.n_eval,
        stop_return=args.stop_return,
        command=command,
    )
    print(json.dumps({k: summary[k] for k in ("env_id", "timesteps", "wall_time_s")}))


if __name__ == "__main__":
    main()
