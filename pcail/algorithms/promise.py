"""PCAIL's promise target ``Delta_k`` (Eq. 8), one function per definition.

Definition ``disc_reward`` (the project's reading of "the increase in the
policy's average discriminator score over a short horizon"): for each anchor
demonstration ``i`` (a fixed, seeded subset of ``D_E``), ``m_k(i)`` is the mean
learned reward ``-log D_k`` of the ``K`` policy samples of iteration ``k``
nearest to ``s_i`` (Euclidean, on states normalised with the demonstrations'
statistics), and::

    Delta_k(i) = (m_k(i) - m_{k-H}(i)) / H      (0 while k < H)

standardised over the anchors and clipped to [-3, 3]. Samples around which
the policy's reward is rising get high promise: a self-paced curriculum.
The neighbour search is one ``cdist`` + ``topk`` over anchors x policy samples
per iteration, chunked to bound memory.
"""

from __future__ import annotations

from collections import deque
from typing import Any

import torch

from pcail.algorithms.demos import PolicyBatch


def knn_mean_reward(
    anchor_states: torch.Tensor,
    policy_states: torch.Tensor,
    policy_rews: torch.Tensor,
    k: int,
    chunk: int = 2048,
) -> torch.Tensor:
    """Mean of ``policy_rews`` over the ``k`` nearest policy states of each anchor."""
    k = min(k, len(policy_states))
    out = torch.empty(len(anchor_states), device=anchor_states.device)
    for start in range(0, len(anchor_states), chunk):
        dist = torch.cdist(anchor_states[start : start + chunk], policy_states)
        nearest = dist.topk(k, dim=1, largest=False).indices
        out[start : start + chunk] = policy_rews[nearest].mean(1)
    return out


def standardise_clip(delta: torch.Tensor, bound: float = 3.0) -> torch.Tensor:
    """``(delta - mean) / std`` clipped to ``[-bound, bound]`` (zeros if std is 0)."""
    std = delta.std()
    if not torch.isfinite(std) or std < 1e-8:
        return torch.zeros_like(delta)
    return ((delta - delta.mean()) / std).clamp(-bound, bound)


class DiscRewardPromise:
    """``Delta_k`` from the change of nearby policy rewards (module docstring)."""

    def __init__(
        self,
        anchor_states: torch.Tensor,
        state_mean: torch.Tensor,
        state_std: torch.Tensor,
        neighbours: int,
        horizon: int,
    ) -> None:
        self.mean, self.std = state_mean, state_std.clamp_min(1e-3)
        self.anchors = (anchor_states - self.mean) / self.std
        self.neighbours, self.horizon = neighbours, horizon
        self.history: deque[torch.Tensor] = deque(maxlen=horizon + 1)

    def update(self, batch: PolicyBatch) -> torch.Tensor:
        """Record ``m_k`` for this iteration and return the standardised ``Delta_k``."""
        states = (batch.obs - self.mean) / self.std
        self.history.append(
            knn_mean_reward(self.anchors, states, batch.rews, self.neighbours)
        )
        if len(self.history) <= self.horizon:
            return torch.zeros(len(self.anchors), device=self.anchors.device)
        delta = (self.history[-1] - self.history[0]) / self.horizon
        return standardise_clip(delta)

    def state(self) -> dict[str, Any]:
        return {"history": [h.cpu() for h in self.history]}

    def load_state(self, state: dict[str, Any]) -> None:
        self.history.clear()
        self.history.extend(h.to(self.anchors.device) for h in state["history"])


PROMISE_TARGETS = {"disc_reward": DiscRewardPromise}
