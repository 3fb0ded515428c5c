"""Rollout recording files: one ``.npz`` per recorded episode, saved and loaded.

A recording is a dict with scalar fields (``env_id``, ``iteration``,
``timesteps``, ``return``, ``length``, ``seed``), per-step arrays (``acts``,
``rews``) and the simulator states ``states`` (``qpos``/``qvel`` for MuJoCo,
``pose`` for the USV, one row per step plus the reset state), and
``reset_info`` (the USV layout). Adversarial runs add, per step, the
learned reward ``learned_rews`` and, for PCAIL, the assessor's
``confidence`` and ``promise`` of the policy's own state-action pairs, and
``demo_confidence``/``demo_promise`` of (at most 4096, evenly spaced)
demonstration samples at that iteration.
Arrays are stored as ``state_<key>`` and under their names (:data:`ARRAYS`);
everything else as JSON in ``meta``.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

ARRAYS = (
    "obs",
    "acts",
    "rews",
    "learned_rews",
    "confidence",
    "promise",
    "demo_confidence",
    "demo_promise",
)
"""Per-step arrays stored as such (the rest of a recording goes to ``meta``)."""


def _jsonable(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    return value


def save_recording(path: str | Path, recording: Mapping[str, Any]) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    arrays = {
        f"state_{k}": np.asarray(v) for k, v in recording.get("states", {}).items()
    }
    for key in ARRAYS:
        if key in recording:
            arrays[key] = np.asarray(recording[key])
    meta = {
        k: _jsonable(v) for k, v in recording.items() if k not in ("states", *ARRAYS)
    }
    with path.open("wb") as fh:
        np.savez_compressed(fh, meta=np.array(json.dumps(meta)), **arrays)  # type: ignore[arg-type]
    return path


def load_recording(path: str | Path) -> dict[str, Any]:
    with np.load(Path(path), allow_pickle=False) as npz:
        out: dict[str, Any] = json.loads(str(npz["meta"]))
        out["states"] = {k[6:]: npz[k] for k in npz.files if k.startswith("state_")}
        for key in ARRAYS:
            if key in npz.files:
                out[key] = npz[key]
    return out
