"""Replays of all seven tasks show the simulator's state of step t at frame t."""

from __future__ import annotations

import numpy as np
import pytest

from pcail.config import ENV_IDS
from pcail.envs import USV_ENV_ID
from pcail.replay.build import build_replay
from pcail.replay.poses import PENDULUM_LENGTH, PIVOT_HEIGHT, frame_poses
from pcail.replay.scene_file import read_replay
from pcail.replay.task_scenes import frame_period
from tests.pcail.replay.recorded import record

STEPS = 40


def rotate(wxyz: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``v`` turned by the unit quaternion ``wxyz``."""
    w, q = wxyz[0], np.asarray(wxyz[1:])
    return v + 2 * np.cross(q, np.cross(q, v) + w * v)


def wrap(angle: float) -> float:
    return float((angle + np.pi) % (2 * np.pi) - np.pi)


def assert_shows(env_id: str, poses: dict, truth) -> None:
    """The node poses of one frame against the simulator's view of that step."""
    if env_id == USV_ENV_ID:
        position, wxyz = poses["/main/boat"]
        np.testing.assert_allclose(position, [truth[0], truth[1], 0.0], atol=1e-9)
        heading = 2 * np.arctan2(wxyz[3], wxyz[0])
        assert abs(wrap(heading - truth[2])) < 1e-9
        np.testing.assert_allclose(
            rotate(wxyz, np.array([1.0, 0, 0]))[2], 0.0, atol=1e-12
        )
    elif env_id == "Pendulum-v1":
        position, wxyz = poses["/main/arm"]
        bob = position + rotate(wxyz, np.array([0.0, 0.0, PENDULUM_LENGTH]))
        cos, sin = truth
        np.testing.assert_allclose(bob, [-sin, 0.0, PIVOT_HEIGHT + cos], atol=1e-6)
    else:
        assert poses, "no body nodes"
        for name, (position, wxyz) in poses.items():
            xpos, xquat = truth[name.removeprefix("/main/")]
            np.testing.assert_allclose(position, xpos, atol=1e-9)
            np.testing.assert_allclose(wxyz, xquat, atol=1e-9)


@pytest.fixture(scope="module", params=ENV_IDS)
def episode(request):
    return record(request.param, STEPS, seed=1)


def test_every_frame_shows_the_simulator_state(episode) -> None:
    recording, truth = episode
    assert len(recording["states"][next(iter(recording["states"]))]) == len(truth)
    for t, seen in enumerate(truth):
        assert_shows(recording["env_id"], frame_poses(recording, t), seen)


def test_the_replay_file_holds_frame_t_from_t_dt(episode) -> None:
    recording, truth = episode
    env_id = recording["env_id"]
    dt = frame_period(env_id)
    scene = read_replay(build_replay(recording))
    assert scene.duration == pytest.approx(len(truth) * dt)
    for t in sorted({0, 1, len(truth) // 2, len(truth) - 1}):
        shown = scene.poses_at((t + 0.5) * dt)
        expected = frame_poses(recording, t)
        assert expected.keys() <= shown.keys()
        assert_shows(env_id, {k: shown[k] for k in expected}, truth[t])


def test_frame_poses_rejects_missing_frames(episode) -> None:
    recording, truth = episode
    with pytest.raises(IndexError):
        frame_poses(recording, len(truth))
