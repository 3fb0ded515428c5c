"""Node poses per frame: what a replay scene shows at frame ``t``.

A replay scene has one node per moving part, named ``<prefix>/<part>``
(prefix :data:`MAIN`, or :data:`GHOST` for an overlaid episode):

- MuJoCo: one node per moving body with visible geoms (``/main/torso``...),
  posed by setting ``qpos``/``qvel`` and running ``mj_forward`` (body
  ``xpos``/``xquat``);
- Pendulum: ``/main/arm``, the rod turned by ``-theta`` about the y axis at
  the pivot, so the bob is at ``pivot + (-sin theta, 0, cos theta)`` (upright
  at ``theta = 0``, counter-clockwise seen from -y, as gymnasium draws it);
- USV: ``/main/boat`` at ``(x, y, 0)`` turned by the heading about z.

Positions are metres in the world frame (z up), orientations unit
quaternions ``(w, x, y, z)``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from typing import Any

import mujoco
import numpy as np
from mjviser.conversions import get_body_name, is_fixed_body

from pcail.replay.episode import Episode, as_episode
from pcail.replay.task_scenes import mujoco_model, task_kind

MAIN = "/main"
"""Node prefix of the replayed episode."""
GHOST = "/ghost"
"""Node prefix of an overlaid second episode."""
VISIBLE_GEOM_GROUPS = 3
"""Geom groups 0-2 are drawn (MuJoCo's and mjviser's default)."""
PIVOT_HEIGHT = 1.3
"""Height of the Pendulum's pivot in m (the rod is 1 m long)."""
PENDULUM_LENGTH = 1.0

Pose = tuple[np.ndarray, np.ndarray]
"""``(position (3,), wxyz (4,))``."""


@dataclasses.dataclass(frozen=True)
class BodyNode:
    """A moving MuJoCo body with the geoms drawn for it."""

    body_id: int
    name: str
    geom_ids: tuple[int, ...]


def body_nodes(model: mujoco.MjModel) -> list[BodyNode]:
    """Moving bodies with visible geoms, in body order (the root body first)."""
    geoms: dict[int, list[int]] = {}
    for g in range(model.ngeom):
        if model.geom_rgba[g, 3] > 0 and model.geom_group[g] < VISIBLE_GEOM_GROUPS:
            geoms.setdefault(int(model.geom_bodyid[g]), []).append(g)
    return [
        BodyNode(b, get_body_name(model, b), tuple(geoms[b]))
        for b in range(1, model.nbody)
        if b in geoms and not is_fixed_body(model, b)
    ]


class MujocoPoser:
    """Body poses of one MuJoCo task from its state (one ``MjData`` of its own)."""

    def __init__(self, env_id: str, prefix: str = MAIN) -> None:
        self.model = mujoco_model(env_id)
        self.data = mujoco.MjData(self.model)
        self.nodes = body_nodes(self.model)
        self.prefix = prefix

    def __call__(self, qpos: np.ndarray, qvel: np.ndarray | None) -> dict[str, Pose]:
        """Set the state, run ``mj_forward``, read every node's body pose."""
        self.data.qpos[:] = qpos
        self.data.qvel[:] = 0.0 if qvel is None else qvel
        mujoco.mj_forward(self.model, self.data)
        return {
            f"{self.prefix}/{n.name}": (
                self.data.xpos[n.body_id].copy(),
                self.data.xquat[n.body_id].copy(),
            )
            for n in self.nodes
        }


def pendulum_pose(theta: float) -> Pose:
    """Pose of the Pendulum's arm frame (see module docstring)."""
    half = -0.5 * float(theta)
    return (
        np.array([0.0, 0.0, PIVOT_HEIGHT]),
        np.array([np.cos(half), 0.0, np.sin(half), 0.0]),
    )


def boat_pose(pose: np.ndarray) -> Pose:
    """Pose of the boat frame from ``(x, y, heading)``."""
    x, y, heading = (float(v) for v in pose)
    return (
        np.array([x, y, 0.0]),
        np.array([np.cos(heading / 2), 0.0, 0.0, np.sin(heading / 2)]),
    )


def episode_poser(
    episode: Episode, prefix: str = MAIN
) -> Callable[[int], dict[str, Pose]]:
    """A function from frame number to that frame's node poses."""
    kind = task_kind(episode.env_id)
    if kind == "usv":
        poses = episode.states["pose"]
        return lambda t: {f"{prefix}/boat": boat_pose(poses[t])}
    qpos = episode.states["qpos"]
    if kind == "pendulum":
        return lambda t: {f"{prefix}/arm": pendulum_pose(qpos[t, 0])}
    poser = MujocoPoser(episode.env_id, prefix)
    qvel = episode.states.get("qvel")
    return lambda t: poser(qpos[t], None if qvel is None else qvel[t])


def frame_poses(
    recording: Episode | Mapping[str, Any], t: int, prefix: str = MAIN
) -> dict[str, Pose]:
    """Node poses at frame ``t`` of a recording or :class:`Episode`.

    Raises:
        IndexError: If the episode has no frame ``t``.
    """
    episode = as_episode(recording)
    if not 0 <= t < episode.n_frames:
        raise IndexError(f"frame {t}: the episode has {episode.n_frames}")
    return episode_poser(episode, prefix)(t)


def focus_node(episode: Episode, prefix: str = MAIN) -> str | None:
    """The node a following camera keeps in view (none for the fixed Pendulum)."""
    kind = task_kind(episode.env_id)
    if kind == "usv":
        return f"{prefix}/boat"
    if kind == "pendulum":
        return None
    return f"{prefix}/{body_nodes(mujoco_model(episode.env_id))[0].name}"
