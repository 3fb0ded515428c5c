"""PCAIL's promise target ``Delta_k`` (Eq. 8), one class per definition.

The promise head ``h`` regresses a per-anchor target on the logit scale, and
``p = sigmoid(h)`` (Eq. 7). The anchors are a fixed, seeded subset of the
demonstrations. Every definition is computed online from the policy's
progress over a horizon of ``H`` iterations:

``fixed_disc`` (default, the paper's Eq. 8 read literally): "the actual
policy improvement after utilising (s, a), computed online as the increase
in the policy's average discriminator score over a short horizon"::

    Delta_k(i) = (m_k(i; D_k) - m_{k-H}(i; D_k)) / H

with ``m_j(i; D)`` the mean score ``-log D`` (the generator's reward, which
rises as D rates the policy more expert-like) of the ``K`` policy samples of
iteration ``j`` nearest to the demonstration ``(s_i, a_i)`` in state-action
space (normalised with the demonstrations' statistics). The reading: *whose*
score, the discriminator's, one and the same ``D_k`` for both ends of the
horizon, so that its own drift does not count as improvement; *averaged
over* the policy's samples where it acts like the demonstration (its
neighbours in state and action, so a sub-optimal action in an expert's state
is told apart); *which horizon*, ``H`` iterations; *credited to* that
demonstration.

``likelihood_gain`` (the project's option): how fast the policy is taking up
the demonstration ``(s_i, a_i)``::

    Delta_k(i) = (log pi_k(a_i | s_i) - log pi_{k-H}(a_i | s_i)) / H

It reads the demonstration's action and no discriminator, so the
discriminator's drift cannot enter it.

Both map to the head's target ``logit(p0) + clip(Delta / tau, -3, 3)``:
``tau`` is a running root-mean-square of ``Delta`` (not centred, so its sign
survives), and ``p0`` (``promise_prior``, default 0.8) is the promise of a
demonstration before there is evidence: early PCAIL treats demonstrations as
expert-like, as GAIL does, and the evidence moves each one away from there.
Before the horizon has filled there is no evidence: ``update`` returns None,
and the head stays at ``p0`` untrained.

``disc_reward`` (the first version, kept for comparison): nearest policy
states only, rewards as recorded at collection (so each side of the
difference by a different discriminator), standardised over the anchors and
clipped to [-3, 3]; ``p`` is then 0.5 on average by construction.

Chosen by measurement (docs/algorithms.md, "Promise"): see the figures there.
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque
from collections.abc import Callable
from typing import Any, Protocol

import torch

from pcail.algorithms.demos import PolicyBatch

ScoreFn = Callable[[torch.Tensor, torch.Tensor], torch.Tensor]
BOUND = 3.0


@dataclasses.dataclass
class PromiseInputs:
    """What a promise definition reads.

    Attributes:
        anchor_obs, anchor_acts: the anchors' states and actions.
        obs_mean, obs_std: the demonstrations' state statistics.
        act_mean, act_std: the demonstrations' action statistics.
        neighbours: ``K`` of the nearest-neighbour means.
        horizon: ``H`` in iterations.
        prior: ``p0``, the promise before evidence.
        policy_log_prob: ``log pi(a | s)`` of the current policy.
        reward: the current discriminator's reward ``-log D(s, a)``.
    """

    anchor_obs: torch.Tensor
    anchor_acts: torch.Tensor
    obs_mean: torch.Tensor
    obs_std: torch.Tensor
    act_mean: torch.Tensor
    act_std: torch.Tensor
    neighbours: int
    horizon: int
    prior: float
    policy_log_prob: ScoreFn
    reward: ScoreFn


def knn_mean(
    anchors: torch.Tensor,
    points: torch.Tensor,
    values: torch.Tensor,
    k: int,
    chunk: int = 2048,
) -> torch.Tensor:
    """Mean of ``values`` over the ``k`` nearest ``points`` of each anchor."""
    k = min(k, len(points))
    out = torch.empty(len(anchors), device=anchors.device)
    for start in range(0, len(anchors), chunk):
        dist = torch.cdist(anchors[start : start + chunk], points)
        nearest = dist.topk(k, dim=1, largest=False).indices
        out[start : start + chunk] = values[nearest].mean(1)
    return out


def standardise_clip(delta: torch.Tensor, bound: float = BOUND) -> torch.Tensor:
    """``(delta - mean) / std`` clipped to ``[-bound, bound]`` (zeros if std is 0)."""
    std = delta.std()
    if not torch.isfinite(std) or std < 1e-8:
        return torch.zeros_like(delta)
    return ((delta - delta.mean()) / std).clamp(-bound, bound)


class ScaledTarget:
    """``logit(p0) + clip(Delta / tau, -3, 3)`` with ``tau`` a running RMS."""

    def __init__(self, prior: float, decay: float = 0.9) -> None:
        self.offset = math.log(prior / (1.0 - prior))
        self.decay, self.mean_square = decay, 0.0

    def __call__(self, delta: torch.Tensor) -> torch.Tensor:
        ms = float((delta**2).mean())
        if self.mean_square == 0.0:
            self.mean_square = ms
        else:
            self.mean_square = self.decay * self.mean_square + (1 - self.decay) * ms
        tau = math.sqrt(self.mean_square)
        if tau < 1e-12:
            return torch.full_like(delta, self.offset)
        return self.offset + (delta / tau).clamp(-BOUND, BOUND)


class PromiseTarget(Protocol):
    """A promise definition: the head's per-anchor target at each iteration,
    None while the horizon has not filled (no evidence yet)."""

    def update(self, batch: PolicyBatch) -> torch.Tensor | None: ...

    def state(self) -> dict[str, Any]: ...

    def load_state(self, state: dict[str, Any]) -> None: ...


class LikelihoodGainPromise:
    """``Delta`` from the policy's log-likelihood of each anchor (module docstring)."""

    def __init__(self, inputs: PromiseInputs) -> None:
        self.inputs = inputs
        self.history: deque[torch.Tensor] = deque(maxlen=inputs.horizon + 1)
        self.scale = ScaledTarget(inputs.prior)

    def update(self, batch: PolicyBatch) -> torch.Tensor | None:
        x = self.inputs
        self.history.append(x.policy_log_prob(x.anchor_obs, x.anchor_acts))
        if len(self.history) <= x.horizon:
            return None
        return self.scale((self.history[-1] - self.history[0]) / x.horizon)

    def state(self) -> dict[str, Any]:
        history = [h.cpu() for h in self.history]
        return {"history": history, "ms": self.scale.mean_square}

    def load_state(self, state: dict[str, Any]) -> None:
        self.history.clear()
        device = self.inputs.anchor_obs.device
        self.history.extend(h.to(device) for h in state["history"])
        self.scale.mean_square = state["ms"]


class FixedDiscPromise:
    """``Delta`` from the policy's reward around each anchor under one D."""

    def __init__(self, inputs: PromiseInputs) -> None:
        self.inputs = inputs
        self.past: deque[tuple[torch.Tensor, torch.Tensor]] = deque(
            maxlen=inputs.horizon + 1
        )
        self.anchors = self._embed(inputs.anchor_obs, inputs.anchor_acts)
        self.scale = ScaledTarget(inputs.prior)

    def _embed(self, obs: torch.Tensor, acts: torch.Tensor) -> torch.Tensor:
        x = self.inputs
        return torch.cat(
            [
                (obs - x.obs_mean) / x.obs_std.clamp_min(1e-3),
                (acts - x.act_mean) / x.act_std.clamp_min(1e-3),
            ],
            1,
        )

    def _m(self, obs: torch.Tensor, acts: torch.Tensor) -> torch.Tensor:
        rews = self.inputs.reward(obs, acts)
        points = self._embed(obs, acts)
        return knn_mean(self.anchors, points, rews, self.inputs.neighbours)

    def update(self, batch: PolicyBatch) -> torch.Tensor | None:
        x = self.inputs
        self.past.append((batch.obs, batch.acts))
        if len(self.past) <= x.horizon:
            return None
        gain = self._m(*self.past[-1]) - self._m(*self.past[0])
        return self.scale(gain / x.horizon)

    def state(self) -> dict[str, Any]:
        return {
            "past": [(o.cpu(), a.cpu()) for o, a in self.past],
            "ms": self.scale.mean_square,
        }

    def load_state(self, state: dict[str, Any]) -> None:
        self.past.clear()
        device = self.anchors.device
        self.past.extend((o.to(device), a.to(device)) for o, a in state["past"])
        self.scale.mean_square = state["ms"]


class DiscRewardPromise:
    """The first version: nearby recorded rewards, standardised (module docstring)."""

    def __init__(self, inputs: PromiseInputs) -> None:
        self.inputs = inputs
        self.mean, self.std = inputs.obs_mean, inputs.obs_std.clamp_min(1e-3)
        self.anchors = (inputs.anchor_obs - self.mean) / self.std
        self.history: deque[torch.Tensor] = deque(maxlen=inputs.horizon + 1)

    def update(self, batch: PolicyBatch) -> torch.Tensor | None:
        states = (batch.obs - self.mean) / self.std
        self.history.append(
            knn_mean(self.anchors, states, batch.rews, self.inputs.neighbours)
        )
        if len(self.history) <= self.inputs.horizon:
            return None
        delta = (self.history[-1] - self.history[0]) / self.inputs.horizon
        return standardise_clip(delta)

    def state(self) -> dict[str, Any]:
        return {"history": [h.cpu() for h in self.history]}

    def load_state(self, state: dict[str, Any]) -> None:
        self.history.clear()
        self.history.extend(h.to(self.anchors.device) for h in state["history"])


PROMISE_TARGETS: dict[str, Callable[[PromiseInputs], PromiseTarget]] = {
    "fixed_disc": FixedDiscPromise,
    "likelihood_gain": LikelihoodGainPromise,
    "disc_reward": DiscRewardPromise,
}
"""Every promise definition by its ``promise_target`` name."""


def r_squared(pred: torch.Tensor, target: torch.Tensor) -> float:
    """``1 - SS_res / SS_tot`` (NaN when the target is constant)."""
    total = float(((target - target.mean()) ** 2).sum())
    if total < 1e-12:
        return float("nan")
    return 1.0 - float(((pred - target) ** 2).sum()) / total
