"""The single-boat env: API, determinism, sensing and the three episode ends."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from pcail.envs import USV_ENV_ID
from pcail.envs.usv import Layout, LayoutParams, USVReconEnv, sample_layout
from pcail.envs.usv.batched import BatchedUSV, TaskParams
from pcail.envs.usv.dynamics import VesselParams, physics_step, thrust


def open_lake(**overrides: object) -> Layout:
    """A calm lake without obstacles, boat at the origin heading east."""
    fields = {
        "obstacles": np.zeros((0, 3)),
        "start": [0.0, 0.0, 0.0],
        "target": [60.0, 0.0],
        "current": [0.0, 0.0],
    }
    return Layout(**{**fields, **overrides})


def drive(env: USVReconEnv, act: tuple[float, float], max_steps: int = 1000):
    """Hold one command until the episode ends; the last step's outcome."""
    for step in range(1, max_steps + 1):
        obs, rew, terminated, truncated, info = env.step(np.array(act, np.float32))
        if terminated or truncated:
            return step, obs, rew, terminated, truncated, info
    raise AssertionError("episode did not end")


def test_passes_gymnasium_env_checker() -> None:
    env = USVReconEnv()
    check_env(env, skip_render_check=True)
    made = gym.make(USV_ENV_ID, max_steps=30)
    check_env(made.unwrapped, skip_render_check=True)
    assert made.unwrapped.task.max_steps == 30


def test_same_seed_same_episode_and_other_seed_other_scene() -> None:
    rng = np.random.default_rng(0)
    acts = rng.uniform(-1, 1, size=(150, 2)).astype(np.float32)
    runs = []
    for _ in range(2):
        env = USVReconEnv()
        obs, info = env.reset(seed=7)
        rows = [obs]
        for act in acts:
            obs, rew, terminated, truncated, _ = env.step(act)
            rows.append(np.append(obs, rew))
            if terminated or truncated:
                obs, _ = env.reset()
        runs.append((np.concatenate(rows), info["layout"]))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    assert runs[0][1] == runs[1][1]
    other = USVReconEnv().reset(seed=8)[1]["layout"]
    assert other["obstacles"] != runs[0][1]["obstacles"]


def test_observations_stay_in_bounds_with_random_actions() -> None:
    env = USVReconEnv(max_steps=100)
    env.action_space.seed(3)
    obs, _ = env.reset(seed=3)
    space = env.observation_space
    assert space.shape == (32,) and obs.dtype == np.float32
    for _ in range(400):
        assert space.contains(obs), obs
        obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            obs, _ = env.reset()


def test_observation_layout_on_a_known_scene() -> None:
    layout = open_lake(obstacles=[[20.0, 0.0, 5.0]], target=[0.0, 40.0])
    obs, info = USVReconEnv(layout=layout).reset(seed=0)
    np.testing.assert_allclose(obs[:3], 0.0)
    np.testing.assert_allclose(obs[3], 40.0 / (200.0 * np.sqrt(2)), rtol=1e-6)
    np.testing.assert_allclose(obs[4:6], [1.0, 0.0], atol=1e-6)  # target to port
    beams = obs[6:30]
    np.testing.assert_allclose(beams[0], 15.0 / 50.0, rtol=1e-6)  # obstacle ahead
    np.testing.assert_allclose(beams[6], 1.0)  # shore 100 m to port, out of range
    np.testing.assert_allclose(obs[30:], 0.0)
    near_shore = open_lake(start=[80.0, 0.0, 0.0])
    beams = USVReconEnv(layout=near_shore).reset(seed=0)[0][6:30]
    np.testing.assert_allclose(beams[0], 20.0 / 50.0, rtol=1e-6)
    assert info["layout"]["obstacles"] == [[20.0, 0.0, 5.0]]


def test_collision_with_an_obstacle_terminates_with_the_penalty() -> None:
    env = USVReconEnv(layout=open_lake(obstacles=[[20.0, 0.0, 5.0]]))
    env.reset(seed=0)
    steps, _, rew, terminated, truncated, info = drive(env, (1.0, 1.0))
    assert terminated and not truncated
    assert info["collision"] and not info["success"]
    assert info["reward_collision"] == -10.0 and rew < -9.0
    assert info["clearance"] < 0.0 and info["min_clearance"] == info["clearance"]
    assert 13.0 < info["pose"][0] < 15.0  # hull (1 m) touches the edge at x = 14
    assert steps < 20


def test_running_into_the_shore_is_a_collision() -> None:
    env = USVReconEnv(layout=open_lake(start=[90.0, 0.0, 0.0], target=[0.0, 0.0]))
    env.reset(seed=0)
    *_, terminated, _, info = drive(env, (1.0, 1.0))
    assert terminated and info["collision"]
    assert 98.0 < info["pose"][0] < 100.0


def test_reaching_the_target_terminates_with_the_bonus() -> None:
    env = USVReconEnv(layout=open_lake(target=[30.0, 0.0]))
    _, reset_info = env.reset(seed=0)
    steps, _, rew, terminated, truncated, info = drive(env, (1.0, 1.0))
    assert terminated and not truncated
    assert info["success"] and not info["collision"]
    assert info["distance_to_target"] <= 5.0
    assert info["reward_success"] == 10.0 and rew > 9.0
    assert info["straight_line_distance"] == reset_info["straight_line_distance"] == 30
    assert 25.0 <= info["path_length"] < 27.0
    assert steps < 30


def test_step_limit_truncates() -> None:
    env = USVReconEnv(max_steps=20, layout=open_lake())
    env.reset(seed=0)
    steps, _, rew, terminated, truncated, info = drive(env, (0.0, 0.0))
    assert steps == 20 and truncated and not terminated
    assert not info["success"] and not info["collision"]
    assert rew == pytest.approx(-0.01)  # time cost only: no progress, no thrust


def test_reward_is_the_sum_of_its_terms() -> None:
    env = USVReconEnv()
    env.reset(seed=4)
    for _ in range(30):
        _, rew, *_, info = env.step(np.array([0.8, -0.3], np.float32))
        terms = [value for key, value in info.items() if key.startswith("reward_")]
        assert len(terms) == 5
        assert rew == pytest.approx(sum(terms))
    assert info["reward_energy"] == pytest.approx(-0.01 * (0.8**2 + 0.3**2), rel=1e-6)


def test_reset_option_layout_applies_to_one_episode() -> None:
    env = USVReconEnv()
    env.reset(seed=1)
    _, info = env.reset(options={"layout": open_lake().to_dict()})
    assert info["layout"] == open_lake().to_dict()
    assert info["layout"] != env.reset()[1]["layout"]


def test_vessel_top_speed_reverse_and_current() -> None:
    vessel = VesselParams()

    def settle(act: tuple[float, float], current: tuple[float, float] = (0, 0)):
        pose, nu = np.zeros((1, 3)), np.zeros((1, 3))
        tau = thrust(np.array([act]), vessel)
        for _ in range(600):
            pose, nu = physics_step(pose, nu, tau, np.array([current]), vessel, 0.1)
        return pose[0], nu[0]

    _, ahead = settle((1.0, 1.0))
    _, astern = settle((-1.0, -1.0))
    assert 1.9 < ahead[0] < 2.1 and abs(ahead[1]) < 1e-9
    assert -1.6 < astern[0] < -1.0  # reverse thrust is weaker
    _, turning = settle((0.0, 1.0))
    assert turning[2] > 0.3  # right thruster turns the boat to port
    drifted, _ = settle((0.0, 0.0), current=(0.0, 0.3))
    np.testing.assert_allclose(drifted[:2], [0.0, 0.3 * 60.0], atol=1e-9)


def test_sampled_layouts_respect_the_spec() -> None:
    params = LayoutParams()
    rng = np.random.default_rng(0)
    for _ in range(50):
        layout = sample_layout(rng, params)
        obstacles = layout.obstacles
        assert 8 <= len(obstacles) <= 16
        assert np.all((obstacles[:, 2] >= 3.0) & (obstacles[:, 2] <= 10.0))
        assert 80.0 <= layout.straight_line_distance <= 160.0
        assert np.hypot(*layout.current) <= 0.3
        centres, radii = obstacles[:, :2], obstacles[:, 2]
        gaps = np.hypot(*(centres[:, None] - centres[None]).transpose(2, 0, 1))
        gaps -= radii[:, None] + radii[None]
        np.fill_diagonal(gaps, np.inf)
        assert gaps.min() >= 3.0
        for point in (layout.start[:2], layout.target):
            assert np.all(np.hypot(*(centres - point).T) - radii >= 8.0)
        assert np.all(np.abs(centres) + radii[:, None] <= 100.0)
        assert Layout.from_dict(layout.to_dict()).to_dict() == layout.to_dict()


def test_batched_simulator_grows_room_for_more_obstacles() -> None:
    many = open_lake(obstacles=[[x, 50.0, 2.0] for x in range(-80, 81, 8)])
    sim = BatchedUSV(2, TaskParams(), max_obstacles=16)
    sim.reset([1], [many])
    assert sim.max_obstacles == 21 and sim.mask[1].sum() == 21
