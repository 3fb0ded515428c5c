"""Evaluation protocol shared by every method (ALGORITHMS.md).

``eval_episodes`` deterministic episodes on a separate env instance, seeded
``seed + 100_000 + i`` for episode ``i`` (the same episodes at every
evaluation, different from training), observations normalised with the
training statistics (frozen). The first episode is recorded for replay:
per-step simulator state, observations (one more than actions: the last is
the final state), actions, true rewards, and the reset info (the USV layout).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np

from pcail.envs import USV_ENV_ID
from pcail.envs.factory import make_env

EVAL_SEED_OFFSET = 100_000

Policy = Callable[[np.ndarray], np.ndarray]


@dataclasses.dataclass
class EvalResult:
    returns: list[float]
    lengths: list[int]
    final_infos: list[dict[str, Any]]
    recording: dict[str, Any]

    def metrics(self, env_id: str) -> dict[str, float]:
        out = {
            "eval/return_mean": float(np.mean(self.returns)),
            "eval/return_std": float(np.std(self.returns)),
            "eval/length_mean": float(np.mean(self.lengths)),
        }
        if env_id == USV_ENV_ID:
            from pcail.envs.usv import usv_metrics

            task = usv_metrics(self.final_infos)
            # path efficiency is undefined (NaN) when no episode succeeded
            out.update(
                {f"eval/{k}": float(v) for k, v in task.items() if np.isfinite(v)}
            )
        return out


def run_score(eval_returns: list[float]) -> float:
    """A run's score: the mean of its last 5 evaluations' mean return (NaN if none)."""
    return float(np.mean(eval_returns[-5:])) if eval_returns else float("nan")


def _stack_states(states: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    if not states or not states[0]:
        return {}
    return {key: np.stack([s[key] for s in states]) for key in states[0]}


def evaluate(
    env_id: str,
    policy: Policy,
    normalize_obs: Callable[[np.ndarray], np.ndarray],
    episodes: int,
    seed: int,
) -> EvalResult:
    """Run ``episodes`` deterministic episodes; record the first one."""
    env = make_env(env_id, record=True)
    returns, lengths, finals = [], [], []
    recording: dict[str, Any] = {}
    try:
        for i in range(episodes):
            obs, info = env.reset(seed=seed + EVAL_SEED_OFFSET + i)
            reset_info = info
            states, acts, rews = [info["state"]], [], []
            observed = [np.asarray(obs, dtype=np.float32)]
            total, steps, done = 0.0, 0, False
            while not done:
                act = policy(normalize_obs(np.asarray(obs, dtype=np.float32)[None]))[0]
                obs, rew, terminated, truncated, info = env.step(act)
                total += float(rew)
                steps += 1
                done = terminated or truncated
                if i == 0:
                    states.append(info["state"])
                    acts.append(np.asarray(act, dtype=np.float32))
                    rews.append(float(rew))
                    observed.append(np.asarray(obs, dtype=np.float32))
            returns.append(total)
            lengths.append(steps)
            finals.append(info)
            if i == 0:
                recording = {
                    "env_id": env_id,
                    "seed": seed + EVAL_SEED_OFFSET,
                    "return": total,
                    "length": steps,
                    "states": _stack_states(states),
                    "obs": np.stack(observed),
                    "acts": np.asarray(acts),
                    "rews": np.asarray(rews, dtype=np.float32),
                    "terminated": bool(terminated),
                    "reset_info": {k: v for k, v in reset_info.items() if k != "state"},
                }
    finally:
        env.close()
    return EvalResult(returns, lengths, finals, recording)
