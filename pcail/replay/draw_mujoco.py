"""MuJoCo scenes from the model's own geoms (meshes by mjviser's conversions).

Every moving body of :func:`~pcail.replay.poses.body_nodes` becomes a frame
node ``<prefix>/<body>`` holding its geoms merged into meshes in the body's
frame (``mjviser.conversions.merge_geoms``, split where textures differ);
the world body's planes become a grid and its other geoms static meshes. A
ghost draws the moving bodies only, translucent in one colour.

MuJoCo shows a textured material as its colour times the texture; mjviser
keeps only the material colour for primitive geoms (no texture coordinates),
which turns Hopper and Swimmer white. Such geoms are tinted with their
texture's mean colour (:func:`texture_tint`).
"""

from __future__ import annotations

import mujoco
import numpy as np
import trimesh
import viser
from mjviser.conversions import group_geoms_by_visual_compat, merge_geoms

from pcail.replay.poses import VISIBLE_GEOM_GROUPS, body_nodes
from pcail.replay.style import GHOST_COLOR, GHOST_OPACITY
from pcail.replay.task_scenes import mujoco_model


def draw_mujoco(
    scene: viser.SceneApi, env_id: str, prefix: str, *, ghost: bool = False
) -> dict[str, viser.FrameHandle]:
    """Add a task's model to the scene.

    Args:
        scene: Where to draw.
        env_id: The MuJoCo task.
        prefix: Node prefix of the bodies.
        ghost: Draw translucent bodies only (no floor).

    Returns:
        The body frame handles by node name, to be posed per frame.
    """
    model = mujoco_model(env_id)
    if not ghost:
        _draw_world(scene, model)
    frames = {}
    for node in body_nodes(model):
        frame = scene.add_frame(f"{prefix}/{node.name}", show_axes=False)
        groups = group_geoms_by_visual_compat(model, list(node.geom_ids))
        for i, geom_ids in enumerate(groups):
            mesh = merge_geoms(model, geom_ids)
            tint = texture_tint(model, geom_ids)
            if tint is not None:
                mesh.visual = trimesh.visual.ColorVisuals(
                    mesh, vertex_colors=np.tile(tint, (len(mesh.vertices), 1))
                )
            name = f"{frame.name}/geoms{i}"
            if ghost:
                scene.add_mesh_simple(
                    name,
                    np.asarray(mesh.vertices),
                    np.asarray(mesh.faces),
                    color=GHOST_COLOR,
                    opacity=GHOST_OPACITY,
                    cast_shadow=False,
                    receive_shadow=False,
                )
            else:
                scene.add_mesh_trimesh(name, mesh)
        frames[frame.name] = frame
    return frames


def _draw_world(scene: viser.SceneApi, model: mujoco.MjModel) -> None:
    static = []
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != 0 or model.geom_group[g] >= VISIBLE_GEOM_GROUPS:
            continue
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE:
            scene.add_grid(
                f"/world/plane{g}",
                infinite_grid=True,
                fade_distance=60.0,
                plane_color=(236, 236, 236),
                plane_opacity=0.6,
                shadow_opacity=0.2,
                position=model.geom_pos[g],
                wxyz=model.geom_quat[g],
            )
        elif model.geom_rgba[g, 3] > 0:
            static.append(g)
    if static:
        scene.add_mesh_trimesh("/world/static", merge_geoms(model, static))


def texture_tint(model: mujoco.MjModel, geom_ids: list[int]) -> np.ndarray | None:
    """RGBA (0-255) of textured primitive geoms sharing one material, else None."""
    materials = {int(model.geom_matid[g]) for g in geom_ids}
    if len(materials) != 1 or any(
        model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH for g in geom_ids
    ):
        return None
    material = materials.pop()
    role = int(mujoco.mjtTextureRole.mjTEXROLE_RGB)
    texture = int(model.mat_texid[material, role]) if material >= 0 else -1
    if texture < 0:
        return None
    start, channels = int(model.tex_adr[texture]), int(model.tex_nchannel[texture])
    count = int(model.tex_width[texture] * model.tex_height[texture])
    texels = model.tex_data[start : start + count * channels].reshape(count, channels)
    rgba = np.array(model.mat_rgba[material])
    rgba[:3] *= texels[:, :3].mean(axis=0) / 255.0
    return (np.clip(rgba, 0, 1) * 255).astype(np.uint8)
