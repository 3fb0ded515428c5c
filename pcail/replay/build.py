"""Episodes to viser scene recordings (``.viser`` files).

:func:`build_replay` draws the scene of an episode (and optionally a ghost:
a second episode of the same task overlaid, e.g. a demonstration beside a
policy's episode) into a private viser server bound to 127.0.0.1 that no
client ever joins, records it with viser's scene serializer, then sets every
frame's node poses (:mod:`pcail.replay.poses`) one frame period apart. The
result is the file viser's client plays with ``?playbackPath=``: frame ``t``
is shown from time ``t * dt`` (``dt`` the task's control period) until
``(t + 1) * dt``, and the recording lasts ``n_frames * dt``. When the two
episodes differ in length the shorter one holds its last frame.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import rich
import viser

from pcail.replay.draw_mujoco import draw_mujoco
from pcail.replay.draw_pendulum import draw_pendulum
from pcail.replay.draw_usv import BoatTrack, draw_boat, draw_lake
from pcail.replay.episode import Episode, as_episode
from pcail.replay.poses import (
    GHOST,
    MAIN,
    PIVOT_HEIGHT,
    episode_poser,
    focus_node,
)
from pcail.replay.style import GHOST_TRAIL, MAIN_TRAIL
from pcail.replay.task_scenes import ReplayError, frame_period, task_kind

Source = Episode | Mapping[str, Any]
"""An :class:`~pcail.replay.episode.Episode` or a rollout recording."""


@contextlib.contextmanager
def _private_server() -> Iterator[viser.ViserServer]:
    console = rich.get_console()
    quiet, console.quiet = console.quiet, True  # viser prints a banner per server
    try:
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    finally:
        console.quiet = quiet
    try:
        yield server
    finally:
        console.quiet = True
        try:
            server.stop()
        finally:
            console.quiet = quiet


class _Layer:
    """One episode's nodes in the scene and how to show each of its frames."""

    def __init__(
        self, scene: viser.SceneApi, episode: Episode, prefix: str, *, beams: bool
    ) -> None:
        ghost = prefix == GHOST
        kind = task_kind(episode.env_id)
        self.extras: list[BoatTrack] = []
        if kind == "mujoco":
            self.handles = draw_mujoco(scene, episode.env_id, prefix, ghost=ghost)
        elif kind == "pendulum":
            self.handles = draw_pendulum(scene, prefix, ghost=ghost)
        else:
            assert episode.layout is not None
            if not ghost:
                draw_lake(scene, episode.layout)
            color = GHOST_TRAIL if ghost else MAIN_TRAIL
            self.handles = draw_boat(scene, prefix, color, ghost=ghost)
            self.extras.append(
                BoatTrack(
                    scene,
                    prefix,
                    episode.states["pose"],
                    episode.layout,
                    color,
                    beams=beams and not ghost,
                )
            )
        self.poser = episode_poser(episode, prefix)
        self.n_frames = episode.n_frames

    def show(self, t: int) -> None:
        t = min(t, self.n_frames - 1)
        for name, (position, wxyz) in self.poser(t).items():
            handle = self.handles[name]
            handle.position = position
            handle.wxyz = wxyz
        for extra in self.extras:
            extra.show(t)


def _initial_camera(server: viser.ViserServer, episode: Episode) -> None:
    kind = task_kind(episode.env_id)
    if kind == "usv":
        assert episode.layout is not None
        size = float(episode.layout.get("half_size", 100.0))
        look_at, offset = np.zeros(3), np.array([0.0, -1.15 * size, 1.0 * size])
    elif kind == "pendulum":
        look_at = np.array([0.0, 0.0, PIVOT_HEIGHT - 0.3])
        offset = np.array([0.0, -3.5, 0.6])
    else:
        node = focus_node(episode)
        assert node is not None
        look_at = episode_poser(episode)(0)[node][0]
        offset = np.array([0.3, -1.0, 0.3]) * camera_distance(episode)
    server.initial_camera.look_at = look_at
    server.initial_camera.position = look_at + offset


def camera_distance(episode: Episode) -> float:
    """How far a camera stands from the focus node to see the whole body or boat."""
    if task_kind(episode.env_id) == "usv":
        return 30.0
    if task_kind(episode.env_id) == "pendulum":
        return 3.5
    poses = episode_poser(episode)(0)
    points = np.array([p for p, _ in poses.values()])
    spread = float(np.max(np.linalg.norm(points - points[0], axis=1)))
    return 1.4 * spread + 1.2


def build_replay(
    recording: Source, *, ghost: Source | None = None, beams: bool = True
) -> bytes:
    """The viser scene recording of an episode (see module docstring).

    Args:
        recording: The episode (a rollout recording or an Episode).
        ghost: A second episode of the same task drawn translucent over it.
        beams: Draw the USV's range-finder beams.

    Returns:
        The bytes of a ``.viser`` file.

    Raises:
        ReplayError: If the episodes cannot be replayed or differ in task.
    """
    main = as_episode(recording)
    other = None if ghost is None else as_episode(ghost)
    if other is not None and other.env_id != main.env_id:
        raise ReplayError(
            f"ghost: a {other.env_id} episode cannot overlay a {main.env_id} one"
        )
    dt = frame_period(main.env_id)
    n_frames = max(main.n_frames, other.n_frames if other else 0)
    with _private_server() as server:
        serializer = server.get_scene_serializer()
        # Shadow maps cost more to draw than the rest of these scenes together.
        server.scene.configure_default_lights(enabled=True, cast_shadow=False)
        _initial_camera(server, main)
        layers = [_Layer(server.scene, main, MAIN, beams=beams)]
        if other is not None:
            layers.append(_Layer(server.scene, other, GHOST, beams=False))
        with server.atomic():  # no client: skip waking the event loop per message
            for t in range(n_frames):
                for layer in layers:
                    layer.show(t)
                serializer.insert_sleep(dt)
        return serializer.serialize()


def save_replay(path: str | Path, recording: Source, **kwargs: Any) -> Path:
    """Write :func:`build_replay` to ``path`` (conventionally ``*.viser``)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(build_replay(recording, **kwargs))
    return path
