"""Behavioural cloning (Eq. 2): maximum likelihood of the demonstrations.

The policy is the generator's own Gaussian MLP (3 x 64, the same SB3
``ActorCriticPolicy``), fit by minimising ``-mean log pi(a|s)`` over all
demonstrations with Adam; no environment interaction during training.
Observations are normalised with the demonstrations' mean and std, which the
evaluation env then uses unchanged.
"""

from __future__ import annotations

import numpy as np
import torch


class BCLearner:
    """Adam steps of negative log-likelihood on ``(obs, acts)`` minibatches."""

    def __init__(
        self,
        policy: torch.nn.Module,
        obs: torch.Tensor,
        acts: torch.Tensor,
        lr: float,
        batch_size: int,
        rng: np.random.Generator,
    ) -> None:
        self.policy, self.obs, self.acts = policy, obs, acts
        self.batch_size, self.rng = batch_size, rng
        self.opt = torch.optim.Adam(policy.parameters(), lr=lr)

    def step(self) -> float:
        idx = torch.as_tensor(
            self.rng.integers(0, len(self.obs), self.batch_size), device=self.obs.device
        )
        dist = self.policy.get_distribution(self.obs[idx])  # type: ignore[operator]
        nll = -dist.log_prob(self.acts[idx]).mean()
        self.opt.zero_grad()
        nll.backward()
        self.opt.step()
        return float(nll.item())
