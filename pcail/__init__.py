"""PCAIL: Progressive Confidence-based Adversarial Imitation Learning.

``import pcail`` stays light: the heavy modules (torch, gymnasium, SB3, mujoco)
are imported by the submodules that need them, and the public API below is
imported on first use (docs/python-api.md):

- ``pcail.train(config, demos=..., env=..., out_dir=..., log=...)`` trains one
  method and returns a :class:`~pcail.api.TrainResult`;
- ``pcail.load_policy(run_dir)``, ``pcail.load_reward(run_dir)``,
  ``pcail.evaluate(run_dir)`` reuse a finished run;
- ``pcail.make_config``, ``pcail.TrainConfig``, ``pcail.from_arrays`` and
  ``pcail.from_trajectories`` build its inputs.

The lower-level entry point is :func:`pcail.training.run`.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.2.0"

_API = {
    "TrainResult": "pcail.api",
    "Policy": "pcail.api",
    "make_config": "pcail.api",
    "load_policy": "pcail.api",
    "load_reward": "pcail.api",
    "evaluate": "pcail.api",
    "random_return": "pcail.api",
    "TrainConfig": "pcail.config",
    "ConfigError": "pcail.config",
    "from_arrays": "pcail.data.schema",
    "from_trajectories": "pcail.data.schema",
}
__all__ = ["train", *_API]


def __getattr__(name: str) -> Any:
    if name == "train":  # the module pcail.train, callable as pcail.api.train
        return importlib.import_module("pcail.train")
    if name in _API:
        return getattr(importlib.import_module(_API[name]), name)
    raise AttributeError(f"module 'pcail' has no attribute {name!r}")
