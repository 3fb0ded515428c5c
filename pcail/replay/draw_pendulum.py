"""The Pendulum, which has no MuJoCo model: a rod and a bob on a pivot.

The arm frame ``<prefix>/arm`` sits at the pivot (posed per frame by
:func:`~pcail.replay.poses.pendulum_pose`); in it the 1 m rod runs along +z
with the bob at its end. The main episode also draws the floor and the pivot.
"""

from __future__ import annotations

import viser

from pcail.replay.poses import PENDULUM_LENGTH, PIVOT_HEIGHT
from pcail.replay.style import GHOST_COLOR, GHOST_OPACITY

ROD_COLOR = (204, 77, 77)


def draw_pendulum(
    scene: viser.SceneApi, prefix: str, *, ghost: bool = False
) -> dict[str, viser.FrameHandle]:
    """Add the pendulum to the scene; returns the arm frame by node name."""
    if not ghost:
        scene.add_grid("/world/floor", width=4.0, height=4.0, cell_size=0.25)
        scene.add_box(
            "/world/pivot",
            color=(60, 60, 60),
            dimensions=(0.08, 0.2, 0.08),
            position=(0.0, 0.0, PIVOT_HEIGHT),
        )
    color = GHOST_COLOR if ghost else ROD_COLOR
    opacity = GHOST_OPACITY if ghost else None
    arm = scene.add_frame(f"{prefix}/arm", show_axes=False)
    scene.add_cylinder(
        f"{arm.name}/rod",
        radius=0.04,
        height=PENDULUM_LENGTH,
        color=color,
        opacity=opacity,
        position=(0.0, 0.0, PENDULUM_LENGTH / 2),
    )
    scene.add_icosphere(
        f"{arm.name}/bob",
        radius=0.1,
        color=color,
        opacity=opacity,
        position=(0.0, 0.0, PENDULUM_LENGTH),
    )
    return {arm.name: arm}
