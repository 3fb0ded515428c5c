"""Imperfect MuJoCo demonstrations from the project's committed experts.

Two kinds of set, both with per-step ground-truth confidence, true rewards,
next observations, termination flags, ``qpos``/``qvel`` for replay,
``traj_meta`` per trajectory and provenance:

- *progression*: deterministic episodes of the committed checkpoints of one
  training run, early to final, in training order (the improving structure
  that PCAIL targets);
- *noise*: episodes of the expert with Gaussian action noise of several stds
  (the setting of UID's ``normal{0.00,0.25,0.40,0.60}`` files).

The confidence of every step of a trajectory is the normalised return of the
policy that produced it, ``(R - R_random) / (R_expert - R_random)`` clipped
to [0, 1], with the returns measured at publication (``experts.json``, 10
episodes each; a noise level not measured there uses the mean return of its
generated episodes).

:data:`GENERATORS` names one generator per task and kind, for
``pcail data generate``; each is called as ``GENERATORS[name](n_per_level=...,
seed=...)`` and returns a :class:`~pcail.data.dataset.Dataset`:

- ``hopper-progression``, ``walker2d-progression``, ``halfcheetah-progression``,
  ``swimmer-progression``, ``ant-progression``: :func:`generate_progression_dataset`
  on Hopper-v5, Walker2d-v5, HalfCheetah-v5, Swimmer-v5, Ant-v5 (27-wide);
- ``hopper-noise``, ``walker2d-noise``, ``halfcheetah-noise``, ``swimmer-noise``,
  ``ant-noise``: :func:`generate_noise_dataset` on the same tasks.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np

from pcail.data.dataset import Dataset
from pcail.envs.factory import make_env
from pcail.experts.policy import ExpertPolicy, load_records, weights_dir
from pcail.experts.rollout import Episode, Policy, run_episode

SOURCE = "pcail-experts"
DEFAULT_NOISE_STDS = (0.0, 0.25, 0.4, 0.6)
"""Action-noise stds of the noise sets (UID's D2 levels)."""
TASKS = {
    "hopper": "Hopper-v5",
    "walker2d": "Walker2d-v5",
    "halfcheetah": "HalfCheetah-v5",
    "swimmer": "Swimmer-v5",
    "ant": "Ant-v5",
}
"""Registry prefix of each task."""


def _record(env_id: str) -> dict[str, Any]:
    record = load_records().get(env_id)
    if record is None:
        raise FileNotFoundError(
            f"no committed expert for {env_id}: train and publish one with "
            "pcail.experts.train and pcail.experts.publish"
        )
    return record


def normalised_return(value: float, record: dict[str, Any]) -> float:
    """``value`` on the scale random policy = 0, expert = 1, clipped to [0, 1]."""
    low, high = record["random_return"], record["return_mean"]
    return float(np.clip((value - low) / (high - low), 0.0, 1.0))


def _weights_sha256(env_id: str, name: str) -> str:
    return hashlib.sha256(
        (weights_dir(env_id) / f"{name}.npz").read_bytes()
    ).hexdigest()


def _rollouts(
    env: gym.Env,
    policy: Policy,
    n: int,
    rng: np.random.Generator,
    noise_std: float = 0.0,
) -> list[tuple[int, Episode]]:
    seeds = rng.integers(2**31, size=n)
    return [
        (int(s), run_episode(env, policy, seed=int(s), rng=rng, noise_std=noise_std))
        for s in seeds
    ]


def _assemble(
    env_id: str,
    trajectories: list[tuple[Episode, float, dict[str, Any]]],
    provenance: dict[str, Any],
) -> Dataset:
    """One dataset from ``(episode, confidence, traj_meta)`` in order."""
    episodes = [t[0] for t in trajectories]
    lengths = [len(e) for e in episodes]

    def cat(name: str) -> np.ndarray:
        return np.concatenate([getattr(e, name) for e in episodes])

    dataset = Dataset(
        obs=cat("obs"),
        acts=cat("acts"),
        episode_starts=np.cumsum([0, *lengths[:-1]]),
        env_id=env_id,
        next_obs=cat("next_obs"),
        rews=cat("rews"),
        terminals=cat("terminals"),
        confidence=np.repeat(
            np.array([t[1] for t in trajectories], dtype=np.float32), lengths
        ),
        qpos=cat("qpos"),
        qvel=cat("qvel"),
        traj_meta=tuple(t[2] for t in trajectories),
    )
    full = {
        "source": SOURCE,
        "env_id": env_id,
        "env_versions": {"gymnasium": gym.__version__, "mujoco": mujoco.__version__},
        **provenance,
    }
    return dataset.replace(provenance={**full, "content_hash": dataset.content_hash()})


def generate_progression_dataset(
    env_id: str,
    n_per_level: int = 5,
    seed: int = 0,
    *,
    checkpoints: Sequence[str] | None = None,
) -> Dataset:
    """Episodes of a training run's checkpoints, early to final, in order.

    Args:
        env_id: a task with a committed expert, e.g. ``"Hopper-v5"``.
        n_per_level: episodes per checkpoint.
        seed: seeds the reset seeds of all episodes.
        checkpoints: checkpoint names in the order to use; default all
            committed ones (``experts.json``), the expert last.

    Returns:
        ``len(checkpoints) * n_per_level`` trajectories; ``traj_meta`` holds
        the checkpoint, its training step, level, episode, reset seed, return
        and the checkpoint's measured return.
    """
    record = _record(env_id)
    known = {c["name"]: c for c in record["checkpoints"]}
    names = list(checkpoints) if checkpoints is not None else list(known)
    rng = np.random.default_rng(seed)
    env = make_env(env_id, record=True)
    trajectories = []
    try:
        for level, name in enumerate(names):
            policy_return = known[name]["return_mean"]
            confidence = normalised_return(policy_return, record)
            policy = ExpertPolicy.load(env_id, name)
            for episode, (reset_seed, ep) in enumerate(
                _rollouts(env, policy, n_per_level, rng)
            ):
                meta = {
                    "source": "checkpoint",
                    "checkpoint": name,
                    "step": known[name]["step"],
                    "level": level,
                    "episode": episode,
                    "reset_seed": reset_seed,
                    "return": ep.ret,
                    "policy_return": policy_return,
                }
                trajectories.append((ep, confidence, meta))
    finally:
        env.close()
    provenance = {
        "generator": "pcail.data.generators.mujoco.generate_progression_dataset",
        "params": {"n_per_level": n_per_level, "seed": seed, "checkpoints": names},
        "expert_command": record["command"],
        "weights_sha256": {name: _weights_sha256(env_id, name) for name in names},
        "confidence": "normalised return of the producing checkpoint",
    }
    return _assemble(env_id, trajectories, provenance)


def generate_noise_dataset(
    env_id: str,
    n_per_level: int = 5,
    seed: int = 0,
    *,
    noise_stds: Sequence[float] = DEFAULT_NOISE_STDS,
) -> Dataset:
    """Episodes of the expert with Gaussian action noise, one level at a time.

    Args:
        env_id: a task with a committed expert, e.g. ``"Hopper-v5"``.
        n_per_level: episodes per noise std.
        seed: seeds the reset seeds and the noise.
        noise_stds: noise standard deviations, in the order of the data.

    Returns:
        ``len(noise_stds) * n_per_level`` trajectories; ``traj_meta`` holds
        the noise std, level, episode, reset seed, return and the level's
        return used for its confidence.
    """
    record = _record(env_id)
    measured = {float(k): v for k, v in record["noise_returns"].items()}
    measured[0.0] = record["return_mean"]
    rng = np.random.default_rng(seed)
    policy = ExpertPolicy.load(env_id)
    env = make_env(env_id, record=True)
    trajectories = []
    try:
        for level, std in enumerate(noise_stds):
            rollouts = _rollouts(env, policy, n_per_level, rng, noise_std=float(std))
            policy_return = measured.get(
                float(std), float(np.mean([ep.ret for _, ep in rollouts]))
            )
            confidence = normalised_return(policy_return, record)
            for episode, (reset_seed, ep) in enumerate(rollouts):
                meta = {
                    "source": "noise",
                    "noise_std": float(std),
                    "level": level,
                    "episode": episode,
                    "reset_seed": reset_seed,
                    "return": ep.ret,
                    "policy_return": policy_return,
                }
                trajectories.append((ep, confidence, meta))
    finally:
        env.close()
    provenance = {
        "generator": "pcail.data.generators.mujoco.generate_noise_dataset",
        "params": {
            "n_per_level": n_per_level,
            "seed": seed,
            "noise_stds": [float(s) for s in noise_stds],
        },
        "expert": record["expert"],
        "expert_command": record["command"],
        "weights_sha256": {record["expert"]: _weights_sha256(env_id, record["expert"])},
        "confidence": "normalised return of the expert at that noise level",
    }
    return _assemble(env_id, trajectories, provenance)


def _bind(generate: Callable[..., Dataset], env_id: str) -> Callable[..., Dataset]:
    def generator(n_per_level: int = 5, seed: int = 0, **kwargs: Any) -> Dataset:
        return generate(env_id, n_per_level=n_per_level, seed=seed, **kwargs)

    summary = (generate.__doc__ or "").strip().splitlines()[0]
    generator.__doc__ = f"{summary.rstrip('.')} ({env_id}; see {generate.__name__})."
    generator.__name__ = f"{generate.__name__}_{env_id.split('-')[0].lower()}"
    return generator


GENERATORS: dict[str, Callable[..., Dataset]] = {
    f"{prefix}-{kind}": _bind(generate, env_id)
    for prefix, env_id in TASKS.items()
    for kind, generate in (
        ("progression", generate_progression_dataset),
        ("noise", generate_noise_dataset),
    )
}
"""Generator per ``<task>-<kind>`` name (see the module docstring)."""
