"""Networks shared by every method: 3 x 64 MLPs (paper, Sec. V-A) and fixed
input normalisation."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn

HIDDEN = (64, 64, 64)


def mlp(in_dim: int, out_dim: int, hidden: Sequence[int] = HIDDEN) -> nn.Sequential:
    """``in_dim -> hidden... -> out_dim`` with tanh activations."""
    layers: list[nn.Module] = []
    for width in hidden:
        layers += [nn.Linear(in_dim, width), nn.Tanh()]
        in_dim = width
    layers.append(nn.Linear(in_dim, out_dim))
    return nn.Sequential(*layers)


class FixedNormalizer(nn.Module):
    """``(x - mean) / std`` with statistics fixed at construction.

    The discriminator's inputs are normalised with the demonstration set's
    mean and std (docs/algorithms.md); std is floored at 1e-3 so constant
    columns stay finite. An indicator column (every value 0 or 1, such as the
    absorbing-state flag of pcail.trainer.absorbing) passes through as it is
    (mean 0, std 1), so that a flag the demonstrations never raise does not
    become an input of 1000.
    """

    mean: torch.Tensor
    std: torch.Tensor

    def __init__(self, data: torch.Tensor) -> None:
        super().__init__()
        indicator = ((data == 0) | (data == 1)).all(0)
        mean = torch.where(indicator, 0.0, data.mean(0))
        std = torch.where(indicator, 1.0, data.std(0).clamp_min(1e-3))
        self.register_buffer("mean", mean)
        self.register_buffer("std", std)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return (x - self.mean) / self.std
