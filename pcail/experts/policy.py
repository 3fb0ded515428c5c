"""A numpy-only runner for exported expert policies.

An export is one ``.npz`` file: the actor's layers ``w0, b0, w1, b1, ...``
(the last layer gives the action mean), the observation-normalisation
statistics of SB3's VecNormalize (``obs_mean``, ``obs_var``, ``clip_obs``,
``epsilon``), the action bounds and the hidden activation. Actions are
deterministic: the Gaussian mean, clipped to the action space, exactly as
SB3's ``predict(obs, deterministic=True)`` does for PPO.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

WEIGHTS_DIR = Path(__file__).resolve().parent / "weights"
"""Where the committed experts live (one folder per task id)."""
EXPERTS_JSON = WEIGHTS_DIR / "experts.json"
"""Training record and measured returns of every committed expert."""

_ACTIVATIONS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "tanh": np.tanh,
    "relu": lambda x: np.maximum(x, 0.0),
}


def weights_dir(env_id: str) -> Path:
    """The folder holding one task's committed weights."""
    return WEIGHTS_DIR / env_id.replace("/", "_")


def load_records() -> dict[str, dict]:
    """The contents of ``experts.json`` (empty when nothing is committed)."""
    if not EXPERTS_JSON.is_file():
        return {}
    return json.loads(EXPERTS_JSON.read_text())


class ExpertPolicy:
    """A deterministic MLP policy with input normalisation.

    Args:
        layers: ``(weight, bias)`` per layer, weight shaped ``(out, in)``.
        activation: hidden activation name, ``"tanh"`` or ``"relu"``.
        obs_mean: running mean of observations.
        obs_var: running variance of observations.
        clip_obs: bound of normalised observations.
        epsilon: added to the variance before the square root.
        act_low: lower action bound.
        act_high: upper action bound.
    """

    def __init__(
        self,
        layers: list[tuple[np.ndarray, np.ndarray]],
        activation: str,
        obs_mean: np.ndarray,
        obs_var: np.ndarray,
        clip_obs: float,
        epsilon: float,
        act_low: np.ndarray,
        act_high: np.ndarray,
    ) -> None:
        self.layers = [(np.asarray(w), np.asarray(b)) for w, b in layers]
        self.activation = activation
        self._act_fn = _ACTIVATIONS[activation]
        self.obs_mean = np.asarray(obs_mean, dtype=np.float64)
        self.obs_std = np.sqrt(np.asarray(obs_var, dtype=np.float64) + epsilon)
        self.obs_var = np.asarray(obs_var, dtype=np.float64)
        self.clip_obs = float(clip_obs)
        self.epsilon = float(epsilon)
        self.act_low = np.asarray(act_low, dtype=np.float32)
        self.act_high = np.asarray(act_high, dtype=np.float32)

    @property
    def obs_dim(self) -> int:
        return int(self.layers[0][0].shape[1])

    @property
    def act_dim(self) -> int:
        return int(self.layers[-1][0].shape[0])

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Deterministic action(s) for one observation or a batch."""
        x = np.clip((obs - self.obs_mean) / self.obs_std, -self.clip_obs, self.clip_obs)
        for w, b in self.layers[:-1]:
            x = self._act_fn(x @ w.T + b)
        w, b = self.layers[-1]
        mean = (x @ w.T + b).astype(np.float32)
        return np.clip(mean, self.act_low, self.act_high)

    def save(self, path: str | Path) -> Path:
        """Write the policy as one compressed ``.npz`` export."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays: dict[str, Any] = {
            "activation": np.array(self.activation),
            "obs_mean": self.obs_mean,
            "obs_var": self.obs_var,
            "clip_obs": np.array(self.clip_obs),
            "epsilon": np.array(self.epsilon),
            "act_low": self.act_low,
            "act_high": self.act_high,
        }
        for i, (w, b) in enumerate(self.layers):
            arrays[f"w{i}"] = w.astype(np.float32)
            arrays[f"b{i}"] = b.astype(np.float32)
        with path.open("wb") as fh:
            np.savez_compressed(fh, **arrays)
        return path

    @classmethod
    def from_file(cls, path: str | Path) -> ExpertPolicy:
        """Read an export written by :meth:`save`."""
        with np.load(Path(path), allow_pickle=False) as npz:
            n_layers = sum(1 for k in npz.files if k.startswith("w"))
            return cls(
                layers=[(npz[f"w{i}"], npz[f"b{i}"]) for i in range(n_layers)],
                activation=str(npz["activation"]),
                obs_mean=npz["obs_mean"],
                obs_var=npz["obs_var"],
                clip_obs=float(npz["clip_obs"]),
                epsilon=float(npz["epsilon"]),
                act_low=npz["act_low"],
                act_high=npz["act_high"],
            )

    @classmethod
    def load(cls, env_id: str, checkpoint: str | None = None) -> ExpertPolicy:
        """A committed policy of a task: its expert or one named checkpoint.

        Args:
            env_id: task id, e.g. ``"Hopper-v5"``.
            checkpoint: file stem under the task's weights folder (the names
                are listed in ``experts.json``); None loads the expert.

        Raises:
            FileNotFoundError: no such weights are committed.
        """
        if checkpoint is None:
            record = load_records().get(env_id)
            if record is None:
                raise FileNotFoundError(f"no expert for {env_id} in {EXPERTS_JSON}")
            checkpoint = record["expert"]
        path = weights_dir(env_id) / f"{checkpoint}.npz"
        if not path.is_file():
            raise FileNotFoundError(f"no committed weights {path}")
        return cls.from_file(path)
