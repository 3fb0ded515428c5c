"""Training configuration: one frozen, validated, JSON-serialisable object.

The same :class:`TrainConfig` is what the CLI parses, what the API accepts as
JSON, what the database stores and what a worker passes to
:func:`pcail.train.run`. Every field carries its documentation in the
attribute docstring below it; the CLI and ``pcail algos`` read those.
"""

from __future__ import annotations

import ast
import dataclasses
import inspect
import itertools
import json
import math
import textwrap
from collections.abc import Mapping
from typing import Any, Literal, get_args, get_type_hints

ALGORITHMS = (
    "pcail",
    "pcail-d",
    "pcail-s",
    "gail",
    "airl",
    "2iwil",
    "icgail",
    "wgail",
    "pngail",
    "bc",
    "bc-conf",
)
"""Every training method, in the order ``pcail algos`` lists them."""

READS_LABELS = frozenset(
    {"pcail", "pcail-d", "pcail-s", "2iwil", "icgail", "pngail", "bc-conf"}
)
"""Methods that read labels: a label set, or labels simulated at
``label_fraction`` from the dataset's ground-truth confidence (each adversarial
method's ``needs_labels``; bc-conf's confidence classifier)."""

NEEDS_NEXT_OBS = frozenset({"airl"})
"""Methods that need next states, so cannot train on bare state-action pairs."""

METHOD_VERSIONS: dict[str, int] = {"pcail": 2, "pcail-s": 2}
"""The implementation version of each method whose behaviour changed without
a config change (1 where not listed); ``result.json`` records it and the bench
store reruns a cell made by another. pcail and pcail-s 2: every assessor step
is a confidence step and a promise step (1 alternated them, so the confidence
head got half of PCAIL-D's updates), and the promise head is not trained on
the prior before its target has evidence."""

ENV_IDS = (
    "Pendulum-v1",
    "Hopper-v5",
    "Walker2d-v5",
    "HalfCheetah-v5",
    "Swimmer-v5",
    "Ant-v5",
    "pcail/USVRecon-v0",
)
"""The seven tasks of the paper (MuJoCo tasks at gymnasium's v5)."""


NEVER_TERMINATES = frozenset({"Pendulum-v1", "HalfCheetah-v5", "Swimmer-v5"})
"""Tasks whose episodes only end by the time limit (no termination rule)."""


class ConfigError(ValueError):
    """A configuration value that cannot be used; the message names the field."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(f"{field}: {message}")
        self.field = field


@dataclasses.dataclass(frozen=True)
class PPOParams:
    """Generator (SB3 PPO) hyper-parameters, shared by every method."""

    n_envs: int = 1
    """Parallel environments collecting rollouts."""
    n_steps: int = 2048
    """Steps per environment per iteration; one iteration collects n_steps * n_envs."""
    batch_size: int = 64
    """PPO minibatch size."""
    n_epochs: int = 10
    """PPO epochs over each rollout."""
    learning_rate: float = 3e-4
    """Adam learning rate of policy and value networks."""
    gamma: float = 0.99
    """Discount factor."""
    gae_lambda: float = 0.95
    """GAE lambda."""
    clip_range: float = 0.2
    """PPO clipping parameter."""
    ent_coef: float = 0.0
    """Entropy bonus coefficient."""
    vf_coef: float = 0.5
    """Value loss coefficient."""
    max_grad_norm: float = 0.5
    """Gradient clipping norm."""
    use_sde: bool = False
    """State-dependent exploration (helps Pendulum)."""
    sde_sample_freq: int = -1
    """With use_sde: steps between noise resamplings (-1: once per rollout)."""
    target_kl: float = 0.0
    """Trust-region guard: PPO ends an iteration's epochs once a minibatch's
    approx_kl exceeds 1.5 * target_kl (SB3's rule); 0 turns the guard off."""
    norm_reward: bool = True
    """Divide a method's learned reward by the running std of its discounted
    return, VecNormalize's rule; off, PPO sees it as it is (imitation's
    recipe). PPO on the true reward (the peer benchmark's ppo sides) always
    scales it."""


_MUJOCO = PPOParams(n_envs=8, n_steps=256, batch_size=256, target_kl=0.02)

PPO_DEFAULTS: dict[str, PPOParams] = {
    "Pendulum-v1": PPOParams(
        n_envs=4,
        n_steps=512,
        batch_size=256,
        n_epochs=10,
        learning_rate=5e-4,
        gamma=0.99,
        gae_lambda=0.95,
        ent_coef=0.005,
        use_sde=True,
        sde_sample_freq=4,
        target_kl=0.02,
    ),
    "Hopper-v5": dataclasses.replace(_MUJOCO, norm_reward=False),
    "Walker2d-v5": dataclasses.replace(_MUJOCO, norm_reward=False),
    "HalfCheetah-v5": _MUJOCO,
    "Swimmer-v5": dataclasses.replace(_MUJOCO, gamma=0.9999),
    "Ant-v5": _MUJOCO,
    "pcail/USVRecon-v0": _MUJOCO,
}
"""Per-task PPO defaults, chosen by measurement (docs/benchmarks.md, "PPO
settings"): 2048 transitions per iteration everywhere, collected by several
envs with one batched policy call per step, minibatches of 256 and the
trust-region guard ``target_kl = 0.02``. Without the guard GAIL's generator
left its trust region (Pendulum: median approx_kl 2-9 over a run's second
half with the earlier 4 x 256, lr 1e-3 settings; -1383 +- 170 at 200k). With
it, on the PN-GAIL Pendulum file at 200k (GAIL, seeds 0-2): 4 x 512,
minibatch 256: -623 (median approx_kl 0.02); 4 x 256, minibatch 64: -953
(seed 0); SB3-like 4 x 512, lr 3e-4, gamma 0.99, no gSDE: -738 (seed 0).
Then, at 4 x 512 with the guard (GAIL, mean of seeds 0-4): lr 1e-3, gamma
0.9: -760; gamma 0.99: -585; gamma 0.99, lr 5e-4: -561; gamma 0.99, entropy
0.005: -562; gamma 0.99, lr 5e-4, entropy 0.005 (chosen): -489, and -520 on
the held-out seeds 5-9. The MuJoCo setting is the one the project's Hopper
and Ant experts were trained with (true reward: Hopper 3112 at 300k); 1M
timesteps give 489 iterations, 200k on Pendulum 98. On Hopper and Walker2d
the learned reward reaches PPO unscaled (``norm_reward`` off, imitation's
recipe): GAIL on their 2IWIL pairs at 1M, seeds 0-4, scored 2389 +- 1074
(Hopper) and 576 +- 214 (Walker2d) with the running scale, 2909 +- 538 and
757 +- 380 without (docs/benchmarks.md, "Reward scaling"); the other tasks
keep the scale."""

GENERIC_PPO = PPOParams(n_envs=4, n_steps=512, batch_size=256, target_kl=0.02)
"""PPO defaults of every task not in :data:`PPO_DEFAULTS` (a user's own or
another gymnasium task): the tuned tasks' shape of an iteration (2048
transitions from several envs, minibatches of 256) and their trust-region
guard, with SB3's defaults for the rest (lr 3e-4, gamma 0.99, GAE 0.95, no
entropy bonus, no gSDE) and the learned reward's running scale on, since
nothing is known of the task's reward scale. A run records them in its
config.json and ``task.json`` says ``"ppo_defaults": "generic"``."""


DISC_GRAD_PENALTY: dict[str, float] = {
    **{env_id: 0.0 for env_id in ENV_IDS},
    "Pendulum-v1": 0.1,
    "Swimmer-v5": 10.0,
    "HalfCheetah-v5": 10.0,
    "Walker2d-v5": 10.0,
}
"""Per-task default of ``AlgoParams.disc_grad_penalty``, chosen by measurement
(docs/benchmarks.md, "Discriminator"): without it the discriminator wins on
Swimmer (GAIL, 2IWIL pairs: median D on policy samples 0.999 over the second
half of 1M timesteps) and on HalfCheetah's clean expert episodes (D 1.000,
4487 = 70 % of the expert at seed 0; with 10: D 0.51, 6429 = 100 %). On
Walker2d's 2IWIL pairs (GAIL, 1M, seeds 0-4) 10 lifts the score from
757 +- 380 to 1172 +- 189 (D 0.74 to 0.52; evaluation episodes now last the
full 1000 steps), and on its clean expert episodes from 10 % of the expert
to 28 % (seed 0; D 0.90 to 0.54). On
Pendulum (PN-GAIL file, 614k, seeds 0-4) the confidence-weighted methods'
D(policy) saturates without it (2IWIL, PCAIL, PCAIL\\D: 1.00); 0.1 brings it
to 0.79-0.87 and GAIL's from 0.65 to 0.51, at no cost: GAIL -681 +- 115
against -792 +- 139, 2IWIL -369 +- 149 against -479 +- 229, PCAIL -321 +- 74
against -314 +- 70, PCAIL\\D -259 +- 28 against -429 +- 203 (1 and 10 cost
PCAIL's learning, seed 0). Elsewhere it stays off, GAIL's D(policy) being 0.57-0.80."""


DISC_ENTROPY_BONUS: dict[str, float] = {env_id: 0.0 for env_id in ENV_IDS}
"""Per-task default of ``AlgoParams.disc_entropy_bonus``; 0 (off) on every task
until measurement chooses otherwise (docs/benchmarks.md, "Discriminator")."""


@dataclasses.dataclass(frozen=True)
class AlgoParams:
    """Method hyper-parameters. Each method reads only the ones `pcail algos` lists."""

    disc_lr: float = 3e-4
    """Discriminator (and assessor) Adam learning rate."""
    disc_updates: int = 10
    """Discriminator minibatch steps per iteration."""
    disc_batch_size: int = 256
    """Samples per class in each discriminator minibatch."""
    disc_grad_penalty: float | None = None
    """Weight of the gradient penalty E||d logit / d z||^2 on points between
    policy and demonstration samples, z the normalised (s, a); 0: off; empty
    (None): the task's default, DISC_GRAD_PENALTY."""
    disc_entropy_bonus: float | None = None
    """Weight beta of the bonus on the entropy H of D's output: the loss gains
    ``-beta (E_pi H(D) + E_demo H(D))``, which holds D on samples it tells
    apart perfectly where ``beta z D = 1`` for the BCE losses (z its logit;
    beta 0.5: D about 0.9) and ``beta z = 2 (1 - D)`` for PCAIL's least
    squares (0.74); 0: off; empty (None): the task's default,
    DISC_ENTROPY_BONUS."""
    lambda_cons: float = 1.0
    """PCAIL: weight of the confidence consistency term (Eq. 5)."""
    assess_pretrain_steps: int = 2000
    """PCAIL: Adam steps pre-training the confidence head before iteration 0."""
    assess_updates: int = 10
    """PCAIL: assessor steps per iteration, each a confidence step and (PCAIL,
    PCAIL-S, once the promise target has evidence) a promise step, so the
    confidence head gets as many updates as PCAIL-D's."""
    promise_neighbours: int = 8
    """PCAIL: K policy samples nearest to a demonstration for its m_k (Eq. 8)."""
    promise_horizon: int = 20
    """PCAIL: horizon H in iterations of the promise target Delta_k (Eq. 8).
    20 by measurement: the head's held-out R^2 rises with H (docs/algorithms.md,
    "Horizon"); 20 is 7 % of the shortest suite budget (300 iterations)."""
    promise_anchors: int = 1024
    """PCAIL: demonstration samples (fixed, seeded) that carry a promise target."""
    promise_target: Literal["fixed_disc", "likelihood_gain", "disc_reward"] = (
        "fixed_disc"
    )
    """PCAIL: definition of the promise target Delta (pcail.algorithms.promise):
    fixed_disc, the paper's "increase in the policy's average discriminator
    score over a short horizon" (Eq. 8), or the project's likelihood_gain."""
    promise_prior: float = 0.8
    """PCAIL: p0, a demonstration's promise before evidence, in (0, 1)."""
    alpha0: float = 1.0
    """PCAIL scheduler: alpha(0)."""
    ema: float = 0.95
    """PCAIL scheduler: EMA factor of the smoothed return Rbar (Eq. 9)."""
    window: int = 100
    """PCAIL scheduler: window in iterations of the progress rate rho (Eq. 10)."""
    eps: float = 0.005
    """PCAIL scheduler: dead band of rho (Eq. 11)."""
    step_up: float = 0.01
    """PCAIL scheduler: alpha increase when progress falls (rho < -eps)."""
    step_down: float = 0.05
    """PCAIL scheduler: alpha decrease when progress rises (rho > eps)."""
    progress_signal: Literal["true_return", "disc_reward"] = "true_return"
    """PCAIL scheduler: R_k from true training returns or the mean learned reward."""
    progress_scale: Literal["raw", "demo_range"] = "raw"
    """PCAIL scheduler: true returns as measured (raw, the paper's "return at
    iteration k", Eq. 9-11) or, the project's option, as a share of the
    demonstrations' return range (demo_range; the task's random-to-expert range
    for data without rewards), which kept alpha at 1 on five of seven tasks."""
    alpha_fixed: float = 0.5
    """PCAIL-S: the fixed alpha."""
    classifier_steps: int = 3000
    """2IWIL, PN-GAIL: Adam steps of the semi-supervised confidence classifier."""
    wgail_beta: float = 1.0
    """WGAIL: temperature beta of the weights (exp(-logit) * pi)^(1/(1+beta))."""
    wgail_every: int = 50
    """WGAIL: iterations between weight recomputations."""
    wgail_until: int = 400
    """WGAIL: iteration after which the weights are frozen."""
    icgail_z_min: float = 0.7
    """IC-GAIL: lower bound of Z = max(mean_L c, z_min)."""
    bc_steps: int = 20000
    """BC: Adam steps of maximum likelihood."""
    bc_batch_size: int = 256
    """BC: minibatch size."""
    bc_lr: float = 1e-3
    """BC: learning rate."""
    bc_eval_every: int = 2000
    """BC: gradient steps between evaluations."""


_DISC = (
    "disc_lr",
    "disc_updates",
    "disc_batch_size",
    "disc_grad_penalty",
    "disc_entropy_bonus",
)
_ASSESSOR = (*_DISC, "lambda_cons", "assess_pretrain_steps", "assess_updates")
_PROMISE = (
    *_ASSESSOR,
    "promise_neighbours",
    "promise_horizon",
    "promise_anchors",
    "promise_target",
    "promise_prior",
)
_BC = ("bc_steps", "bc_batch_size", "bc_lr", "bc_eval_every")
_SCHEDULE = ("alpha0", "ema", "window", "eps", "step_up", "step_down")

PARAMS_USED: dict[str, tuple[str, ...]] = {
    "pcail": (*_PROMISE, *_SCHEDULE, "progress_signal", "progress_scale"),
    "pcail-d": _ASSESSOR,
    "pcail-s": (*_PROMISE, "alpha_fixed"),
    "gail": _DISC,
    "airl": _DISC,
    "2iwil": (*_DISC, "classifier_steps"),
    "icgail": (*_DISC, "icgail_z_min"),
    "wgail": (*_DISC, "wgail_beta", "wgail_every", "wgail_until"),
    "pngail": (*_DISC, "classifier_steps"),
    "bc": _BC,
    # bc-conf's confidence classifier trains with disc_lr for classifier_steps.
    "bc-conf": (*_BC, "classifier_steps", "disc_lr"),
}
"""The :class:`AlgoParams` fields each method reads (``pcail algos``, the
launch form); the others are ignored by that method."""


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
    label_fraction: float = 0.2
    """Fraction of transitions labeled (seeded whole segments) if no label_file."""
    label_file: str | None = None
    """A label-set JSON file; overrides label_fraction."""
    label_threshold: float = 0.9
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
    seed: int = 0
    """Seed of everything random in the run."""
    total_timesteps: int = 1_000_000
    """Environment steps of the generator (BC: ignored, see bc_steps)."""
    eval_every: int = 10
    """Iterations between evaluations."""
    eval_episodes: int = 5
    """Deterministic episodes per evaluation."""
    record_all_episodes: bool = True
    """Record every evaluation episode for replay (off: only the first, as the
    benchmark suites do to keep their stores small)."""
    eval_stochastic: bool = False
    """Also run eval_episodes episodes with sampled actions at each evaluation
    (eval/return_stochastic_mean); the score stays the deterministic return."""
    checkpoint_every: int = 10
    """Iterations between checkpoints (0: only at the end)."""
    episode_ends: Literal["absorbing", "zero"] = "absorbing"
    """How a learned reward treats a terminated episode: absorbing, it leads to
    an absorbing state that the discriminator scores on both sides, worth
    ``gamma r_abs / (1 - gamma)`` to the step that terminates (Kostrikov et
    al. 2019; pcail.trainer.absorbing); zero, nothing follows a termination
    (value 0), so a positive reward pays for surviving. Truncations bootstrap
    either way; on tasks that never terminate (NEVER_TERMINATES) the two are
    the same."""
    device: Literal["auto", "cpu", "cuda"] = "auto"
    """Torch device; auto picks CUDA when present."""
    ppo: PPOParams | None = None
    """PPO hyper-parameters; None takes the environment's defaults (PPO_DEFAULTS)."""
    params: AlgoParams = dataclasses.field(default_factory=AlgoParams)
    """Method hyper-parameters."""
    tags: tuple[str, ...] = ()
    """Free-form tags for finding the run later."""

    def __post_init__(self) -> None:
        if self.algo not in ALGORITHMS:
            raise ConfigError(
                "algo",
                f"unknown algorithm {self.algo!r}; choose from {', '.join(ALGORITHMS)}",
            )
        from pcail.tasks import check_env_id

        check_env_id(self.env_id)
        if not self.dataset:
            raise ConfigError("dataset", "a dataset path is required")
        if not 0.0 <= self.label_fraction <= 1.0:
            raise ConfigError(
                "label_fraction", f"must lie in [0, 1], got {self.label_fraction}"
            )
        for name in _AT_LEAST_ONE:
            if getattr(self, name) < 1:
                raise ConfigError(name, f"must be >= 1, got {getattr(self, name)}")
        if not 0.0 < self.label_threshold <= 1.0:
            raise ConfigError(
                "label_threshold", f"must lie in (0, 1], got {self.label_threshold}"
            )
        if not 0.0 < self.params.promise_prior < 1.0:
            raise ConfigError(
                "params.promise_prior",
                f"must lie strictly between 0 and 1, got {self.params.promise_prior}",
            )
        if self.checkpoint_every < 0:
            raise ConfigError("checkpoint_every", "must be >= 0")
        if self.ppo is None:
            object.__setattr__(self, "ppo", PPO_DEFAULTS.get(self.env_id, GENERIC_PPO))
        task_defaults = {
            "disc_grad_penalty": DISC_GRAD_PENALTY.get(self.env_id, 0.0),
            "disc_entropy_bonus": DISC_ENTROPY_BONUS.get(self.env_id, 0.0),
        }
        unset = {
            k: v for k, v in task_defaults.items() if getattr(self.params, k) is None
        }
        if unset:
            params = dataclasses.replace(self.params, **unset)
            object.__setattr__(self, "params", params)
        _check_positive(self.ppo, "ppo")
        _check_positive(self.params, "params")
        object.__setattr__(self, "tags", tuple(self.tags))

    @property
    def ppo_params(self) -> PPOParams:
        assert self.ppo is not None
        return self.ppo

    @property
    def absorbing(self) -> bool:
        """Whether terminations lead to an absorbing state in this run."""
        return self.episode_ends == "absorbing" and self.env_id not in NEVER_TERMINATES

    @property
    def steps_per_iteration(self) -> int:
        return self.ppo_params.n_envs * self.ppo_params.n_steps

    @property
    def n_iterations(self) -> int:
        return max(1, math.ceil(self.total_timesteps / self.steps_per_iteration))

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


_PROBABILITIES = {
    "alpha0",
    "alpha_fixed",
    "ema",
    "gae_lambda",
    "gamma",
    "promise_prior",
}
_SIGNED = {"sde_sample_freq"}
_MAY_BE_ZERO = {
    "disc_grad_penalty",
    "disc_entropy_bonus",
    "ent_coef",
    "eps",
    "lambda_cons",
    "assess_pretrain_steps",
    "assess_updates",
    "step_up",
    "step_down",
    "max_grad_norm",
    "vf_coef",
    "target_kl",
}
_AT_LEAST_ONE = ("total_timesteps", "eval_every", "eval_episodes")


UPPER_BOUNDS: dict[str, float] = {
    # TrainConfig
    "total_timesteps": 100_000_000,
    "eval_every": 1_000_000,
    "eval_episodes": 1000,
    "checkpoint_every": 1_000_000,
    "seed": 2**32 - 1,
    # PPOParams
    "n_envs": 256,
    "n_steps": 65_536,
    "batch_size": 65_536,
    "n_epochs": 100,
    "learning_rate": 1.0,
    "clip_range": 10.0,
    "ent_coef": 10.0,
    "vf_coef": 100.0,
    "max_grad_norm": 1000.0,
    "sde_sample_freq": 1_000_000,
    "target_kl": 10.0,
    # AlgoParams
    "disc_lr": 1.0,
    "disc_updates": 1000,
    "disc_batch_size": 65_536,
    "disc_grad_penalty": 1000.0,
    "disc_entropy_bonus": 100.0,
    "lambda_cons": 1000.0,
    "assess_pretrain_steps": 1_000_000,
    "assess_updates": 1000,
    "promise_neighbours": 1024,
    "promise_horizon": 1000,
    "promise_anchors": 65_536,
    "window": 1_000_000,
    "eps": 1.0,
    "step_up": 1.0,
    "step_down": 1.0,
    "classifier_steps": 1_000_000,
    "wgail_beta": 1000.0,
    "wgail_every": 1_000_000,
    "wgail_until": 10_000_000,
    "icgail_z_min": 1.0,
    "bc_steps": 10_000_000,
    "bc_batch_size": 65_536,
    "bc_lr": 1.0,
    "bc_eval_every": 10_000_000,
}
"""Largest value of each number field, by name (any group).

Sized so that a 2-core machine and a cluster can both live with them: 10^8
environment steps is about a day of one PPO run on 2 cores and well past
the paper's budgets; 256 environments x 65,536 steps bounds one rollout
buffer. A field not listed here (a new one) gets :data:`DEFAULT_UPPER`.
"""
DEFAULT_UPPER = 1e9
"""Upper bound of a number field missing from :data:`UPPER_BOUNDS`."""


def upper_bound(name: str) -> float:
    """The largest value a number field may take (its last dotted part decides)."""
    return UPPER_BOUNDS.get(name.rsplit(".", 1)[-1], DEFAULT_UPPER)


def numeric_bounds(group: str, name: str) -> tuple[float | None, float | None, bool]:
    """The range the checks above enforce on a number field (for generated forms).

    Args:
        group: ``"config"`` (TrainConfig), ``"ppo"`` or ``"params"``.
        name: The field's name within its group.

    Returns:
        ``(lower, upper, lower_exclusive)``; None where unbounded below.
    """
    upper = upper_bound(name)
    if group == "config":
        if name == "label_fraction":
            return 0.0, 1.0, False
        if name == "label_threshold":
            return 0.0, 1.0, True
        if name in _AT_LEAST_ONE:
            return 1.0, upper, False
        if name == "checkpoint_every":
            return 0.0, upper, False
        return None, upper, False
    if name in _SIGNED:
        return None, upper, False
    if name in _PROBABILITIES:
        return 0.0, 1.0, False
    return 0.0, upper, name not in _MAY_BE_ZERO


def _check_upper(value: Any, name: str) -> None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return
    if isinstance(value, float) and not math.isfinite(value):
        raise ConfigError(name, f"must be a finite number, got {value}")
    high = upper_bound(name)
    if value > high:
        shown = f"{value:g}" if value < 1e300 else "a larger number"
        raise ConfigError(name, f"must be <= {high:g}, got {shown}")


def _check_positive(obj: Any, prefix: str) -> None:
    for field in dataclasses.fields(obj):
        value = getattr(obj, field.name)
        name = f"{prefix}.{field.name}"
        if value is None or isinstance(value, bool | str):
            continue
        if not isinstance(value, int | float):
            continue
        _check_upper(value, name)
        if field.name in _SIGNED:
            continue
        if field.name in _PROBABILITIES:
            if not 0.0 <= value <= 1.0:
                raise ConfigError(name, f"must lie in [0, 1], got {value}")
        elif field.name in _MAY_BE_ZERO:
            if value < 0:
                raise ConfigError(name, f"must be >= 0, got {value}")
        elif value <= 0:
            raise ConfigError(name, f"must be > 0, got {value}")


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
        kwargs[name] = _coerce(hints[name], value, f"{prefix}{name}")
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


def _coerce(hint: Any, value: Any, name: str) -> Any:
    """Check a JSON value against a field's type (no silent conversions)."""
    args = get_args(hint)
    if isinstance(hint, type) and dataclasses.is_dataclass(hint):
        return _build(hint, value, f"{name}.")
    if args and type(None) in args:
        if value is None:
            return None
        inner = [a for a in args if a is not type(None)]
        return _coerce(inner[0], value, name)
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
        _check_upper(value, name)
        if value < -(2**63):
            raise ConfigError(name, f"must be >= {-(2**63)}, got {value}")
        return value
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(name, f"must be a number, got {value!r}")
        _check_upper(value, name)
        try:
            number = float(value)
        except OverflowError:
            raise ConfigError(name, f"must be <= {upper_bound(name):g}") from None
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


def field_docs(cls: type) -> dict[str, str]:
    """The attribute docstrings of a config dataclass, by field name."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(cls)))
    body = tree.body[0].body  # type: ignore[attr-defined]
    docs: dict[str, str] = {}
    for node, following in itertools.pairwise(body):
        if (
            isinstance(node, ast.AnnAssign)
            and isinstance(node.target, ast.Name)
            and isinstance(following, ast.Expr)
            and isinstance(following.value, ast.Constant)
            and isinstance(following.value.value, str)
        ):
            docs[node.target.id] = following.value.value.strip()
    return docs
