"""Evaluation protocol shared by every method (docs/algorithms.md).

``eval_episodes`` episodes on separate env instances, episode ``i`` seeded
``seed + 100_000 + i`` (the same episodes at every evaluation, different from
training), observations normalised with the training statistics (frozen).
The episodes run side by side: one batched policy call per step for every
episode still running, so an evaluation costs about one episode's worth of
policy calls. Every episode (or only the first, ``record_all=False``) is
recorded for replay: per-step simulator state, observations (one more than
actions: the last is the final state), actions, true rewards, and the reset
info (the USV layout).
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
"""Batched policy: observations (B, obs_dim) to actions (B, act_dim)."""


@dataclasses.dataclass
class EvalResult:
    returns: list[float]
    lengths: list[int]
    final_infos: list[dict[str, Any]]
    recordings: list[dict[str, Any]]
    """The recorded episodes, the first one first."""

    @property
    def recording(self) -> dict[str, Any]:
        """The first episode's recording."""
        return self.recordings[0]

    def metrics(self, env_id: str, prefix: str = "eval/return") -> dict[str, float]:
        """``eval/return_mean|std``, ``eval/length_mean`` and the USV task metrics;
        with another ``prefix`` (stochastic episodes) only its mean and std."""
        out = {
            f"{prefix}_mean": float(np.mean(self.returns)),
            f"{prefix}_std": float(np.std(self.returns)),
        }
        if prefix != "eval/return":
            return out
        out["eval/length_mean"] = float(np.mean(self.lengths))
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


class Evaluator:
    """``episodes`` env instances of one task, kept open between evaluations."""

    def __init__(
        self, env_id: str, episodes: int, seed: int, record_all: bool = False
    ) -> None:
        self.env_id, self.seed = env_id, seed
        self.envs = [make_env(env_id, record=True) for _ in range(episodes)]
        self.recorded = len(self.envs) if record_all else 1

    def close(self) -> None:
        for env in self.envs:
            env.close()

    def __call__(
        self, policy: Policy, normalize_obs: Callable[[np.ndarray], np.ndarray]
    ) -> EvalResult:
        """Run every episode to its end, recording the first ``recorded`` ones."""
        n = len(self.envs)
        obs, reset_infos = [], []
        for i, env in enumerate(self.envs):
            o, info = env.reset(seed=self.seed + EVAL_SEED_OFFSET + i)
            obs.append(np.asarray(o, dtype=np.float32))
            reset_infos.append(info)
        returns, lengths = [0.0] * n, [0] * n
        finals: list[dict[str, Any]] = [{}] * n
        tapes = [_Tape(reset_infos[i]["state"], obs[i]) for i in range(self.recorded)]
        active = list(range(n))
        while active:
            actions = policy(normalize_obs(np.stack([obs[i] for i in active])))
            still = []
            for act, i in zip(actions, active, strict=True):
                o, rew, terminated, truncated, info = self.envs[i].step(act)
                obs[i] = np.asarray(o, dtype=np.float32)
                returns[i] += float(rew)
                lengths[i] += 1
                if i < self.recorded:
                    tapes[i].add(info["state"], act, float(rew), obs[i], terminated)
                if terminated or truncated:
                    finals[i] = info
                else:
                    still.append(i)
            active = still
        recordings = [
            {
                "env_id": self.env_id,
                "seed": self.seed + EVAL_SEED_OFFSET + i,
                "return": returns[i],
                "length": lengths[i],
                "states": _stack_states(tape.states),
                "obs": np.stack(tape.observed),
                "acts": np.asarray(tape.acts),
                "rews": np.asarray(tape.rews, dtype=np.float32),
                "terminated": tape.terminated,
                "reset_info": {k: v for k, v in reset_infos[i].items() if k != "state"},
            }
            for i, tape in enumerate(tapes)
        ]
        return EvalResult(returns, lengths, finals, recordings)


class _Tape:
    """One recorded episode as it happens."""

    def __init__(self, state: dict[str, np.ndarray], obs: np.ndarray) -> None:
        self.states, self.observed = [state], [obs]
        self.acts: list[np.ndarray] = []
        self.rews: list[float] = []
        self.terminated = False

    def add(
        self,
        state: dict[str, np.ndarray],
        act: np.ndarray,
        rew: float,
        obs: np.ndarray,
        terminated: bool,
    ) -> None:
        self.states.append(state)
        self.acts.append(np.asarray(act, dtype=np.float32))
        self.rews.append(rew)
        self.observed.append(obs)
        self.terminated = bool(terminated)


def evaluate(
    env_id: str,
    policy: Policy,
    normalize_obs: Callable[[np.ndarray], np.ndarray],
    episodes: int,
    seed: int,
    record_all: bool = False,
) -> EvalResult:
    """One evaluation of ``episodes`` episodes (see :class:`Evaluator`)."""
    evaluator = Evaluator(env_id, episodes, seed, record_all)
    try:
        return evaluator(policy, normalize_obs)
    finally:
        evaluator.close()
