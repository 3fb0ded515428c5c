"""The one training entry point: :func:`run`.

``run(config, out_dir=..., reporter=...)`` loads and checks the dataset,
derives the labeled subset, builds the method and its trainer, trains, and
writes to ``out_dir``: ``config.json``, ``metrics.jsonl`` (one line per
iteration, keys of docs/algorithms.md), ``rollouts/`` (recorded evaluation
episodes), ``checkpoints/latest`` (for ``resume=True``), the final policy,
``result.json`` with the score (mean of the last 5 evaluations), and
``versions.json`` (the code that made the run, also in ``result.json``).
"""

from __future__ import annotations

import dataclasses
import json
import logging
import shutil
from pathlib import Path

import numpy as np

from pcail.config import GENERIC_PPO, TrainConfig
from pcail.methods import method_spec
from pcail.provenance import describe, write_versions
from pcail.reporting import LogReporter, MultiReporter, Reporter, RunDirReporter
from pcail.run_inputs import inputs_hash, step_labels

log = logging.getLogger("pcail.training")


@dataclasses.dataclass(frozen=True)
class RunResult:
    """What a finished (or stopped) run produced."""

    config: TrainConfig
    out_dir: Path
    score: float
    iterations: int
    timesteps: int
    stopped: bool
    wall_s: float
    inputs_hash: str
    versions: dict[str, object] = dataclasses.field(default_factory=dict)
    """The code that made it (:func:`pcail.provenance.versions`)."""

    def to_dict(self) -> dict[str, object]:
        return {
            "score": self.score,
            "iterations": self.iterations,
            "timesteps": self.timesteps,
            "stopped": self.stopped,
            "wall_s": self.wall_s,
            "algo": self.config.algo,
            "env_id": self.config.env_id,
            "seed": self.config.seed,
            "inputs_hash": self.inputs_hash,
            "method_version": method_spec(self.config.algo).version,
            "versions": self.versions,
        }


def _file_logger(out_dir: Path) -> logging.Logger:
    logger = logging.getLogger(f"pcail.run.{out_dir}")
    logger.setLevel(logging.INFO)
    if not logger.handlers:
        handler = logging.FileHandler(out_dir / "run.log")
        handler.setFormatter(logging.Formatter("%(asctime)s %(message)s"))
        logger.addHandler(handler)
    return logger


def run(
    config: TrainConfig,
    *,
    out_dir: str | Path,
    reporter: Reporter | None = None,
    resume: bool = False,
) -> RunResult:
    """Train ``config`` into ``out_dir``; ``resume`` continues from its checkpoint."""
    from pcail.data.env_fit import validate_for_env
    from pcail.data.loading import load_dataset
    from pcail.reward_model import save_reward
    from pcail.tasks import describe_task
    from pcail.trainer import checkpoint as ckpt
    from pcail.trainer.adversarial import AdversarialTrainer
    from pcail.trainer.interface import Trainer
    from pcail.trainer.setup import (
        demo_tensors,
        resolve_device,
        return_range,
        seed_everything,
        spaces_of,
    )

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    state = ckpt.load_state(out_dir) if resume else None
    if state is None:
        for stale in ("metrics.jsonl", "rollouts", "checkpoints", "result.json"):
            target = out_dir / stale
            shutil.rmtree(
                target, ignore_errors=True
            ) if target.is_dir() else target.unlink(missing_ok=True)
    run_log = _file_logger(out_dir)
    if resume and state is None:
        run_log.info("no checkpoint in %s to resume from; starting over", out_dir)
    device = resolve_device(config.device)
    rng = seed_everything(config.seed)
    versions = write_versions(out_dir)
    run_log.info("code: %s", describe(versions))
    task = describe_task(config.env_id)
    (out_dir / "task.json").write_text(json.dumps(task.to_dict(), indent=2))
    dataset = load_dataset(config.dataset, env_id=config.env_id)
    obs_space, act_space = spaces_of(config.env_id)
    validate_for_env(dataset, obs_space, act_space)
    labels = step_labels(config, dataset)
    (out_dir / "config.json").write_text(config.to_json())
    if task.ppo_defaults == "generic" and config.ppo == GENERIC_PPO:
        run_log.info("%s has no tuned PPO defaults; generic ones", config.env_id)
    run_log.info(
        "dataset %s: %d transitions, %d trajectories, %.1f %% labeled",
        config.dataset,
        len(dataset),
        dataset.n_trajectories,
        100 * float(np.mean(~np.isnan(labels))),
    )
    demos = demo_tensors(dataset, labels, act_space, device)
    files = RunDirReporter(out_dir)
    sink: Reporter = MultiReporter(
        [files, LogReporter(run_log.info), *([] if reporter is None else [reporter])]
    )
    spec = method_spec(config.algo)
    trainer: Trainer
    if spec.trainer == "bc":
        bc_trainer = spec.load()
        trainer = bc_trainer(
            config, demos, rng, out_dir, sink, device, log=run_log.info
        )
    else:
        trainer = AdversarialTrainer(
            config,
            demos,
            rng,
            out_dir,
            sink,
            device,
            log=run_log.info,
            return_range=return_range(dataset, config.env_id),
        )
    prep = trainer.prepare()
    run_log.info("prepared: %s", json.dumps(prep))
    if state is not None:
        trainer.restore(state)
        files.truncate_after(trainer.iteration - 1)
        run_log.info("resumed at iteration %d", trainer.iteration)
    stopped = trainer.train()
    trainer.save_checkpoint()
    trainer.save_final()
    if isinstance(trainer, AdversarialTrainer):
        try:
            save_reward(
                trainer.method,
                out_dir,
                dataset.obs_dim,
                dataset.act_dim,
                trainer.absorbing,
                trainer.by_end,
            )
        except Exception as exc:  # torch.export refusing a graph ends no run
            run_log.info(
                "learned reward not exported (%s: %s)", type(exc).__name__, exc
            )
    result = RunResult(
        config=config,
        out_dir=out_dir,
        score=trainer.score,
        iterations=trainer.iteration,
        timesteps=trainer.num_timesteps,
        stopped=stopped,
        wall_s=trainer.wall_s,
        inputs_hash=inputs_hash(dataset.content_hash(), labels),
        versions=versions,
    )
    (out_dir / "result.json").write_text(json.dumps(result.to_dict(), indent=2))
    run_log.info(
        "%s: score %.3f after %d iterations",
        "stopped" if stopped else "finished",
        result.score,
        result.iterations,
    )
    return result
