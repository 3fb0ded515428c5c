"""IC-GAIL: imitation with confidence (Wu et al., 2019), without a classifier.

With ``c`` the labels on ``D_L`` and ``Z = max(mean_L c, z_min)``::

    Z E_pi BCE(D, 1) + (1 - Z) / (1 - mean_L c) E_L[(1 - c) BCE(D, 1)]
        + E_U BCE(D, 0)

The policy side is a mixture: the policy plus the non-optimal part of the
labeled data, so that D learns the optimal part of the unlabeled data.
From the authors' public code: the mixture weights and the floor 0.7 of Z.
Differences: PPO instead of TRPO, the shared 3 x 64 networks.
"""

from __future__ import annotations

import torch

from pcail.algorithms.base import AdversarialMethod, MethodError, bce


class ICGAIL(AdversarialMethod):
    """Confidence on the labeled set enters the discriminator directly."""

    name = "icgail"

    def prepare(self) -> dict[str, float]:
        if len(self.demos.unlabeled) == 0:
            raise MethodError(
                "icgail needs unlabeled demonstrations: label_fraction < 1"
            )
        self.mean_conf_l = float(self.demos.labels[self.demos.labeled].mean())
        self.z = max(self.mean_conf_l, self.params.icgail_z_min)
        return {"assess/conf_mean": self.mean_conf_l}

    def sample_expert(self, n: int) -> torch.Tensor:
        # The expert side of the loss is the unlabeled set; the labeled set
        # joins the policy side (see disc_loss).
        return self.demos.sample(n, self.ctx.rng, among=self.demos.unlabeled)

    def disc_loss(
        self, pol_logits: torch.Tensor, exp_logits: torch.Tensor, exp_idx: torch.Tensor
    ) -> torch.Tensor:
        lab = self.demos.sample(len(exp_idx), self.ctx.rng, among=self.demos.labeled)
        c_l = self.demos.labels[lab]
        lab_term = ((1 - c_l) * bce(self.expert_logits(lab), 1.0)).mean()
        mix = (1 - self.z) / max(1 - self.mean_conf_l, 1e-6)
        return (
            self.z * bce(pol_logits, 1.0).mean()
            + mix * lab_term
            + bce(exp_logits, 0.0).mean()
        )

    def extra_state(self) -> dict[str, float]:
        return {"mean_conf_l": self.mean_conf_l, "z": self.z}

    def load_extra_state(self, state: dict) -> None:
        self.mean_conf_l, self.z = state["mean_conf_l"], state["z"]
