"""Training configuration: one frozen, validated, JSON-serialisable object.

The same :class:`TrainConfig` is what the CLI parses, what the API accepts as
JSON, what the database stores and what a worker passes to
:func:`pcail.training.run`. Every field carries its documentation in the
attribute docstring below it and, for numbers, its bounds
(:mod:`pcail.params`); the CLI, ``pcail algos`` and the launch form read
both. The methods are :mod:`pcail.methods`' registry, the per-task defaults
:mod:`pcail.task_defaults`; this module re-exports the names of both that
much of the project imports from here.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Mapping
from typing import Any, Literal, get_args, get_type_hints

from pcail.methods import METHOD_SPECS
from pcail.params import (
    DEFAULT_UPPER,
    UNBOUNDED_BELOW,
    AlgoParams,
    Bounds,
    ConfigError,
    PPOParams,
    bounded,
    bounds_of,
    check_fields,
    field_docs,
    non_negative,
    unit,
)
from pcail.task_defaults import (
    DISC_ENTROPY_BONUS,
    DISC_GRAD_PENALTY,
    ENV_IDS,
    GENERIC_PPO,
    NEVER_TERMINATES,
    PPO_DEFAULTS,
)

__all__ = [
    "ALGORITHMS",
    "DISC_ENTROPY_BONUS",
    "DISC_GRAD_PENALTY",
    "ENV_IDS",
    "GENERIC_PPO",
    "METHOD_VERSIONS",
    "NEEDS_NEXT_OBS",
    "NEVER_TERMINATES",
    "PARAMS_USED",
    "PPO_DEFAULTS",
    "READS_LABELS",
    "AlgoParams",
    "ConfigError",
    "PPOParams",
    "TrainConfig",
    "field_docs",
]

ALGORITHMS = tuple(METHOD_SPECS)
"""Every training method, in the order ``pcail algos`` lists them."""
READS_LABELS = frozenset(n for n, m in METHOD_SPECS.items() if m.reads_labels)
"""Methods that read labels (:attr:`pcail.methods.MethodSpec.reads_labels`)."""
NEEDS_NEXT_OBS = frozenset(n for n, m in METHOD_SPECS.items() if m.needs_next_obs)
"""Methods that need next states, so cannot train on bare state-action pairs."""
PARAMS_USED = {n: m.params for n, m in METHOD_SPECS.items()}
"""The :class:`AlgoParams` fields each method reads; the others it ignores."""
METHOD_VERSIONS = {n: m.version for n, m in METHOD_SPECS.items() if m.version != 1}
"""The implementation version of each method (1 where not listed)."""


def _at_least_one(high: float) -> Bounds:
    return Bounds(1.0, high, low_open=False)


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    """One training run: method, task, data, budget and hyper-parameters."""

    algo: str
    """Method: one of ALGORITHMS (pcail algos lists them)."""
    env_id: str
    """Task: a gymnasium id with Box spaces (the paper's seven are ENV_IDS) or
    module:EnvId for one a user's module registers (pcail.tasks)."""
    dataset: str
    """Demonstrations: a pcail .npz dataset or a raw public file."""
    label_fraction: float = unit(0.2)
    """Fraction of transitions labeled (seeded whole segments) if no label_file."""
    label_file: str | None = None
    """A label-set JSON file; overrides label_fraction."""
    label_threshold: float = bounded(0.9, Bounds(0.0, 1.0, interval=True))
    """Simulated labels: a segment is optimal (y = 1) when its mean ground-truth
    confidence is at least this share of the dataset's highest, else
    sub-optimal (y = 0), as in Eq. 5 (docs/algorithms.md, "Labels")."""
    soft_labels: bool = False
    """Simulated labels carry the segment's mean confidence instead of 0/1."""
    stratified_labels: bool = True
    """Simulated labels are drawn per class (optimal or not by label_threshold),
    each to label_fraction of its transitions, so both are labeled whenever the
    data hold both; off: one draw over all segments, which on a file of few
    trajectories can label no optimal one (docs/algorithms.md, "Labels")."""
    seed: int = bounded(0, Bounds(low=None, high=2**32 - 1))
    """Seed of everything random in the run."""
    total_timesteps: int = bounded(1_000_000, _at_least_one(100_000_000))
    """Environment steps of the generator (BC: ignored, see bc_steps)."""
    eval_every: int = bounded(10, _at_least_one(1_000_000))
    """Iterations between evaluations."""
    eval_episodes: int = bounded(5, _at_least_one(1000))
    """Deterministic episodes per evaluation."""
    record_all_episodes: bool = True
    """Record every evaluation episode for replay (off: only the first, as the
    benchmark suites do to keep their stores small)."""
    eval_stochastic: bool = False
    """Also run eval_episodes episodes with sampled actions at each evaluation
    (eval/return_stochastic_mean); the score stays the deterministic return."""
    checkpoint_every: int = non_negative(10, 1_000_000)
    """Iterations between checkpoints (0: only at the end)."""
    episode_ends: Literal["absorbing", "absorbing-by-end", "zero"] = "absorbing"
    """How a learned reward treats a terminated episode: absorbing, it leads to
    an absorbing state that the discriminator scores on both sides, worth
    ``gamma r_abs / (1 - gamma)`` to the step that terminates (Kostrikov et
    al. 2019; pcail.trainer.absorbing); absorbing-by-end (the project's
    option), each terminal state leads to an absorbing state of its own, so
    the discriminator can tell a crash from reaching the target; zero,
    nothing follows a termination (value 0), so a positive reward pays for
    surviving. Truncations bootstrap either way; on tasks that never
    terminate (NEVER_TERMINATES) all three are the same."""
    device: Literal["auto", "cpu", "cuda"] = "auto"
    """Torch device; auto picks CUDA when present."""
    ppo: PPOParams | None = None
    """PPO hyper-parameters; None takes the environment's defaults (PPO_DEFAULTS)."""
    params: AlgoParams = dataclasses.field(default_factory=AlgoParams)
    """Method hyper-parameters."""
    tags: tuple[str, ...] = ()
    """Free-form tags for finding the run later."""

    def __post_init__(self) -> None:
        if self.algo not in METHOD_SPECS:
            raise ConfigError(
                "algo",
                f"unknown algorithm {self.algo!r}; choose from {', '.join(ALGORITHMS)}",
            )
        from pcail.envs.ids import check_env_id  # imports gymnasium: when needed

        check_env_id(self.env_id)
        if not self.dataset:
            raise ConfigError("dataset", "a dataset path is required")
        check_fields(self)
        if not 0.0 < self.params.promise_prior < 1.0:
            raise ConfigError(
                "params.promise_prior",
                f"must lie strictly between 0 and 1, got {self.params.promise_prior}",
            )
        if self.ppo is None:
            object.__setattr__(self, "ppo", PPO_DEFAULTS.get(self.env_id, GENERIC_PPO))
        object.__setattr__(self, "params", self._with_task_defaults(self.params))
        check_fields(self.ppo, "ppo.")
        check_fields(self.params, "params.")
        object.__setattr__(self, "tags", tuple(self.tags))

    def _with_task_defaults(self, params: AlgoParams) -> AlgoParams:
        """``params`` with the task's defaults where a field is None."""
        if params.disc_grad_penalty is None:
            penalty = DISC_GRAD_PENALTY.get(self.env_id, 0.0)
            params = dataclasses.replace(params, disc_grad_penalty=penalty)
        if params.disc_entropy_bonus is None:
            bonus = DISC_ENTROPY_BONUS.get(self.env_id, 0.0)
            params = dataclasses.replace(params, disc_entropy_bonus=bonus)
        return params

    @property
    def ppo_params(self) -> PPOParams:
        assert self.ppo is not None
        return self.ppo

    @property
    def absorbing(self) -> bool:
        """Whether terminations lead to an absorbing state in this run."""
        return self.episode_ends != "zero" and self.env_id not in NEVER_TERMINATES

    @property
    def absorbing_by_end(self) -> bool:
        """Whether each terminal state has an absorbing state of its own."""
        return self.absorbing and self.episode_ends == "absorbing-by-end"

    @property
    def steps_per_iteration(self) -> int:
        return self.ppo_params.n_envs * self.ppo_params.n_steps

    @property
    def n_iterations(self) -> int:
        return max(1, math.ceil(self.total_timesteps / self.steps_per_iteration))

    @property
    def progress_total(self) -> int:
        """What a finished run's progress counts to, in the run's unit of
        work: environment steps (``n_iterations`` x ``steps_per_iteration``),
        or for BC gradient steps (whole rounds of ``bc_eval_every`` covering
        ``bc_steps``). Trainers report progress in it."""
        if METHOD_SPECS[self.algo].trainer == "bc":
            p = self.params
            return math.ceil(p.bc_steps / p.bc_eval_every) * p.bc_eval_every
        return self.n_iterations * self.steps_per_iteration

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2, sort_keys=True)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> TrainConfig:
        """Build from plain data (JSON), rejecting unknown fields by name."""
        return _build(cls, data, "")

    @classmethod
    def from_json(cls, text: str) -> TrainConfig:
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ConfigError("config", f"malformed JSON: {exc}") from exc
        if not isinstance(data, dict):
            raise ConfigError("config", "must be a JSON object")
        return cls.from_dict(data)


def _build(cls: type, data: Mapping[str, Any], prefix: str) -> Any:
    if not isinstance(data, Mapping):
        raise ConfigError(prefix.rstrip(".") or "config", "must be an object")
    hints = get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ConfigError(
            f"{prefix}{unknown[0]}", f"unknown field; known fields: {', '.join(fields)}"
        )
    kwargs: dict[str, Any] = {}
    for name, value in data.items():
        bounds = bounds_of(fields[name]) or UNBOUNDED_BELOW
        kwargs[name] = _coerce(hints[name], value, f"{prefix}{name}", bounds)
    missing = [
        n
        for n, f in fields.items()
        if n not in kwargs
        and f.default is dataclasses.MISSING
        and f.default_factory is dataclasses.MISSING
    ]
    if missing:
        raise ConfigError(f"{prefix}{missing[0]}", "required field is missing")
    return cls(**kwargs)


def _coerce(hint: Any, value: Any, name: str, bounds: Bounds) -> Any:
    """Check a JSON value against a field's type (no silent conversions)."""
    args = get_args(hint)
    if isinstance(hint, type) and dataclasses.is_dataclass(hint):
        return _build(hint, value, f"{name}.")
    if args and type(None) in args:
        if value is None:
            return None
        inner = [a for a in args if a is not type(None)]
        return _coerce(inner[0], value, name, bounds)
    if getattr(hint, "__origin__", None) is Literal:
        if value not in args:
            raise ConfigError(
                name, f"must be one of {', '.join(map(str, args))}, got {value!r}"
            )
        return value
    if hint is bool:
        if not isinstance(value, bool):
            raise ConfigError(name, f"must be true or false, got {value!r}")
        return value
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(name, f"must be an integer, got {value!r}")
        bounds.check_upper(value, name)
        if value < -(2**63):
            raise ConfigError(name, f"must be >= {-(2**63)}, got {value}")
        return value
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(name, f"must be a number, got {value!r}")
        bounds.check_upper(value, name)
        try:
            number = float(value)
        except OverflowError:
            raise ConfigError(name, f"must be <= {bounds.limit:g}") from None
        if number < -DEFAULT_UPPER:
            raise ConfigError(name, f"must be >= {-DEFAULT_UPPER:g}, got {number:g}")
        return number
    if hint is str:
        if not isinstance(value, str):
            raise ConfigError(name, f"must be a string, got {value!r}")
        return value
    if getattr(hint, "__origin__", None) is tuple:
        if not isinstance(value, list | tuple) or not all(
            isinstance(v, str) for v in value
        ):
            raise ConfigError(name, f"must be a list of strings, got {value!r}")
        return tuple(value)
    return value
