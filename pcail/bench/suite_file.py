"""A user's own bench suite as a file: ``pcail bench run --suite-file my.yaml``.

The file (YAML, TOML or JSON) names the suite and lists its tasks, each a
dataset file on its task with a budget; the methods, seeds, label fractions
and run settings apply to every task (docs/benchmarks.md, "Your own
suite")::

    name: my-robot
    description: GAIL and PCAIL on my demonstrations
    tasks:
      - key: arm-mixed                 # names the runs' folders and the report rows
        env_id: my_robots:Arm-v0
        dataset: data/arm_mixed.npz    # relative to this file; any load_dataset format
        total_timesteps: 200000
        label_fractions: [0.2, 0.05]   # the first is the main tables'
        ppo: {n_steps: 256}            # optional, over the task's PPO defaults
    methods: [gail, pcail, 2iwil, bc]
    seeds: [0, 1, 2]
    eval_every: 10
    eval_episodes: 5
    params: {disc_updates: 5}          # method parameters of every run

The store is ``runs/bench/<name>`` (``--out`` elsewhere) and resumable like
the built-in suites'; ``pcail bench report --suite-file`` writes its report.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pcail.bench.suites import SUITES, DatasetSpec, Suite, TaskSpec
from pcail.config import ALGORITHMS, AlgoParams, ConfigError, PPOParams
from pcail.config_files import complete_ppo, read_config_file

_SUITE_KEYS = {
    "name",
    "description",
    "tasks",
    "methods",
    "seeds",
    "eval_every",
    "eval_episodes",
    "checkpoint_every",
    "params",
}
_TASK_KEYS = {"key", "env_id", "dataset", "total_timesteps", "label_fractions", "ppo"}


def _task(raw: Any, i: int, base: Path) -> TaskSpec:
    where = f"tasks[{i}]"
    if not isinstance(raw, Mapping):
        raise ConfigError(where, "a task is a mapping of key, env_id, dataset, ...")
    unknown = sorted(set(raw) - _TASK_KEYS)
    if unknown:
        raise ConfigError(f"{where}.{unknown[0]}", "unknown key")
    for name in ("key", "env_id", "dataset", "total_timesteps"):
        if name not in raw:
            raise ConfigError(f"{where}.{name}", "required field is missing")
    ppo = None
    if raw.get("ppo") is not None:
        data = complete_ppo({"env_id": raw["env_id"], "ppo": raw["ppo"]})["ppo"]
        try:
            ppo = PPOParams(**data)
        except TypeError as exc:
            raise ConfigError(f"{where}.ppo", str(exc)) from None
    fractions = tuple(float(f) for f in raw.get("label_fractions", (0.2,)))
    dataset = Path(str(raw["dataset"]))
    return TaskSpec(
        dataset=DatasetSpec(
            key=str(raw["key"]),
            env_id=str(raw["env_id"]),
            source="file",
            ref=str(dataset if dataset.is_absolute() else base / dataset),
            title=str(raw["key"]),
        ),
        total_timesteps=int(raw["total_timesteps"]),
        label_fractions=fractions,
        ppo=ppo,
    )


def load_suite_file(path: str | Path) -> Suite:
    """Read and check a suite file; every cell's config is built once so that
    a bad value fails before any run starts.

    Raises:
        ConfigError: Naming the key at fault.
    """
    path = Path(path)
    data = read_config_file(path)
    unknown = sorted(set(data) - _SUITE_KEYS)
    if unknown:
        raise ConfigError(unknown[0], f"unknown key of a suite file ({path})")
    name = str(data.get("name") or "")
    if not name or "/" in name or name in SUITES:
        raise ConfigError(
            "name", f"{name!r}: a suite needs its own name (not a built-in one)"
        )
    tasks = data.get("tasks")
    if not isinstance(tasks, list) or not tasks:
        raise ConfigError("tasks", "list at least one task")
    methods = tuple(data.get("methods") or ())
    for method in methods:
        if method not in ALGORITHMS:
            raise ConfigError("methods", f"unknown method {method!r}")
    try:
        params = dataclasses.replace(AlgoParams(), **(data.get("params") or {}))
    except TypeError as exc:
        raise ConfigError("params", str(exc)) from None
    suite = Suite(
        name=name,
        description=str(data.get("description") or name),
        tasks=tuple(_task(t, i, path.parent) for i, t in enumerate(tasks)),
        methods=methods or ALGORITHMS,
        seeds=tuple(int(s) for s in data.get("seeds", (0, 1, 2))),
        params=params,
        eval_every=int(data.get("eval_every", 10)),
        eval_episodes=int(data.get("eval_episodes", 5)),
        checkpoint_every=int(data.get("checkpoint_every", 10)),
    )
    for spec in suite.runs():
        suite.config(spec, spec.task.dataset.ref)  # TrainConfig checks each cell
    return suite
