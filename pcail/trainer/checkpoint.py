"""Checkpoints: everything a run needs to continue where it stopped.

A checkpoint is a folder ``out_dir/checkpoints/latest`` with ``ppo.zip``
(policy, value net and their optimiser), ``vecnormalize.pkl`` (observation
and reward statistics) and ``state.pt`` (method modules and optimisers,
scheduler and promise histories, trainer counters, evaluation history and
every RNG state). It is written to a temporary folder ``tmp`` and swapped in
(``latest`` -> ``old``, ``tmp`` -> ``latest``); a process killed between the
two renames leaves only ``old``, which :func:`load_state` puts back, so an
interrupted write never loses the last good checkpoint.
"""

from __future__ import annotations

import random
import shutil
from collections.abc import Callable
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


def write_checkpoint(out_dir: Path, write: Callable[[Path], None]) -> Path:
    """Let ``write`` fill a fresh folder, then swap it in as ``latest``."""
    final = checkpoint_dir(out_dir)
    tmp = final.with_name("tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    write(tmp)
    old = final.with_name("old")
    shutil.rmtree(old, ignore_errors=True)  # a swap killed before its clean-up
    if final.exists():
        final.rename(old)
    tmp.rename(final)
    shutil.rmtree(old, ignore_errors=True)
    return final


def save_checkpoint(
    out_dir: Path, model: PPO, venv: VecNormalize, state: dict[str, Any]
) -> Path:
    def write(folder: Path) -> None:
        model.save(folder / "ppo.zip")
        venv.save(str(folder / "vecnormalize.pkl"))
        torch.save(state, folder / "state.pt")

    return write_checkpoint(out_dir, write)


def load_state(out_dir: Path) -> dict[str, Any] | None:
    """The last good checkpoint's state, or ``None`` when there is none."""
    final = checkpoint_dir(out_dir)
    old = final.with_name("old")
    if not final.exists() and (old / "state.pt").exists():
        old.rename(final)  # a swap interrupted between its two renames
    path = final / "state.pt"
    if not path.exists():
        return None
    return torch.load(path, weights_only=False)
