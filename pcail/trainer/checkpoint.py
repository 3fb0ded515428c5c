"""Checkpoints: everything a run needs to continue where it stopped.

A checkpoint is a folder ``out_dir/checkpoints/latest`` with ``ppo.zip``
(policy, value net and their optimiser), ``vecnormalize.pkl`` (observation
and reward statistics) and ``state.pt`` (method modules and optimisers,
scheduler and promise histories, trainer counters, evaluation history and
every RNG state). It is written to a temporary folder and renamed, so an
interrupted write never replaces a good checkpoint.
"""

from __future__ import annotations

import random
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecNormalize


def checkpoint_dir(out_dir: Path) -> Path:
    return out_dir / "checkpoints" / "latest"


def rng_state(rng: np.random.Generator) -> dict[str, Any]:
    return {
        "numpy": rng.bit_generator.state,
        "torch": torch.get_rng_state(),
        "python": random.getstate(),
    }


def restore_rng(rng: np.random.Generator, state: dict[str, Any]) -> None:
    rng.bit_generator.state = state["numpy"]
    torch.set_rng_state(state["torch"])
    random.setstate(state["python"])


def save_checkpoint(
    out_dir: Path, model: PPO, venv: VecNormalize, state: dict[str, Any]
) -> Path:
    final = checkpoint_dir(out_dir)
    tmp = final.with_name("tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    model.save(tmp / "ppo.zip")
    venv.save(str(tmp / "vecnormalize.pkl"))
    torch.save(state, tmp / "state.pt")
    old = final.with_name("old")
    if final.exists():
        final.rename(old)
    tmp.rename(final)
    shutil.rmtree(old, ignore_errors=True)
    return final


def load_state(out_dir: Path) -> dict[str, Any] | None:
    path = checkpoint_dir(out_dir) / "state.pt"
    if not path.exists():
        return None
    return torch.load(path, weights_only=False)
