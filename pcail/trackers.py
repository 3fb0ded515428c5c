"""Send a run's metrics to the trackers researchers already use.

Each tracker is a :class:`~pcail.reporting.Reporter` (``--log
tensorboard,mlflow,wandb``; the worker's ``PCAIL_TRACKERS``): every metric
the run logs goes to it at the run's iteration as the step, the config at
the start, the final score at the end (``result/score``).

- ``tensorboard``: event files in ``<run>/tensorboard`` (torch's
  ``SummaryWriter``; the config as a text summary).
- ``mlflow``: a run in the experiment ``pcail`` at ``MLFLOW_TRACKING_URI``,
  by default the local store ``sqlite:///<cwd>/mlflow.db`` (MLflow's file
  store is in maintenance mode); the config as flattened parameters.
- ``wandb``: a run of the project ``pcail`` (``WANDB_PROJECT``), offline
  (files under ``<run>/wandb``, for ``wandb sync``) unless ``WANDB_API_KEY``
  or ``WANDB_MODE`` says otherwise.

Each needs its optional extra (``pip install 'pcail[tensorboard]'``,
``[mlflow]``, ``[wandb]``); a missing one is a
:class:`~pcail.config.ConfigError` on ``log`` naming the extra.
"""

from __future__ import annotations

import importlib
import json
import math
import os
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

from pcail.config import ConfigError, TrainConfig
from pcail.reporting import NullReporter

TRACKERS: dict[str, tuple[str, str]] = {
    "tensorboard": ("tensorboard", "tensorboard"),
    "mlflow": ("mlflow", "mlflow"),
    "wandb": ("wandb", "wandb"),
}
"""Tracker name -> (module it imports, the pcail extra that installs it)."""


def parse_trackers(spec: str | Iterable[str] | None) -> tuple[str, ...]:
    """``"tensorboard,wandb"`` (or a list) as names, checked.

    Raises:
        ConfigError: On ``log`` for an unknown name.
    """
    if not spec:
        return ()
    names = spec.split(",") if isinstance(spec, str) else list(spec)
    out = tuple(dict.fromkeys(n.strip().lower() for n in names if n.strip()))
    for name in out:
        if name not in TRACKERS:
            raise ConfigError(
                "log", f"unknown tracker {name!r}; choose from {', '.join(TRACKERS)}"
            )
    return out


def _require(name: str) -> Any:
    module, extra = TRACKERS[name]
    try:
        return importlib.import_module(module)
    except ImportError:
        raise ConfigError(
            "log",
            f"{name} needs the {extra!r} extra: pip install 'pcail[{extra}]'",
        ) from None


def flat_config(config: TrainConfig) -> dict[str, Any]:
    """The config as one level of ``ppo.n_steps``-style keys."""
    out: dict[str, Any] = {}

    def walk(prefix: str, value: Any) -> None:
        if isinstance(value, Mapping):
            for key, inner in value.items():
                walk(f"{prefix}{key}.", inner)
        else:
            out[prefix.rstrip(".")] = (
                ",".join(value) if isinstance(value, list | tuple) else value
            )

    walk("", config.to_dict())
    return out


class Tracker(NullReporter):
    """A reporter that also hears the run's end: :meth:`close` with its score."""

    def close(self, score: float | None) -> None:
        """Record the final score (None: the run failed) and release files."""


class TensorBoardTracker(Tracker):
    """Scalars to TensorBoard event files (``<run>/tensorboard``)."""

    def __init__(self, config: TrainConfig, run_dir: Path) -> None:
        _require("tensorboard")
        from torch.utils.tensorboard import SummaryWriter

        self.writer = SummaryWriter(log_dir=str(run_dir / "tensorboard"))
        self.writer.add_text("config", f"```\n{config.to_json()}\n```")

    def on_metrics(self, step: int, metrics: Mapping[str, float]) -> None:
        for key, value in metrics.items():
            self.writer.add_scalar(key, float(value), global_step=step)

    def close(self, score: float | None) -> None:
        if score is not None:
            self.writer.add_scalar("result/score", score, global_step=0)
        self.writer.close()


class MLflowTracker(Tracker):
    """Metrics, parameters and the score to an MLflow run (see module docstring)."""

    def __init__(self, config: TrainConfig, run_dir: Path) -> None:
        mlflow = _require("mlflow")
        self.mlflow = mlflow
        uri = os.environ.get("MLFLOW_TRACKING_URI") or (
            f"sqlite:///{Path.cwd() / 'mlflow.db'}"
        )
        mlflow.set_tracking_uri(uri)
        mlflow.set_experiment(os.environ.get("MLFLOW_EXPERIMENT_NAME", "pcail"))
        self.run = mlflow.start_run(run_name=run_dir.name)
        mlflow.log_params({k: str(v)[:500] for k, v in flat_config(config).items()})
        mlflow.set_tag("pcail.run_dir", str(run_dir.resolve()))

    def on_metrics(self, step: int, metrics: Mapping[str, float]) -> None:
        finite = {k: float(v) for k, v in metrics.items() if math.isfinite(float(v))}
        if finite:
            self.mlflow.log_metrics(finite, step=step)

    def close(self, score: float | None) -> None:
        if score is not None and math.isfinite(score):
            self.mlflow.log_metric("result/score", score)
        self.mlflow.end_run("FINISHED" if score is not None else "FAILED")


class WandbTracker(Tracker):
    """History, config and the score to a W&B run (offline without a key)."""

    def __init__(self, config: TrainConfig, run_dir: Path) -> None:
        wandb = _require("wandb")
        mode = os.environ.get("WANDB_MODE") or (
            "online" if os.environ.get("WANDB_API_KEY") else "offline"
        )
        self.run = wandb.init(
            project=os.environ.get("WANDB_PROJECT", "pcail"),
            name=run_dir.name,
            dir=str(run_dir),
            mode=mode,
            config=json.loads(config.to_json()),
            reinit="create_new",
        )

    def on_metrics(self, step: int, metrics: Mapping[str, float]) -> None:
        self.run.log({k: float(v) for k, v in metrics.items()}, step=step)

    def close(self, score: float | None) -> None:
        if score is not None:
            self.run.summary["result/score"] = score
        self.run.finish(exit_code=0 if score is not None else 1)


_CLASSES: dict[str, Callable[[TrainConfig, Path], Tracker]] = {
    "tensorboard": TensorBoardTracker,
    "mlflow": MLflowTracker,
    "wandb": WandbTracker,
}


def open_trackers(
    spec: str | Iterable[str] | None, config: TrainConfig, run_dir: Path
) -> list[Tracker]:
    """One open :class:`Tracker` per name in ``spec``.

    Every tracker's package is checked before any is opened, so a missing
    extra fails before the run writes anything.

    Raises:
        ConfigError: On ``log`` for an unknown tracker or a missing extra.
    """
    names = parse_trackers(spec)
    for name in names:
        _require(name)
    run_dir.mkdir(parents=True, exist_ok=True)
    return [_CLASSES[name](config, run_dir) for name in names]
