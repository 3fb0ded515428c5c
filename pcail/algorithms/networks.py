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
    mean and std (ALGORITHMS.md); std is floored at 1e-3 so constant columns
    stay finite.
    """

    mean: torch.Tensor
    std: torch.Tensor

    def __init__(self, data: torch.Tensor) -> None:
        super().__init__()
        self.register_buffer("mean", data.mean(0))
        self.register_buffer("std", data.std(0).clamp_min(1e-3))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return (x - self.mean) / self.std
