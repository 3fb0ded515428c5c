"""AIRL: adversarial inverse reinforcement learning (Fu et al., 2018).

The discriminator is structured around a shaped reward
``f(s, a, s') = g(s, a) + gamma (1 - done) h(s') - h(s)`` and the policy's
log-probability. In the project's convention (D near 1 = policy-like)::

    D = pi(a|s) / (exp(f) + pi(a|s)) = sigmoid(log pi(a|s) - f)

so ``logit = log pi - f``; loss ``E_pi BCE(D, 1) + E_E BCE(D, 0)`` and the
generator's reward ``-log D`` like every method. ``log pi`` comes from the
current policy, without gradient. Needs next states: a dataset of bare
state-action pairs is refused, and demonstration rows whose next state is
unknown (the last step of an in-order file) are left out.
"""

from __future__ import annotations

import torch

from pcail.algorithms.base import AdversarialMethod, bce
from pcail.algorithms.networks import FixedNormalizer, mlp


class AIRL(AdversarialMethod):
    """``logit = log pi(a|s) - (g(s, a) + gamma h(s') - h(s))``."""

    name = "airl"

    def build_discriminator(self, obs_dim: int, act_dim: int) -> None:
        self.g = mlp(obs_dim + act_dim, 1)
        self.h = mlp(obs_dim, 1)
        self.obs_norm = FixedNormalizer(self.demos.obs)
        assert self.demos.next_obs is not None
        self.usable = torch.nonzero(torch.isfinite(self.demos.next_obs).all(1)).squeeze(
            1
        )

    def disc_parameters(self) -> list[torch.nn.Parameter]:
        return [*self.g.parameters(), *self.h.parameters()]

    def shaped_reward(
        self,
        obs: torch.Tensor,
        acts: torch.Tensor,
        next_obs: torch.Tensor,
        dones: torch.Tensor,
    ) -> torch.Tensor:
        g = self.g(self.input_norm(torch.cat([obs, acts], 1))).squeeze(1)
        h = self.h(self.obs_norm(obs)).squeeze(1)
        h_next = self.h(self.obs_norm(next_obs)).squeeze(1)
        return g + self.ctx.gamma * (1.0 - dones) * h_next - h

    def disc_logits(
        self,
        obs: torch.Tensor,
        acts: torch.Tensor,
        next_obs: torch.Tensor | None = None,
        dones: torch.Tensor | None = None,
    ) -> torch.Tensor:
        assert next_obs is not None and dones is not None
        f = self.shaped_reward(obs, acts, next_obs, dones)
        return self.ctx.policy_log_prob(obs, acts) - f

    def sample_expert(self, n: int) -> torch.Tensor:
        return self.demos.sample(n, self.ctx.rng, among=self.usable)

    def disc_loss(
        self, pol_logits: torch.Tensor, exp_logits: torch.Tensor, exp_idx: torch.Tensor
    ) -> torch.Tensor:
        return bce(pol_logits, 1.0).mean() + bce(exp_logits, 0.0).mean()
