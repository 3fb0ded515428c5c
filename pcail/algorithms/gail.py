"""GAIL (Ho & Ermon, 2016) in the project's convention.

Loss: ``E_pi BCE(D, 1) + E_E BCE(D, 0)``, reward ``-log D``. Every
demonstration counts as expert, whatever its quality: the baseline that
imperfect demonstrations hurt.
"""

from __future__ import annotations

import torch

from pcail.algorithms.base import AdversarialMethod, bce


class GAIL(AdversarialMethod):
    """``E_pi BCE(D, 1) + E_E BCE(D, 0)``."""

    name = "gail"

    def disc_loss(
        self, pol_logits: torch.Tensor, exp_logits: torch.Tensor, exp_idx: torch.Tensor
    ) -> torch.Tensor:
        return bce(pol_logits, 1.0).mean() + bce(exp_logits, 0.0).mean()
