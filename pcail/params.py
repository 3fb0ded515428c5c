"""The parameter groups of a run, each field with its bounds and documentation.

:class:`PPOParams` (the generator) and :class:`AlgoParams` (the methods) are
frozen dataclasses whose fields carry a docstring and, for numbers, their
:class:`Bounds` (the field's ``metadata``); validation (:func:`check_fields`),
the CLI flags, ``pcail algos`` and the launch form's schema read both from
the field itself.
"""

from __future__ import annotations

import ast
import dataclasses
import inspect
import itertools
import math
import textwrap
from typing import Any, Literal, TypeVar

T = TypeVar("T")

DEFAULT_UPPER = 1e9
"""Upper bound of a number field that declares none.

The declared ones are sized so that a 2-core machine and a cluster can both
live with them: 10^8 environment steps is about a day of one PPO run on 2
cores and well past the paper's budgets; 256 environments x 65,536 steps
bounds one rollout buffer.
"""


class ConfigError(ValueError):
    """A configuration value that cannot be used; the message names the field."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(f"{field}: {message}")
        self.field = field


@dataclasses.dataclass(frozen=True)
class Bounds:
    """The range a number field may take."""

    low: float | None = 0.0
    """Smallest value; None: unbounded below."""
    high: float = DEFAULT_UPPER
    """Largest value."""
    low_open: bool = True
    """``low`` itself is refused (a positive field)."""
    interval: bool = False
    """A range such as [0, 1], named as one in messages (values above
    ``high`` but below :data:`DEFAULT_UPPER` are told the interval)."""

    @property
    def limit(self) -> float:
        """The upper bound a value is first checked against."""
        return DEFAULT_UPPER if self.interval else self.high

    def check_upper(self, value: Any, name: str) -> None:
        """Refuse a number that is not finite or above :attr:`limit`."""
        if isinstance(value, bool) or not isinstance(value, int | float):
            return
        if isinstance(value, float) and not math.isfinite(value):
            raise ConfigError(name, f"must be a finite number, got {value}")
        if value > self.limit:
            shown = f"{value:g}" if value < 1e300 else "a larger number"
            raise ConfigError(name, f"must be <= {self.limit:g}, got {shown}")

    def check(self, value: Any, name: str) -> None:
        """Raise :class:`ConfigError` naming ``name`` if ``value`` is out of range."""
        if isinstance(value, bool) or not isinstance(value, int | float):
            return
        self.check_upper(value, name)
        if self.low is None:
            return
        if self.interval:
            inside = self.low < value if self.low_open else self.low <= value
            if not inside or value > self.high:
                start = "(" if self.low_open else "["
                raise ConfigError(
                    name,
                    f"must lie in {start}{self.low:g}, {self.high:g}], got {value}",
                )
        elif self.low_open and value <= self.low:
            raise ConfigError(name, f"must be > {self.low:g}, got {value}")
        elif not self.low_open and value < self.low:
            raise ConfigError(name, f"must be >= {self.low:g}, got {value}")


UNBOUNDED_BELOW = Bounds(low=None)
"""What a JSON number in a field that declares no bounds is checked against."""


def bounded(default: T, bounds: Bounds) -> T:
    """A dataclass field with ``default`` and ``bounds`` in its metadata."""
    field: T = dataclasses.field(default=default, metadata={"bounds": bounds})
    return field


def positive(default: T, high: float = DEFAULT_UPPER) -> T:
    """A field in (0, high]."""
    return bounded(default, Bounds(0.0, high))


def non_negative(default: T, high: float = DEFAULT_UPPER) -> T:
    """A field in [0, high]."""
    return bounded(default, Bounds(0.0, high, low_open=False))


def unit(default: T) -> T:
    """A field in [0, 1] (a probability, a factor)."""
    return bounded(default, Bounds(0.0, 1.0, low_open=False, interval=True))


def bounds_of(field: dataclasses.Field[Any]) -> Bounds | None:
    """The bounds a number field declares; None for any other field."""
    bounds: Bounds | None = field.metadata.get("bounds")
    return bounds


def check_fields(obj: Any, prefix: str = "") -> None:
    """Check every number field of a config dataclass against its bounds."""
    for field in dataclasses.fields(obj):
        bounds, value = bounds_of(field), getattr(obj, field.name)
        if bounds is None:
            continue
        name = f"{prefix}{field.name}"
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(name, f"must be a number, got {value!r}")
        bounds.check(value, name)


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


@dataclasses.dataclass(frozen=True)
class PPOParams:
    """Generator (SB3 PPO) hyper-parameters, shared by every method."""

    n_envs: int = positive(1, 256)
    """Parallel environments collecting rollouts."""
    n_steps: int = positive(2048, 65_536)
    """Steps per environment per iteration; one iteration collects n_steps * n_envs."""
    batch_size: int = positive(64, 65_536)
    """PPO minibatch size."""
    n_epochs: int = positive(10, 100)
    """PPO epochs over each rollout."""
    learning_rate: float = positive(3e-4, 1.0)
    """Adam learning rate of policy and value networks."""
    gamma: float = unit(0.99)
    """Discount factor."""
    gae_lambda: float = unit(0.95)
    """GAE lambda."""
    clip_range: float = positive(0.2, 10.0)
    """PPO clipping parameter."""
    ent_coef: float = non_negative(0.0, 10.0)
    """Entropy bonus coefficient."""
    vf_coef: float = non_negative(0.5, 100.0)
    """Value loss coefficient."""
    max_grad_norm: float = non_negative(0.5, 1000.0)
    """Gradient clipping norm."""
    use_sde: bool = False
    """State-dependent exploration (helps Pendulum)."""
    sde_sample_freq: int = bounded(-1, Bounds(low=None, high=1_000_000))
    """With use_sde: steps between noise resamplings (-1: once per rollout)."""
    target_kl: float = non_negative(0.0, 10.0)
    """Trust-region guard: PPO ends an iteration's epochs once a minibatch's
    approx_kl exceeds 1.5 * target_kl (SB3's rule); 0 turns the guard off."""
    norm_reward: bool = True
    """Divide a method's learned reward by the running std of its discounted
    return, VecNormalize's rule; off, PPO sees it as it is (imitation's
    recipe). PPO on the true reward (the peer benchmark's ppo sides) always
    scales it."""


@dataclasses.dataclass(frozen=True)
class AlgoParams:
    """Method hyper-parameters. Each method reads only the ones `pcail algos` lists."""

    disc_lr: float = positive(3e-4, 1.0)
    """Discriminator (and assessor) Adam learning rate."""
    disc_updates: int = positive(10, 1000)
    """Discriminator minibatch steps per iteration."""
    disc_batch_size: int = positive(256, 65_536)
    """Samples per class in each discriminator minibatch."""
    disc_grad_penalty: float | None = non_negative(None, 1000.0)
    """Weight of the gradient penalty E||d logit / d z||^2 on points between
    policy and demonstration samples, z the normalised (s, a); 0: off; empty
    (None): the task's default, DISC_GRAD_PENALTY."""
    disc_entropy_bonus: float | None = non_negative(None, 100.0)
    """Weight beta of the bonus on the entropy H of D's output: the loss gains
    ``-beta (E_pi H(D) + E_demo H(D))``, which holds D on samples it tells
    apart perfectly where ``beta z D = 1`` for the BCE losses (z its logit;
    beta 0.5: D about 0.9) and ``beta z = 2 (1 - D)`` for PCAIL's least
    squares (0.74); 0: off; empty (None): the task's default,
    DISC_ENTROPY_BONUS."""
    lambda_cons: float = non_negative(1.0, 1000.0)
    """PCAIL: weight of the confidence consistency term (Eq. 5)."""
    assess_pretrain_steps: int = non_negative(2000, 1_000_000)
    """PCAIL: Adam steps pre-training the confidence head before iteration 0."""
    assess_updates: int = non_negative(10, 1000)
    """PCAIL: assessor steps per iteration, each a confidence step and (PCAIL,
    PCAIL-S, once the promise target has evidence) a promise step, so the
    confidence head gets as many updates as PCAIL-D's."""
    promise_neighbours: int = positive(8, 1024)
    """PCAIL: K policy samples nearest to a demonstration for its m_k (Eq. 8)."""
    promise_horizon: int = positive(20, 1000)
    """PCAIL: horizon H in iterations of the promise target Delta_k (Eq. 8).
    20 by measurement: the head's held-out R^2 rises with H (docs/algorithms.md,
    "Horizon"); 20 is 7 % of the shortest suite budget (300 iterations)."""
    promise_anchors: int = positive(1024, 65_536)
    """PCAIL: demonstration samples (fixed, seeded) that carry a promise target."""
    promise_target: Literal["fixed_disc", "likelihood_gain", "disc_reward"] = (
        "fixed_disc"
    )
    """PCAIL: definition of the promise target Delta (pcail.algorithms.promise):
    fixed_disc, the paper's "increase in the policy's average discriminator
    score over a short horizon" (Eq. 8), or the project's likelihood_gain."""
    promise_prior: float = unit(0.8)
    """PCAIL: p0, a demonstration's promise before evidence, in (0, 1)."""
    alpha0: float = unit(1.0)
    """PCAIL scheduler: alpha(0)."""
    ema: float = unit(0.95)
    """PCAIL scheduler: EMA factor of the smoothed return Rbar (Eq. 9)."""
    window: int = positive(100, 1_000_000)
    """PCAIL scheduler: window in iterations of the progress rate rho (Eq. 10)."""
    eps: float = non_negative(0.005, 1.0)
    """PCAIL scheduler: dead band of rho (Eq. 11)."""
    step_up: float = non_negative(0.01, 1.0)
    """PCAIL scheduler: alpha increase when progress falls (rho < -eps)."""
    step_down: float = non_negative(0.05, 1.0)
    """PCAIL scheduler: alpha decrease when progress rises (rho > eps)."""
    progress_signal: Literal["true_return", "disc_reward"] = "true_return"
    """PCAIL scheduler: R_k from true training returns or the mean learned reward."""
    progress_scale: Literal["raw", "demo_range"] = "raw"
    """PCAIL scheduler: true returns as measured (raw, the paper's "return at
    iteration k", Eq. 9-11) or, the project's option, as a share of the
    demonstrations' return range (demo_range; the task's random-to-expert range
    for data without rewards), which kept alpha at 1 on five of seven tasks."""
    alpha_fixed: float = unit(0.5)
    """PCAIL-S: the fixed alpha."""
    classifier_steps: int = positive(3000, 1_000_000)
    """2IWIL, PN-GAIL: Adam steps of the semi-supervised confidence classifier."""
    wgail_beta: float = positive(1.0, 1000.0)
    """WGAIL: temperature beta of the weights (exp(-logit) * pi)^(1/(1+beta))."""
    wgail_every: int = positive(50, 1_000_000)
    """WGAIL: iterations between weight recomputations."""
    wgail_until: int = positive(400, 10_000_000)
    """WGAIL: iteration after which the weights are frozen."""
    icgail_z_min: float = positive(0.7, 1.0)
    """IC-GAIL: lower bound of Z = max(mean_L c, z_min)."""
    bc_steps: int = positive(20000, 10_000_000)
    """BC: Adam steps of maximum likelihood."""
    bc_batch_size: int = positive(256, 65_536)
    """BC: minibatch size."""
    bc_lr: float = positive(1e-3, 1.0)
    """BC: learning rate."""
    bc_eval_every: int = positive(2000, 10_000_000)
    """BC: gradient steps between evaluations."""
