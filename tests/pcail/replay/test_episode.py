"""Recordings in every stored form, and dataset trajectories, as replay episodes."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pcail.data.bundle import bundled_dataset_path
from pcail.data.dataset import Dataset
from pcail.data.generators.usv_operators import generate_operator_dataset
from pcail.envs import USV_ENV_ID
from pcail.recording_files import load_recording, save_recording
from pcail.replay.build import save_replay
from pcail.replay.episode import Episode, from_recording, from_trajectory
from pcail.replay.poses import frame_poses
from pcail.replay.scene_file import read_replay
from pcail.replay.task_scenes import ReplayError
from tests.pcail.replay.recorded import record


def as_stored_by_the_worker(recording: dict) -> dict:
    """The JSON round trip of ``pcail_workers.reporter.DatabaseReporter.on_rollout``."""
    return json.loads(json.dumps(recording, default=lambda a: a.tolist()))


@pytest.mark.parametrize("env_id", ["Hopper-v5", USV_ENV_ID])
def test_npz_and_json_recordings_replay_the_same(env_id, tmp_path) -> None:
    recording, _ = record(env_id, 12, seed=2)
    path = save_recording(tmp_path / "r.npz", recording)
    forms = [recording, load_recording(path), as_stored_by_the_worker(recording)]
    episodes = [from_recording(f) for f in forms]
    assert {e.n_frames for e in episodes} == {13}
    for t in (0, 12):
        poses = [frame_poses(e, t) for e in episodes]
        for other in poses[1:]:
            for name, (position, wxyz) in poses[0].items():
                np.testing.assert_allclose(other[name][0], position)
                np.testing.assert_allclose(other[name][1], wxyz)
    assert episodes[2].info["iteration"] == 3
    np.testing.assert_allclose(episodes[2].series["rews"], recording["rews"])
    if env_id == USV_ENV_ID:
        assert (
            episodes[2].layout
            == as_stored_by_the_worker(recording)["reset_info"]["layout"]
        )


def test_a_replay_saved_from_a_recording_file(tmp_path) -> None:
    recording, _ = record("Swimmer-v5", 10, seed=4)
    npz = save_recording(tmp_path / "rollouts/iter_000001.npz", recording)
    path = save_replay(tmp_path / "replays/iter_000001.viser", load_recording(npz))
    scene = read_replay(path.read_bytes())
    assert {"/main/torso", "/main/mid", "/main/back"} <= scene.node_names()
    assert scene.viser_version


def test_a_usv_demonstration_replays_its_poses_and_layout() -> None:
    data = generate_operator_dataset(n_trajectories=2, n_operators=1, seed=3)
    episode = from_trajectory(data, 1)
    rows = slice(int(data.episode_starts[1]), int(data.episode_ends[1]))
    assert episode.n_frames == rows.stop - rows.start
    assert episode.layout == data.traj_meta[1]["layout"]
    assert "confidence" not in episode.series
    assert episode.info["trajectory"] == 1
    x, y, _ = data.qpos[rows][7]
    np.testing.assert_allclose(frame_poses(episode, 7)["/main/boat"][0], [x, y, 0])
    with_truth = from_trajectory(data, 1, with_confidence=True)
    np.testing.assert_allclose(with_truth.series["confidence"], data.confidence[rows])


def test_pendulum_trajectories_without_qpos_use_the_observed_angle() -> None:
    data = Dataset.load(bundled_dataset_path("pendulum_mixture"))
    stripped = data.replace(qpos=None, qvel=None)
    for source in (data, stripped):
        episode = from_trajectory(source, 0)
        np.testing.assert_allclose(
            episode.states["qpos"][:, 0], data.qpos[: episode.n_frames, 0], atol=1e-5
        )


def test_unreplayable_episodes_are_refused() -> None:
    data = Dataset.load(bundled_dataset_path("pendulum_mixture"))
    with pytest.raises(ReplayError, match="trajectory"):
        from_trajectory(data, data.n_trajectories)
    hopper = Dataset(
        obs=np.zeros((3, 11)),
        acts=np.zeros((3, 3)),
        episode_starts=np.array([0]),
        env_id="Hopper-v5",
    )
    with pytest.raises(ReplayError, match="qpos"):
        from_trajectory(hopper, 0)
    with pytest.raises(ReplayError, match="layout"):
        Episode(USV_ENV_ID, {"pose": np.zeros((2, 3))})
    with pytest.raises(ReplayError, match="no replay"):
        Episode("CartPole-v1", {"qpos": np.zeros((2, 1))})
    with pytest.raises(ReplayError, match="steps"):
        Episode("Pendulum-v1", {"qpos": np.zeros((2, 1))}, {"rews": np.zeros(3)})
