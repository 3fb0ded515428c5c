"""Episodes to replay: one shape for rollout recordings and dataset trajectories.

An :class:`Episode` has one *frame* per recorded simulator state: ``states``
holds ``qpos`` (and ``qvel``) rows for MuJoCo and Pendulum (``qpos = [theta]``)
or ``pose`` rows ``(x, y, heading)`` for the USV, whose lake comes from
``layout``. Step ``t`` is the action taken in frame ``t``; its per-step values
(``series``: true reward ``rews``, and where present ``learned_rews``,
``confidence``, ``promise``) have at most one entry per frame. A rollout
recording has one frame more than steps (the reset state is frame 0); a
dataset trajectory has one frame per step (the state each action was taken
in).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

from pcail.data.dataset import Dataset
from pcail.replay.task_scenes import PENDULUM_ID, ReplayError, task_kind

SERIES = ("rews", "learned_rews", "confidence", "promise")
"""Per-step values an episode may carry, in the order they are shown."""


@dataclasses.dataclass(frozen=True, eq=False)
class Episode:
    """One replayable episode (see module docstring)."""

    env_id: str
    states: Mapping[str, np.ndarray]
    """``qpos``/``qvel`` or ``pose``, one row per frame."""
    series: Mapping[str, np.ndarray] = dataclasses.field(default_factory=dict)
    """Per-step values by name (a subset of :data:`SERIES`)."""
    layout: Mapping[str, Any] | None = None
    """The USV lake (:meth:`pcail.envs.usv.layout.Layout.to_dict`)."""
    info: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    """Scalars shown with the replay (iteration, return, trajectory...)."""

    def __post_init__(self) -> None:
        kind = task_kind(self.env_id)
        need = "pose" if kind == "usv" else "qpos"
        if need not in self.states:
            raise ReplayError(f"states: a {self.env_id} replay needs {need!r}")
        states = {
            k: np.asarray(v, dtype=np.float64).reshape(len(v), -1)
            for k, v in self.states.items()
        }
        n = len(states[need])
        if n == 0 or any(len(v) != n for v in states.values()):
            raise ReplayError("states: need the same number (>= 1) of rows each")
        if kind == "usv" and (states["pose"].shape[1] != 3 or self.layout is None):
            raise ReplayError("a USV replay needs (x, y, heading) poses and a layout")
        series = {}
        for key, values in self.series.items():
            arr = np.asarray(values, dtype=np.float64).reshape(-1)
            if len(arr) > n:
                raise ReplayError(f"series {key!r}: {len(arr)} steps for {n} frames")
            series[key] = arr
        object.__setattr__(self, "states", states)
        object.__setattr__(self, "series", series)

    @property
    def n_frames(self) -> int:
        """Number of recorded states."""
        return len(next(iter(self.states.values())))


def _scalars(values: Mapping[str, Any]) -> dict[str, Any]:
    out = {}
    for key, value in values.items():
        if isinstance(value, np.generic):
            value = value.item()
        if isinstance(value, bool | int | float | str):
            out[str(key)] = value
    return out


def from_recording(recording: Mapping[str, Any]) -> Episode:
    """An episode from a rollout recording (:mod:`pcail.recording_files`).

    Accepts the dict of :func:`pcail.recording_files.load_recording` or its JSON
    form (lists instead of arrays), as the run service stores it.
    """
    reset_info = recording.get("reset_info") or {}
    return Episode(
        env_id=str(recording["env_id"]),
        states=dict(recording.get("states") or {}),
        series={k: recording[k] for k in SERIES if recording.get(k) is not None},
        layout=reset_info.get("layout"),
        info=_scalars(recording),
    )


def from_trajectory(
    dataset: Dataset, index: int, *, with_confidence: bool = False
) -> Episode:
    """An episode from trajectory ``index`` of a dataset.

    Args:
        dataset: Demonstrations with ``qpos`` (USV: the pose; Pendulum: the
            angle, else taken from the observation's cos and sin).
        index: Trajectory number.
        with_confidence: Include the ground-truth per-step confidence (off by
            default: it is for simulating labels, not for labelers' eyes).

    Raises:
        ReplayError: If the trajectory does not exist or has no states.
    """
    if not 0 <= index < dataset.n_trajectories:
        raise ReplayError(
            f"trajectory {index}: the dataset has {dataset.n_trajectories}"
        )
    rows = slice(int(dataset.episode_starts[index]), int(dataset.episode_ends[index]))
    meta = dict(dataset.traj_meta[index]) if dataset.traj_meta else {}
    states: dict[str, np.ndarray] = {}
    if dataset.qpos is not None:
        key = "pose" if task_kind(dataset.env_id) == "usv" else "qpos"
        states[key] = dataset.qpos[rows]
        if dataset.qvel is not None and key == "qpos":
            states["qvel"] = dataset.qvel[rows]
    elif dataset.env_id == PENDULUM_ID:
        obs = dataset.obs[rows]
        states["qpos"] = np.arctan2(obs[:, 1:2], obs[:, 0:1])
    else:
        raise ReplayError("the dataset has no qpos to replay")
    series = {"rews": dataset.rews[rows]} if dataset.rews is not None else {}
    if with_confidence and dataset.confidence is not None:
        conf = np.asarray(dataset.confidence).reshape(len(dataset), -1)
        series["confidence"] = conf[rows, 0]
    return Episode(
        env_id=dataset.env_id,
        states=states,
        series=series,
        layout=meta.get("layout"),
        info={"trajectory": index, **_scalars(meta)},
    )


def as_episode(source: Episode | Mapping[str, Any]) -> Episode:
    """An :class:`Episode` as is, or one from a recording."""
    return source if isinstance(source, Episode) else from_recording(source)
