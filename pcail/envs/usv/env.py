"""The single-boat gymnasium env ``pcail/USVRecon-v0``."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from pcail.envs.usv.batched import BatchedUSV, TaskParams
from pcail.envs.usv.layout import Layout, LayoutParams, as_layout, sample_layout


def observation_space(task: TaskParams) -> spaces.Box:
    """Bounds of the normalised observation (see :class:`USVReconEnv`)."""
    low = np.concatenate(
        [[-1.0] * 3, [0.0, -1.0, -1.0], [0.0] * task.n_beams, [-1.0] * 2]
    )
    return spaces.Box(low.astype(np.float32), np.ones_like(low, dtype=np.float32))


def action_space() -> spaces.Box:
    """Thruster commands ``(left, right)`` in [-1, 1]^2."""
    return spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)


class USVReconEnv(gym.Env[np.ndarray, np.ndarray]):
    """USV reconnaissance: steer a twin-thruster boat across a lake to a target.

    ## Description

    A 3 m survey boat starts at rest somewhere on a 200 m x 200 m lake (origin
    at its centre, the shore is its edge) and must reach a target 80-160 m away
    without touching any of 8-16 round obstacles (radius 3-10 m) or the shore,
    while a constant water current (0-0.3 m/s, random direction) pushes it
    aside. Two of the obstacles sit near the straight line from start to
    target. The boat is a 3-DOF manoeuvring model in Fossen's form (rigid body
    and added mass, Coriolis, linear and quadratic damping;
    :mod:`pcail.envs.usv.dynamics`) with a top speed of 2 m/s, integrated in
    5 physics steps of 0.1 s per 0.5 s control period. Scenes are drawn by
    :func:`~pcail.envs.usv.layout.sample_layout`.

    ## Action Space

    ``Box(-1, 1, (2,), float32)``: commands of the left and right thrusters.
    Command ``a`` gives ``60 a`` N forward for ``a >= 0`` and ``30 a`` N (astern)
    for ``a < 0``; the thrusters sit 0.5 m either side of the centre line, so a
    difference turns the boat (right stronger turns it to port).

    ## Observation Space

    ``Box(low, 1, (32,), float32)``, every entry normalised:

    | index | observation                                   | scale / range           |
    |-------|-----------------------------------------------|-------------------------|
    | 0     | surge speed over ground                       | / 2.5 m/s, in [-1, 1]   |
    | 1     | sway speed over ground (to port positive)     | / 1 m/s, in [-1, 1]     |
    | 2     | yaw rate (counter-clockwise positive)         | / 1 rad/s, in [-1, 1]   |
    | 3     | distance to the target                        | / lake diagonal, [0, 1] |
    | 4, 5  | sin, cos of the target bearing from the bow   | [-1, 1]                 |
    | 6-29  | range finder, 24 beams over 360 degrees       | / 50 m, in [0, 1]       |
    | 30-31 | previous action (left, right)                 | [-1, 1]                 |

    Beam 0 points ahead, the others follow counter-clockwise every 15 degrees;
    a beam reads the distance to the nearest obstacle or the shore, 1 beyond
    50 m (:mod:`pcail.envs.usv.sensors`).

    ## Rewards

    ``reward = reward_progress + reward_time + reward_energy + reward_success +
    reward_collision``, each in ``info``:

    - ``reward_progress = progress_reward_weight * (d_prev - d)``, ``d`` the
      distance to the target in m;
    - ``reward_time = -time_cost`` every step;
    - ``reward_energy = -energy_cost_weight * (left^2 + right^2)``;
    - ``reward_success = success_reward`` when the target is reached;
    - ``reward_collision = -collision_penalty`` on contact.

    ## Starting State

    At rest at the layout's start pose (uniform heading). ``reset`` info holds
    ``layout`` (:meth:`~pcail.envs.usv.layout.Layout.to_dict`: obstacles as
    ``(x, y, r)`` rows, ``start`` pose, ``target``, ``current`` vector,
    ``half_size``), ``pose`` and ``straight_line_distance``. A fixed scene comes
    from the constructor's ``layout`` or from ``reset(options={"layout": ...})``
    (this episode only).

    ## Episode End

    Terminates on success (within ``success_radius`` = 5 m of the target) or
    collision (the 1 m hull circle touches an obstacle or the shore); truncates
    after ``max_steps`` control steps. Step ``info``: ``pose`` (x, y, heading),
    ``success``, ``collision``, ``path_length`` (m travelled over ground),
    ``straight_line_distance`` (start to target), ``distance_to_target``,
    ``clearance`` (hull to nearest obstacle or shore, now) and
    ``min_clearance`` (least so far), and the reward terms. Task metrics over
    episodes: :func:`~pcail.envs.usv.metrics.usv_metrics`.

    ## Arguments

    ``gymnasium.make("pcail/USVRecon-v0", **kwargs)`` with the keywords below;
    the same constants drive :class:`~pcail.envs.usv.batched.BatchedUSV` and
    :class:`~pcail.envs.usv.vec_env.USVVecEnv` through :attr:`layout_params` and
    :attr:`task`.

    Args:
        n_obstacles: least and most obstacles per scene (inclusive).
        obstacle_radius: least and largest obstacle radius in m.
        start_target_distance: range of the start-target distance in m.
        current_max: largest water current in m/s.
        max_steps: control steps before truncation.
        progress_reward_weight: reward per metre of progress.
        time_cost: cost per step.
        energy_cost_weight: cost per squared thruster command.
        success_reward: bonus for reaching the target.
        collision_penalty: penalty for a collision.
        layout: a fixed scene for every episode (a ``Layout`` or its dict).
        render_mode: must be None; the lake is drawn from recorded poses and
            layouts by the viewer.

    ## Version History

    - v0: first version.
    """

    metadata = {"render_modes": [], "render_fps": 2}  # noqa: RUF012 (gymnasium API)

    def __init__(
        self,
        *,
        n_obstacles: tuple[int, int] = (8, 16),
        obstacle_radius: tuple[float, float] = (3.0, 10.0),
        start_target_distance: tuple[float, float] = (80.0, 160.0),
        current_max: float = 0.3,
        max_steps: int = 400,
        progress_reward_weight: float = 0.1,
        time_cost: float = 0.01,
        energy_cost_weight: float = 0.01,
        success_reward: float = 10.0,
        collision_penalty: float = 10.0,
        layout: Layout | Mapping[str, Any] | None = None,
        render_mode: str | None = None,
    ) -> None:
        if render_mode is not None:
            raise ValueError(
                f"render_mode: only None is supported, got {render_mode!r}"
            )
        self.render_mode = render_mode
        self.layout_params = LayoutParams(
            n_obstacles=n_obstacles,
            obstacle_radius=obstacle_radius,
            start_target_distance=start_target_distance,
            current_max=current_max,
        )
        self.task = TaskParams(
            max_steps=max_steps,
            progress_reward_weight=progress_reward_weight,
            time_cost=time_cost,
            energy_cost_weight=energy_cost_weight,
            success_reward=success_reward,
            collision_penalty=collision_penalty,
        )
        self.fixed_layout = None if layout is None else as_layout(layout)
        self.layout: Layout | None = None
        self.observation_space = observation_space(self.task)
        self.action_space = action_space()
        self._sim = BatchedUSV(
            1, self.task, max_obstacles=self.layout_params.n_obstacles[1]
        )

    can_terminate = True
    """Episodes end on success or collision as well as by the time limit
    (what :func:`pcail.tasks.describe_task` reports)."""

    @property
    def max_episode_steps(self) -> int:
        """The time limit, ``max_steps`` (the task truncates by itself)."""
        return self.task.max_steps

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if options and "layout" in options:
            self.layout = as_layout(options["layout"])
        elif self.fixed_layout is not None:
            self.layout = self.fixed_layout
        else:
            self.layout = sample_layout(self.np_random, self.layout_params)
        obs = self._sim.reset([0], [self.layout])[0]
        info = {
            "layout": self.layout.to_dict(),
            "pose": self._sim.pose[0].copy(),
            "straight_line_distance": self.layout.straight_line_distance,
        }
        return obs, info

    def step(
        self, action: np.ndarray
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self.layout is None:
            raise RuntimeError("call reset() before step()")
        result = self._sim.step(np.asarray(action)[None])
        return (
            result.obs[0],
            float(result.rews[0]),
            bool(result.terminated[0]),
            bool(result.truncated[0]),
            result.info(0),
        )
