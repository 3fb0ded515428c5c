"""WGAIL: weighted GAIL with weights from the discriminator and the policy.

Each demonstration gets ``w = (exp(-logit) * pi(a|s)) ** (1 / (1 + beta))``:
``exp(-logit) = (1 - D) / D`` estimates the ratio of demonstration to policy
density, so ``exp(-logit) * pi`` estimates the demonstrator's own density of
the action, high where the demonstrations agree with a good policy.
Weights are normalised to mean 1 over the demonstrations, recomputed every
``wgail_every`` iterations until ``wgail_until``, then frozen; before the first
recomputation all weights are 1 (plain GAIL). Loss::

    E_pi BCE(D, 1) + E_E[w BCE(D, 0)]

From the authors' public code: the weight formula with beta = 1 and the
recompute-then-freeze schedule. Differences: PPO, the shared 3 x 64 networks,
and the mean-1 normalisation done as ``N softmax(log w)`` for stability.

``assess/weight_ess`` is Kish's effective sample size of the weights as a
share of the demonstrations, ``(sum w)^2 / (N sum w^2)``: 1 while every
weight is 1, small when the expert side has narrowed to a few rows.
"""

from __future__ import annotations

import torch

from pcail.algorithms.base import AdversarialMethod, bce
from pcail.algorithms.demos import PolicyBatch


def effective_share(weight: torch.Tensor) -> float:
    """Kish's effective sample size over ``N``: ``(sum w)^2 / (N sum w^2)``."""
    w = weight.double()
    return float(w.sum() ** 2 / (len(w) * (w**2).sum()))


class WGAIL(AdversarialMethod):
    """GAIL with demonstration weights ``(exp(-logit) pi)^(1/(1+beta))``."""

    name = "wgail"

    weight: torch.Tensor

    def prepare(self) -> dict[str, float]:
        self.register_buffer(
            "weight", torch.ones(len(self.demos), device=self.demos.obs.device)
        )
        return {}

    @torch.no_grad()
    def compute_weights(self) -> torch.Tensor:
        d = self.demos
        log_w = torch.empty(len(d), device=d.obs.device)
        for start in range(0, len(d), 8192):
            sl = slice(start, start + 8192)
            logits = self.disc_logits(d.obs[sl], d.acts[sl])
            log_pi = self.ctx.policy_log_prob(d.obs[sl], d.acts[sl])
            log_w[sl] = (-logits + log_pi) / (1.0 + self.params.wgail_beta)
        return len(d) * torch.softmax(log_w, 0)

    def before_disc_update(
        self, batch: PolicyBatch, progress: float | None
    ) -> dict[str, float]:
        k, p = self.iteration, self.params
        if 0 < k <= p.wgail_until and k % p.wgail_every == 0:
            self.weight = self.compute_weights()
        return {
            "assess/weight_max": float(self.weight.max()),
            "assess/weight_ess": effective_share(self.weight),
        }

    def disc_loss(
        self, pol_logits: torch.Tensor, exp_logits: torch.Tensor, exp_idx: torch.Tensor
    ) -> torch.Tensor:
        return (
            bce(pol_logits, 1.0).mean()
            + (self.weight[exp_idx] * bce(exp_logits, 0.0)).mean()
        )
