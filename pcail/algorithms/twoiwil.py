"""2IWIL: two-step importance-weighted imitation learning (Wu et al., 2019).

Step 1: the semi-supervised confidence ``c`` of every demonstration
(:mod:`pcail.algorithms.confidence`). Step 2, weighted GAIL::

    E_pi BCE(D, 1) + E_E[(c / mean c) BCE(D, 0)]

From the authors' public code: the weighting by ``c / mean c`` and the
classifier's risk. Differences: PPO instead of TRPO, float32, the shared
3 x 64 networks, minibatches sampled uniformly with the weight in the loss.
"""

from __future__ import annotations

import torch

from pcail.algorithms.base import AdversarialMethod, bce
from pcail.algorithms.confidence import estimate_confidence


class TwoIWIL(AdversarialMethod):
    """Weighted GAIL with semi-supervised confidence weights."""

    name = "2iwil"

    conf: torch.Tensor
    weight: torch.Tensor

    def prepare(self) -> dict[str, float]:
        conf = estimate_confidence(
            self.demos,
            self.ctx.label_fraction,
            self.params.classifier_steps,
            self.params.disc_lr,
            self.ctx.rng,
        )
        self.register_buffer("conf", conf)
        self.register_buffer("weight", conf / conf.mean().clamp_min(1e-8))
        return {"assess/conf_mean": float(conf.mean())}

    def disc_loss(
        self, pol_logits: torch.Tensor, exp_logits: torch.Tensor, exp_idx: torch.Tensor
    ) -> torch.Tensor:
        w = self.weight[exp_idx]
        return bce(pol_logits, 1.0).mean() + (w * bce(exp_logits, 0.0)).mean()
