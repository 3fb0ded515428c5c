"""The public Python API: train on your own task and data, reuse what a run learned.

``import pcail`` gives these names (docs/python-api.md)::

    result = pcail.train(config, demos=..., env=..., out_dir=..., log=...)
    result.policy(obs)            # deterministic actions for raw observations
    result.reward(obs, acts, next_obs, dones)   # the learned reward, numpy
    result.metrics, result.run_dir, result.score
    policy = pcail.load_policy(run_dir)
    reward = pcail.load_reward(run_dir)
    pcail.evaluate(run_dir, episodes=10)

A config is a :class:`~pcail.config.TrainConfig`, a mapping of its fields
(nested ``ppo`` and ``params`` as mappings) or a YAML/TOML/JSON file
(:mod:`pcail.config_files`). Demonstrations are a dataset file, a
:class:`~pcail.data.dataset.Dataset`, a mapping of the schema's arrays
(:mod:`pcail.data.schema`) or a sequence of trajectories; in-memory ones are
saved into the run folder as ``demos.npz``, so the run stays reproducible.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pcail.config import TrainConfig
from pcail.data.dataset import Dataset
from pcail.reporting import Reporter
from pcail.reward_model import LearnedReward, load_reward

IN_MEMORY = "<demos>"
"""The ``dataset`` of a config whose demonstrations come with :func:`train`."""

Demos = str | Path | Dataset | Mapping[str, Any] | Sequence[Any]
"""What :func:`train` takes as demonstrations (see the module docstring)."""


class Policy:
    """A run's trained policy on raw observations.

    Attributes:
        sb3_policy: The Stable-Baselines3 policy (``ActorCriticPolicy``), which
            reads normalised observations.
        normalize: Raw observations to the policy's inputs (the run's frozen
            observation statistics).
    """

    def __init__(self, sb3_policy: Any, normalize: Callable[[np.ndarray], Any]):
        self.sb3_policy = sb3_policy
        self.normalize = normalize

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Deterministic actions, (B, act_dim), for observations (B, obs_dim)."""
        obs = np.asarray(obs, dtype=np.float32)
        actions, _ = self.sb3_policy.predict(self.normalize(obs), deterministic=True)
        return np.asarray(actions)


@dataclasses.dataclass(frozen=True)
class TrainResult:
    """What :func:`train` returns."""

    config: TrainConfig
    """The resolved config (PPO and task defaults filled in)."""
    run_dir: Path
    """The run folder (config.json, metrics.jsonl, result.json, policy, reward)."""
    score: float
    """Mean return of the last 5 evaluations."""
    policy: Policy
    """The trained policy."""
    reward: LearnedReward | None
    """The learned reward (None for bc and bc-conf, which learn none)."""
    metrics: list[dict[str, Any]]
    """The lines of metrics.jsonl, one per iteration."""
    iterations: int
    """Iterations trained."""
    timesteps: int
    """Environment steps of the generator (0 for bc)."""
    wall_s: float
    """Training time in seconds."""


def make_config(source: TrainConfig | Mapping[str, Any] | str | Path) -> TrainConfig:
    """A config from a TrainConfig, a mapping of its fields, or a config file.

    A mapping or file without ``dataset`` is for demonstrations given to
    :func:`train` (``dataset`` is then :data:`IN_MEMORY` until the run saves
    them).

    Raises:
        ConfigError: Naming the field at fault.
    """
    from pcail.config_files import complete_ppo, read_config_file

    if isinstance(source, TrainConfig):
        return source
    if isinstance(source, str | Path):
        source = read_config_file(source)
    data = dict(source)
    data.setdefault("dataset", IN_MEMORY)
    return TrainConfig.from_dict(complete_ppo(data))


def _register_env(env: Callable[..., Any]) -> str:
    import gymnasium as gym

    name = getattr(env, "__name__", type(env).__name__)
    env_id = f"pcail-user/{name}-v0"
    if env_id not in gym.registry:
        gym.register(id=env_id, entry_point=env)
    return env_id


def _demos_dataset(
    demos: Dataset | Mapping[str, Any] | Sequence[Any], env_id: str
) -> Dataset:
    from pcail.data import schema

    if isinstance(demos, Dataset):
        return demos if demos.env_id == env_id else demos.replace(env_id=env_id)
    if isinstance(demos, Mapping):
        return schema.from_arrays(env_id=env_id, **schema.canonical(demos))
    return schema.from_trajectories(demos, env_id=env_id)


def train(
    config: TrainConfig | Mapping[str, Any] | str | Path,
    *,
    demos: Demos | None = None,
    env: str | Callable[..., Any] | None = None,
    out_dir: str | Path | None = None,
    log: Sequence[str] = (),
    reporter: Reporter | None = None,
    resume: bool = False,
) -> TrainResult:
    """Train one method; the run folder keeps everything it produced.

    Args:
        config: The run's config (see :func:`make_config`).
        demos: Demonstrations: a file path, a Dataset, a mapping of schema
            arrays or a sequence of trajectories; None: ``config.dataset``.
        env: A gymnasium id (or ``module:EnvId``) replacing ``config.env_id``,
            or a callable that returns a ``gym.Env`` (registered in this
            process as ``pcail-user/<name>-v0``; register it yourself, e.g.
            from your package, to evaluate the run in another process).
        out_dir: The run folder; default ``runs/<env>-<algo>-s<seed>``.
        log: Trackers to send metrics to: ``tensorboard``, ``mlflow``,
            ``wandb`` (:mod:`pcail.trackers`).
        reporter: Another :class:`~pcail.reporting.Reporter` to receive
            every metric, progress and recording.
        resume: Continue from the run folder's checkpoint.

    Raises:
        ConfigError, DatasetError: Naming the field at fault.
    """
    from pcail.reporting import MultiReporter, read_metrics
    from pcail.tasks import describe_task
    from pcail.trackers import open_trackers
    from pcail.training import run

    if env is not None:
        env_id = env if isinstance(env, str) else _register_env(env)
        if isinstance(config, TrainConfig):
            from pcail.tasks import ppo_defaults

            own_ppo = config.ppo != ppo_defaults(config.env_id)[0]
            config = {**config.to_dict(), **({} if own_ppo else {"ppo": None})}
        elif isinstance(config, str | Path):
            from pcail.config_files import read_config_file

            config = read_config_file(config)
        config = {**config, "env_id": env_id}
    cfg = make_config(config)
    describe_task(cfg.env_id)
    folder = Path(
        out_dir
        or f"runs/{cfg.env_id.replace('/', '_').replace(':', '_')}"
        f"-{cfg.algo}-s{cfg.seed}"
    )
    folder.mkdir(parents=True, exist_ok=True)
    if isinstance(demos, str | Path):
        cfg = dataclasses.replace(cfg, dataset=str(demos))
    elif demos is not None:
        path = _demos_dataset(demos, cfg.env_id).save(folder / "demos.npz")
        cfg = dataclasses.replace(cfg, dataset=str(path))
    elif cfg.dataset == IN_MEMORY:
        from pcail.config import ConfigError

        raise ConfigError("dataset", "give a dataset in the config or demos=...")
    trackers = open_trackers(log, cfg, folder)
    sinks = [*trackers, *([] if reporter is None else [reporter])]
    try:
        result = run(
            cfg,
            out_dir=folder,
            reporter=MultiReporter(sinks) if sinks else None,
            resume=resume,
        )
    except BaseException:
        for tracker in trackers:
            tracker.close(None)
        raise
    for tracker in trackers:
        tracker.close(result.score)
    return TrainResult(
        config=cfg,
        run_dir=folder,
        score=result.score,
        policy=load_policy(folder),
        reward=load_reward(folder) if (folder / "reward.pt2").exists() else None,
        metrics=read_metrics(folder / "metrics.jsonl"),
        iterations=result.iterations,
        timesteps=result.timesteps,
        wall_s=result.wall_s,
    )


def load_policy(run_dir: str | Path) -> Policy:
    """The trained policy of a finished run folder.

    Raises:
        FileNotFoundError: When the folder holds no saved policy.
    """
    import pickle

    run_dir = Path(run_dir)
    if (run_dir / "policy.zip").exists():
        from stable_baselines3 import PPO

        model = PPO.load(run_dir / "policy.zip", device="cpu")
        with (run_dir / "vecnormalize.pkl").open("rb") as fh:
            vecnorm = pickle.load(fh)
        vecnorm.training = False
        return Policy(model.policy, vecnorm.normalize_obs)
    if (run_dir / "policy.pt").exists():
        from stable_baselines3.common.policies import ActorCriticPolicy

        policy = ActorCriticPolicy.load(str(run_dir / "policy.pt"), device="cpu")
        stats = np.load(run_dir / "obs_norm.npz")
        mean, std = stats["mean"], stats["std"]
        return Policy(policy, lambda obs: (obs - mean) / std)
    raise FileNotFoundError(f"{run_dir}: no policy.zip or policy.pt; is it finished?")


def evaluate(
    run_dir: str | Path, *, episodes: int = 10, seed: int = 0
) -> dict[str, float]:
    """Evaluate a finished run's policy on its task under the shared protocol
    (deterministic actions, episode ``i`` seeded ``seed + 100000 + i``).

    Returns:
        ``eval/return_mean``, ``eval/return_std``, ``eval/length_mean`` (and
        the USV task's metrics).
    """
    from pcail.evaluate_run import evaluate_run

    return evaluate_run(Path(run_dir), episodes=episodes, seed=seed)


def random_return(env_id: str, *, episodes: int = 10, seed: int = 0) -> float:
    """Mean return of uniformly random actions on ``env_id`` (a score's floor),
    under the evaluation protocol's seeds."""
    from pcail.envs.factory import make_env
    from pcail.trainer.evaluation import EVAL_SEED_OFFSET

    env = make_env(env_id)
    env.action_space.seed(seed)
    returns = []
    try:
        for i in range(episodes):
            env.reset(seed=seed + EVAL_SEED_OFFSET + i)
            total, done = 0.0, False
            while not done:
                _, rew, terminated, truncated, _ = env.step(env.action_space.sample())
                total += float(rew)
                done = terminated or truncated
            returns.append(total)
    finally:
        env.close()
    return float(np.mean(returns))
