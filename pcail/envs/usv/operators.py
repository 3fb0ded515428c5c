"""Simulated human operators: a route planner plus a helmsman whose skill grows.

An operator's skill ``s`` in [0, 1] sets everything it does
(:meth:`OperatorProfile.from_skill`, linear between the novice at 0 and the
expert at 1):

| quantity                                      | novice (0) | expert (1) |
|-----------------------------------------------|------------|------------|
| reaction delay in control steps (0.5 s each)  | 3          | 0          |
| thumb noise std on each thruster command      | 0.5        | 0.05       |
| planned berth from obstacles and shore in m   | 1.5        | 5.0        |
| lateral spread of the via points (x D)        | 0.6        | 0.1        |
| cruise throttle                               | 0.25       | 1.0        |
| waypoint switch radius in m (corner cutting)  | 6.0        | 3.0        |

Planning (:func:`plan_operator_route`): the operator means to pass via points
``m_i + z_i * spread * D * n`` (``m_i`` at 1/4, 1/2 and 3/4 of the way along the
straight line, ``n`` its normal, ``z ~ N(0, 1)``, ``D`` the start-target
distance; points within its berth of an obstacle are dropped) and routes
around the obstacles with that berth
(:func:`~pcail.envs.usv.planner.plan_route`). Poor planning means long
detours and routes that graze obstacles.

Steering (:class:`Helm`, vectorised over boats): the operator sees the boat's
pose and yaw rate ``delay`` steps late, aims at the current waypoint (moving
on to the next once within the switch radius), and commands

    turn = clip(k_p e - k_d r, -1, 1),   cruise = throttle * max(cos e, 0),
    (left, right) = clip((cruise - turn, cruise + turn) + n_t, -1, 1),

with ``e`` the bearing error and ``n_t`` Ornstein-Uhlenbeck noise (correlation
time 1 s) of the profile's std: an unsteady thumb on the sticks.

Learning (:class:`OperatorPopulation`): operator ``j`` starts at skill
``s0_j`` and approaches ``s_inf_j`` along its own episodes,
``s_j(e) = s_inf_j - (s_inf_j - s0_j) exp(-e / tau_j)``.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from pcail.envs.usv.dynamics import wrap_angle
from pcail.envs.usv.layout import Layout
from pcail.envs.usv.planner import plan_route

HEADING_GAIN = 1.2
"""k_p: turn command per radian of bearing error."""
YAW_RATE_GAIN = 0.8
"""k_d: turn command per rad/s of yaw rate (counter-steering)."""
NOISE_CORRELATION = 1.0
"""Correlation time of the thumb noise in s."""
N_VIAS = 3
"""Via points of an operator's route, evenly along the straight line."""
MAX_SWITCHES = 3
"""Waypoints an operator may pass in one control step."""


def _lerp(novice: float, expert: float, skill: float) -> float:
    return novice + (expert - novice) * skill


@dataclasses.dataclass(frozen=True)
class OperatorProfile:
    """How an operator of a given skill plans and steers (module docstring)."""

    skill: float
    """Skill in [0, 1]."""
    delay: int
    """Reaction delay in control steps."""
    noise: float
    """Std of the noise on each thruster command."""
    berth: float
    """Planned distance from obstacle edges and the shore in m."""
    detour: float
    """Lateral spread of the via points as a fraction of the start-target distance."""
    throttle: float
    """Cruise thruster command."""
    switch_radius: float
    """Distance in m at which the next waypoint is taken."""

    @classmethod
    def from_skill(cls, skill: float) -> OperatorProfile:
        """The profile of the table in the module docstring."""
        skill = float(np.clip(skill, 0.0, 1.0))
        return cls(
            skill=skill,
            delay=round(_lerp(3.0, 0.0, skill)),
            noise=_lerp(0.5, 0.05, skill),
            berth=_lerp(1.5, 5.0, skill),
            detour=_lerp(0.6, 0.1, skill),
            throttle=_lerp(0.25, 1.0, skill),
            switch_radius=_lerp(6.0, 3.0, skill),
        )


@dataclasses.dataclass(frozen=True)
class OperatorPopulation:
    """Learning curves of a group of operators (module docstring)."""

    start_skill: np.ndarray
    """s0_j, shape (n_operators,)."""
    final_skill: np.ndarray
    """s_inf_j, shape (n_operators,)."""
    learning_episodes: np.ndarray
    """tau_j in episodes, shape (n_operators,)."""

    @classmethod
    def sample(cls, rng: np.random.Generator, n_operators: int) -> OperatorPopulation:
        """Operators from novices to fair hands, fast and slow learners.

        Each parameter is stratified over its range (one operator per
        ``1/n_operators`` slice, in random order), so every group spans the
        whole range: ``s0`` in [0, 0.3], ``s_inf`` in [0.68, 0.88], ``tau`` in
        [5, 40] episodes.
        """
        return cls(
            start_skill=_stratified(rng, 0.0, 0.3, n_operators),
            final_skill=_stratified(rng, 0.68, 0.88, n_operators),
            learning_episodes=_stratified(rng, 5.0, 40.0, n_operators),
        )

    def skill(self, operator: int, episode: int) -> float:
        """s_j(e) of operator ``operator`` in its episode ``episode`` (from 0)."""
        s0, s_inf = self.start_skill[operator], self.final_skill[operator]
        decay = np.exp(-episode / self.learning_episodes[operator])
        return float(s_inf - (s_inf - s0) * decay)


def _stratified(
    rng: np.random.Generator, low: float, high: float, n: int
) -> np.ndarray:
    """One uniform draw in each of ``n`` equal slices of [low, high], shuffled."""
    return low + (high - low) * (rng.permutation(n) + rng.uniform(size=n)) / n


def plan_operator_route(
    layout: Layout, profile: OperatorProfile, rng: np.random.Generator
) -> np.ndarray:
    """The operator's route (W, 2) through its via points (module docstring)."""
    start, target = layout.start[:2], layout.target
    offset = target - start
    distance = float(np.hypot(*offset))
    normal = np.array([-offset[1], offset[0]]) / distance
    fractions = (np.arange(N_VIAS) + 1.0) / (N_VIAS + 1.0)
    lateral = rng.standard_normal(N_VIAS) * profile.detour * distance
    vias = start + fractions[:, None] * offset + lateral[:, None] * normal
    vias = np.clip(vias, -layout.half_size + 10.0, layout.half_size - 10.0)
    obstacles = layout.obstacles
    gaps = np.hypot(*(vias[:, None] - obstacles[None, :, :2]).transpose(2, 0, 1))
    open_water = np.all(gaps > obstacles[:, 2] + profile.berth, axis=1)
    return plan_route(layout, inflation=profile.berth, vias=list(vias[open_water]))


class Helm:
    """Steering of ``B`` operators, one per boat, in one numpy step (module docstring).

    Args:
        routes: waypoints of each boat, (W_b, 2) each.
        profiles: the operator profile of each boat.
        noise: standard normal draws (B, T, 2) for the thumb noise of T steps.
        control_period: seconds between two commands.
    """

    def __init__(
        self,
        routes: list[np.ndarray],
        profiles: list[OperatorProfile],
        noise: np.ndarray,
        control_period: float,
    ) -> None:
        n_boats = len(routes)
        longest = max(len(route) for route in routes)
        self.waypoints = np.stack(
            [
                np.vstack([route, np.repeat(route[-1:], longest - len(route), 0)])
                for route in routes
            ]
        )
        self.last_waypoint = np.array([len(route) - 1 for route in routes])
        self.current = np.zeros(n_boats, dtype=np.int64)
        self.delay = np.array([p.delay for p in profiles])
        self.throttle = np.array([p.throttle for p in profiles])
        self.switch_radius = np.array([p.switch_radius for p in profiles])
        self.noise_std = np.array([p.noise for p in profiles])[:, None]
        self.draws = noise
        self.rho = float(np.exp(-control_period / NOISE_CORRELATION))
        self.thumb = np.zeros((n_boats, 2))
        self.history = np.zeros((int(self.delay.max()) + 1, n_boats, 4))
        self.t = 0

    def act(self, pose: np.ndarray, yaw_rate: np.ndarray) -> np.ndarray:
        """Commands (B, 2) for the boats' ``pose`` (B, 3) and ``yaw_rate`` (B,) now."""
        depth, rows = len(self.history), np.arange(len(pose))
        self.history[self.t % depth] = np.column_stack([pose, yaw_rate])
        seen = self.history[np.maximum(self.t - self.delay, 0) % depth, rows]
        for _ in range(MAX_SWITCHES):
            gap = np.hypot(*(self.waypoints[rows, self.current] - seen[:, :2]).T)
            near = (gap < self.switch_radius) & (self.current < self.last_waypoint)
            self.current += near
        aim = self.waypoints[rows, self.current] - seen[:, :2]
        error = wrap_angle(np.arctan2(aim[:, 1], aim[:, 0]) - seen[:, 2])
        turn = np.clip(HEADING_GAIN * error - YAW_RATE_GAIN * seen[:, 3], -1.0, 1.0)
        cruise = self.throttle * np.maximum(np.cos(error), 0.0)
        self.thumb = self.rho * self.thumb + np.sqrt(1 - self.rho**2) * (
            self.noise_std * self.draws[:, self.t]
        )
        self.t += 1
        commands = np.column_stack([cruise - turn, cruise + turn]) + self.thumb
        return np.clip(commands, -1.0, 1.0)
