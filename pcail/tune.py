"""``pcail tune``: an Optuna search over any config fields.

A search file (YAML, TOML or JSON) holds the base config, the ranges and the
budget (docs/python-api.md, "Search")::

    base:                       # TrainConfig fields, or `config: run.yaml`
      algo: gail
      env_id: InvertedPendulum-v5
      dataset: demos.npz
      total_timesteps: 50000
    search:                     # dotted field -> range
      params.disc_lr: {low: 1.0e-5, high: 1.0e-3, log: true}
      params.disc_updates: {low: 2, high: 20, type: int}
      ppo.n_epochs: {choices: [5, 10]}
    trials: 20
    seed: 0                     # the sampler's seed

Each trial trains one run into ``<out>/trial_<k>`` with the sampled values
and maximises its score (the mean of its last 5 evaluation returns). TPE
samples the values; the median rule prunes: after each evaluation the trial
reports ``eval/return_mean`` at its iteration and stops cleanly when it lies
below the median of earlier trials at that iteration (after
``pruner_startup`` complete trials and ``pruner_warmup`` iterations). The
study lives in ``<out>/optuna.db`` (SQLite, or ``--storage``), so running
the same command again continues it until ``trials`` trials have finished.
``<out>/report.md`` and ``best.json`` give the best trials.

With a :class:`~pcail.remote.Client` (``pcail tune --remote URL``) each trial
is a run on the service's workers instead (:mod:`pcail.remote.trials`): its
evaluations are read back from the service's metrics for the pruner, a
pruned trial's run is cancelled, and ``jobs`` trials run at once. The study
stays local, so resuming works the same way.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pcail.config import ConfigError, TrainConfig
from pcail.config_files import complete_ppo, merge, read_config_file
from pcail.reporting import NullReporter

if TYPE_CHECKING:
    from pcail.remote.client import Client


@dataclasses.dataclass(frozen=True)
class Range:
    """One searched field: a float or int range, or a list of choices."""

    field: str
    low: float | None = None
    high: float | None = None
    log: bool = False
    integer: bool = False
    choices: tuple[Any, ...] = ()

    def suggest(self, trial: Any) -> Any:
        if self.choices:
            return trial.suggest_categorical(self.field, list(self.choices))
        assert self.low is not None and self.high is not None
        if self.integer:
            return trial.suggest_int(
                self.field, int(self.low), int(self.high), log=self.log
            )
        return trial.suggest_float(self.field, self.low, self.high, log=self.log)


@dataclasses.dataclass(frozen=True)
class Search:
    """A search file, checked."""

    base: dict[str, Any]
    ranges: tuple[Range, ...]
    trials: int = 20
    seed: int = 0
    pruner_startup: int = 2
    pruner_warmup: int = 0


def _range(field: str, spec: Any) -> Range:
    where = f"search.{field}"
    if not isinstance(spec, Mapping):
        raise ConfigError(where, "a range is {low, high[, log, type]} or {choices}")
    unknown = sorted(set(spec) - {"low", "high", "log", "type", "choices"})
    if unknown:
        raise ConfigError(f"{where}.{unknown[0]}", "unknown key")
    if "choices" in spec:
        choices = spec["choices"]
        if not isinstance(choices, list) or not choices:
            raise ConfigError(f"{where}.choices", "must be a non-empty list")
        return Range(field, choices=tuple(choices))
    try:
        low, high = float(spec["low"]), float(spec["high"])
    except (KeyError, TypeError, ValueError):
        raise ConfigError(where, "needs numbers low and high") from None
    if not low < high:
        raise ConfigError(where, f"low must be below high, got {low} and {high}")
    kind = spec.get("type", "float")
    if kind not in ("float", "int"):
        raise ConfigError(f"{where}.type", f"float or int, got {kind!r}")
    log = bool(spec.get("log", False))
    if log and low <= 0:
        raise ConfigError(where, "a log range needs low > 0")
    return Range(field, low, high, log=log, integer=kind == "int")


def with_field(data: Mapping[str, Any], field: str, value: Any) -> dict[str, Any]:
    """``data`` with the dotted ``field`` (``ppo.n_steps``) set to ``value``."""
    head, _, rest = field.partition(".")
    if not rest:
        return {**data, head: value}
    inner = data.get(head)
    return {
        **data,
        head: with_field(inner if isinstance(inner, Mapping) else {}, rest, value),
    }


def load_search(path: str | Path) -> Search:
    """Read and check a search file; every searched field is tried once
    against :class:`TrainConfig` so that a typo fails before any trial.

    Raises:
        ConfigError: Naming the key at fault.
    """
    path = Path(path)
    data = read_config_file(path)
    unknown = sorted(
        set(data) - {"base", "config", "search", "trials", "seed", "pruner"}
    )
    if unknown:
        raise ConfigError(unknown[0], f"unknown key of a search file ({path})")
    base: dict[str, Any] = {}
    if "config" in data:
        base = read_config_file(path.parent / str(data["config"]))
    base = merge(base, data.get("base") or {})
    search = data.get("search")
    if not isinstance(search, Mapping) or not search:
        raise ConfigError("search", "list at least one field to search")
    ranges = tuple(_range(str(k), v) for k, v in search.items())
    probe = base
    for r in ranges:
        low = int(r.low or 0) if r.integer else r.low
        probe = with_field(probe, r.field, r.choices[0] if r.choices else low)
    TrainConfig.from_dict(complete_ppo(probe))
    trials = data.get("trials", 20)
    if not isinstance(trials, int) or trials < 1:
        raise ConfigError("trials", f"must be an integer >= 1, got {trials!r}")
    pruner = data.get("pruner") or {}
    return Search(
        base=base,
        ranges=ranges,
        trials=trials,
        seed=int(data.get("seed", 0)),
        pruner_startup=int(pruner.get("startup", 2)),
        pruner_warmup=int(pruner.get("warmup", 0)),
    )


class _PruningReporter(NullReporter):
    """Reports each evaluation to the trial; asks the run to stop when pruned."""

    def __init__(self, trial: Any) -> None:
        self.trial = trial
        self.pruned = False

    def on_metrics(self, step: int, metrics: Mapping[str, float]) -> None:
        value = metrics.get("eval/return_mean")
        if value is None or not math.isfinite(float(value)):
            return
        self.trial.report(float(value), step)
        if self.trial.should_prune():
            self.pruned = True

    def should_stop(self) -> bool:
        return self.pruned


def _require_optuna() -> Any:
    try:
        import optuna
    except ImportError:
        raise ConfigError(
            "tune", "pcail tune needs the 'tune' extra: pip install 'pcail[tune]'"
        ) from None
    return optuna


def run_search(
    search: Search,
    out_dir: str | Path,
    *,
    storage: str | None = None,
    study_name: str = "pcail",
    client: Client | None = None,
    jobs: int = 1,
    poll_s: float = 2.0,
) -> Any:
    """Run (or continue) the study until ``search.trials`` trials finished.

    Args:
        search: The checked search file.
        out_dir: Trial runs (local), the study's default storage and the report.
        storage: An Optuna storage URL instead of ``<out>/optuna.db``.
        study_name: The study's name in the storage.
        client: Train each trial as a run on this service instead of here.
        jobs: Trials at once (with ``client`` only: the service's workers run
            them; locally trials run one after another).
        poll_s: How often a remote trial reads its run's status and metrics.

    Returns:
        The ``optuna.Study``.

    Raises:
        ConfigError: On ``jobs`` above 1 without ``client``.
    """
    optuna = _require_optuna()
    if jobs < 1 or (jobs > 1 and client is None):
        raise ConfigError("jobs", "1 locally; up to the service's workers remotely")

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    study = optuna.create_study(
        study_name=study_name,
        storage=storage or f"sqlite:///{(out / 'optuna.db').resolve()}",
        load_if_exists=True,
        direction="maximize",
        sampler=optuna.samplers.TPESampler(seed=search.seed),
        pruner=optuna.pruners.MedianPruner(
            n_startup_trials=search.pruner_startup,
            n_warmup_steps=search.pruner_warmup,
        ),
    )

    def objective(trial: Any) -> float:
        data = search.base
        for r in search.ranges:
            data = with_field(data, r.field, r.suggest(trial))
        config = TrainConfig.from_dict(complete_ppo(data))
        if client is not None:
            from pcail.remote.trials import run_remote_trial

            name = f"{study_name} trial {trial.number}"
            return run_remote_trial(client, trial, config, name=name, poll_s=poll_s)
        from pcail.training import run

        folder = out / f"trial_{trial.number:04d}"
        trial.set_user_attr("run_dir", str(folder))
        reporter = _PruningReporter(trial)
        result = run(config, out_dir=folder, reporter=reporter)
        if reporter.pruned and result.stopped:  # pruned before its last iteration
            raise optuna.TrialPruned(f"pruned at iteration {result.iterations}")
        return result.score

    states = (optuna.trial.TrialState.COMPLETE, optuna.trial.TrialState.PRUNED)
    done = len(study.get_trials(deepcopy=False, states=states))
    if done < search.trials:
        study.optimize(objective, n_trials=search.trials - done, n_jobs=jobs)
    write_report(study, out)
    return study


def write_report(study: Any, out: Path, top: int = 5) -> dict[str, Any]:
    """``report.md`` (the best ``top`` trials, pruned and failed counts) and
    ``best.json`` (the best trial's number, score, values and its run: the
    folder of a local trial, the service's run id of a remote one)."""
    import optuna

    complete = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    ranked = sorted(complete, key=lambda t: -float(t.value))
    counts: dict[str, int] = {}
    for t in study.trials:
        counts[t.state.name.lower()] = counts.get(t.state.name.lower(), 0) + 1
    best = ranked[0] if ranked else None
    summary = {
        "study": study.study_name,
        "trials": counts,
        "best": None
        if best is None
        else {
            "number": best.number,
            "score": best.value,
            "params": best.params,
            "run_dir": best.user_attrs.get("run_dir"),
            "run_id": best.user_attrs.get("run_id"),
        },
    }
    (out / "best.json").write_text(json.dumps(summary, indent=2))
    fields = sorted({k for t in ranked for k in t.params})
    lines = [
        f"# Search {study.study_name}",
        "",
        ", ".join(f"{n} {k}" for k, n in sorted(counts.items())),
        "",
        "| trial | score | run | " + " | ".join(fields) + " |",
        "|---" * (len(fields) + 3) + "|",
    ]
    for t in ranked[:top]:
        values = " | ".join(_shown(t.params.get(k, "")) for k in fields)
        lines.append(f"| {t.number} | {t.value:.2f} | {_run_of(t)} | {values} |")
    (out / "report.md").write_text("\n".join(lines) + "\n")
    return summary


def _run_of(trial: Any) -> str:
    if "run_id" in trial.user_attrs:
        return f"service run {trial.user_attrs['run_id']}"
    return Path(trial.user_attrs.get("run_dir", "")).name


def _shown(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)
