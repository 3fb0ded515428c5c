"""The USV lake drawn from an episode's layout, and the boat with its track.

Static, under ``/lake``: the water (with a 10 m grid) inside the shore at
``|x|, |y| = half_size``, a sand bank beyond it, the round obstacles as rocks,
the target (a flag in its success circle), the start mark and the water
current as an arrow. Per boat, under ``<prefix>``: the ``boat`` frame (hull
with its bow along +x, a heading arrow and a halo that keeps it visible from
afar), the travelled path ``trail/<t>`` (one segment per frame, added as the
replay reaches it) and, optionally, the range-finder beams
``boat/beams``, re-drawn every frame from the pose and the layout.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import viser

from pcail.envs.usv.batched import TaskParams
from pcail.envs.usv.layout import as_layout
from pcail.envs.usv.sensors import beam_angles, range_finder
from pcail.replay.style import GHOST_OPACITY

WATER = (64, 120, 170)
SAND = (205, 190, 140)
ROCK = (118, 108, 98)
TARGET = (40, 180, 80)
HULL = (235, 235, 235)
BEAM_HIT = (230, 70, 50)
BEAM_CLEAR = (200, 220, 235)
SHORE_WIDTH = 12.0
OBSTACLE_HEIGHT = 2.5
TRAIL_HEIGHT = 0.15
BEAM_HEIGHT = 0.4


def draw_lake(scene: viser.SceneApi, layout: Mapping[str, Any]) -> None:
    """Add the static lake of one layout (see module docstring)."""
    lake = as_layout(layout)
    side = 2 * lake.half_size
    scene.add_box("/lake/water", WATER, (side, side, 0.2), position=(0.0, 0.0, -0.15))
    scene.add_grid(
        "/lake/grid",
        width=side,
        height=side,
        cell_size=10.0,
        section_size=50.0,
        cell_color=(110, 160, 200),
        section_color=(150, 190, 220),
        position=(0.0, 0.0, 0.01),
    )
    band, far = SHORE_WIDTH, lake.half_size + SHORE_WIDTH / 2
    for name, position, dims in (
        ("north", (0.0, far, 0.3), (side + 2 * band, band, 1.0)),
        ("south", (0.0, -far, 0.3), (side + 2 * band, band, 1.0)),
        ("east", (far, 0.0, 0.3), (band, side, 1.0)),
        ("west", (-far, 0.0, 0.3), (band, side, 1.0)),
    ):
        scene.add_box(f"/lake/shore/{name}", SAND, dims, position=position)
    for k, (x, y, r) in enumerate(lake.obstacles):
        scene.add_cylinder(
            f"/lake/obstacles/{k}",
            radius=float(r),
            height=OBSTACLE_HEIGHT,
            color=ROCK,
            position=(float(x), float(y), OBSTACLE_HEIGHT / 2 - 0.5),
        )
    tx, ty = (float(v) for v in lake.target)
    scene.add_cylinder(
        "/lake/target/zone",
        radius=TaskParams().success_radius,
        height=0.1,
        color=TARGET,
        opacity=0.4,
        position=(tx, ty, 0.05),
    )
    scene.add_cylinder(
        "/lake/target/pole", 0.15, 6.0, (80, 80, 80), position=(tx, ty, 3.0)
    )
    scene.add_box(
        "/lake/target/flag", TARGET, (2.0, 0.1, 1.2), position=(tx + 1.0, ty, 5.4)
    )
    sx, sy, _ = (float(v) for v in lake.start)
    scene.add_cylinder("/lake/start", 1.5, 0.1, (250, 210, 60), position=(sx, sy, 0.05))
    _draw_current(scene, lake.current, lake.half_size)


def _draw_current(scene: viser.SceneApi, current: np.ndarray, half_size: float) -> None:
    speed = float(np.hypot(*current))
    if speed == 0.0:
        return
    origin = np.array([-0.8 * half_size, -0.8 * half_size, 1.0])
    tip = origin + np.array([*(current / speed * 20.0), 0.0])
    scene.add_arrows(
        "/lake/current",
        np.array([[origin, tip]]),
        (255, 255, 255),
        shaft_radius=0.4,
        head_radius=1.2,
        head_length=3.0,
    )
    scene.add_label("/lake/current/label", f"current {speed:.2f} m/s", position=origin)


def _hull() -> tuple[np.ndarray, np.ndarray]:
    """A 3 m x 1.4 m hull, bow at +x: a pointed deck outline extruded."""
    outline = np.array([[-1.5, -0.7], [0.6, -0.7], [1.5, 0.0], [0.6, 0.7], [-1.5, 0.7]])
    n = len(outline)
    vertices = np.vstack(
        [np.c_[outline, np.full(n, -0.2)], np.c_[outline, np.full(n, 0.4)]]
    )
    fan = [(0, i, i + 1) for i in range(1, n - 1)]
    faces = [*fan, *((a + n, b + n, c + n) for a, b, c in fan)]
    for i in range(n):
        j = (i + 1) % n
        faces += [(i, j, j + n), (i, j + n, i + n)]
    return vertices, np.array(faces)


def draw_boat(
    scene: viser.SceneApi, prefix: str, color: tuple[int, int, int], *, ghost: bool
) -> dict[str, viser.FrameHandle]:
    """Add a boat; returns its frame by node name (posed per frame)."""
    opacity = GHOST_OPACITY if ghost else None
    boat = scene.add_frame(f"{prefix}/boat", show_axes=False)
    vertices, faces = _hull()
    scene.add_mesh_simple(
        f"{boat.name}/hull",
        vertices,
        faces,
        color=color if ghost else HULL,
        opacity=opacity,
        side="double",
    )
    scene.add_box(
        f"{boat.name}/cabin",
        (90, 90, 90),
        (0.8, 0.9, 0.5),
        opacity=opacity,
        position=(-0.4, 0.0, 0.65),
    )
    scene.add_arrows(
        f"{boat.name}/heading",
        np.array([[[0.0, 0.0, 1.0], [4.0, 0.0, 1.0]]]),
        color,
        shaft_radius=0.12,
        head_radius=0.4,
        head_length=1.0,
    )
    scene.add_cylinder(
        f"{boat.name}/halo", 2.5, 0.05, color, opacity=0.3, position=(0, 0, 0.03)
    )
    return {boat.name: boat}


class BoatTrack:
    """The per-frame extras of one boat: its trail and its range-finder beams."""

    def __init__(
        self,
        scene: viser.SceneApi,
        prefix: str,
        poses: np.ndarray,
        layout: Mapping[str, Any],
        color: tuple[int, int, int],
        *,
        beams: bool,
    ) -> None:
        self.scene = scene
        self.prefix = prefix
        self.points = np.c_[poses[:, :2], np.full(len(poses), TRAIL_HEIGHT)]
        self.color = color
        self.readings = _readings(poses, layout) if beams else None
        self.shown = -1

    def show(self, t: int) -> None:
        """Extend the trail to frame ``t`` and draw frame ``t``'s beams."""
        if t <= self.shown:
            return
        for k in range(max(self.shown, 0) + 1, t + 1):
            self.scene.add_line_segments(
                f"{self.prefix}/trail/{k:04d}",
                self.points[k - 1 : k + 1][None],
                self.color,
                thickness=3.0,
                thickness_units="screen",
            )
        if self.readings is not None:
            self._beams(self.readings[t])
        self.shown = t

    def _beams(self, reading: np.ndarray) -> None:
        task = TaskParams()
        angles = beam_angles(task.n_beams)
        ends = np.c_[reading * np.cos(angles), reading * np.sin(angles)]
        points = np.zeros((task.n_beams, 2, 3))
        points[:, :, 2] = BEAM_HEIGHT
        points[:, 1, :2] = ends
        hit = reading < task.beam_range
        colors = np.where(hit[:, None], BEAM_HIT, BEAM_CLEAR).astype(np.uint8)
        self.scene.add_line_segments(
            f"{self.prefix}/boat/beams",
            points,
            np.repeat(colors[:, None], 2, axis=1),
            thickness=1.5,
            thickness_units="screen",
        )


def _readings(poses: np.ndarray, layout: Mapping[str, Any]) -> np.ndarray:
    """Range-finder distances per frame, shape (T, n_beams)."""
    lake = as_layout(layout)
    task = TaskParams()
    n = len(poses)
    obstacles = np.broadcast_to(lake.obstacles, (n, *lake.obstacles.shape))
    return range_finder(
        poses,
        np.ascontiguousarray(obstacles),
        np.ones(obstacles.shape[:2], dtype=bool),
        np.full(n, lake.half_size),
        task.n_beams,
        task.beam_range,
    )
