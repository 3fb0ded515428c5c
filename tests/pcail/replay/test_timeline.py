"""Per-frame values beside a replay, and scenes with a ghost overlay."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pcail.data.generators.usv_operators import generate_operator_dataset
from pcail.envs import USV_ENV_ID
from pcail.replay.build import build_replay
from pcail.replay.episode import Episode, from_trajectory
from pcail.replay.poses import GHOST, MAIN, frame_poses
from pcail.replay.scene_file import read_replay
from pcail.replay.task_scenes import ReplayError, frame_period
from pcail.replay.timeline import timeline
from tests.pcail.replay.recorded import record


def series(line: dict) -> dict[str, list]:
    return {s["key"]: s["values"] for s in line["series"]}


def test_return_so_far_and_step_values_per_frame() -> None:
    rews = np.array([1.0, 2.0, 4.0])
    episode = Episode(
        "Pendulum-v1",
        {"qpos": np.zeros((4, 1))},
        {"rews": rews, "learned_rews": np.array([0.5, np.nan, 0.25])},
        info={"iteration": 7},
    )
    line = json.loads(json.dumps(timeline(episode), allow_nan=False))
    assert line["frames"] == 4
    assert line["dt"] == pytest.approx(0.05)
    assert line["follow"] is None
    assert line["nodes"] == ["/main/arm"]
    assert line["info"] == {"iteration": 7}
    values = series(line)
    assert values["return"] == [0.0, 1.0, 3.0, 7.0]
    assert values["rews"] == [1.0, 2.0, 4.0, None]
    assert values["learned_rews"] == [0.5, None, 0.25, None]
    assert [s["label"] for s in line["series"]] == [
        "Return so far",
        "Reward",
        "Learned reward",
    ]


@pytest.fixture(scope="module")
def demo() -> Episode:
    data = generate_operator_dataset(n_trajectories=1, n_operators=1, seed=4)
    return from_trajectory(data, 0)


def test_a_policy_episode_with_a_demonstration_ghost(demo) -> None:
    recording, _ = record(USV_ENV_ID, 30, seed=5)
    main = Episode(
        USV_ENV_ID,
        recording["states"],
        {"rews": recording["rews"]},
        layout=demo.layout,
    )
    n = max(main.n_frames, demo.n_frames)
    line = timeline(main, ghost=demo)
    assert line["frames"] == n
    assert line["follow"]["node"] == "/main/boat"
    assert line["nodes"] == ["/ghost/boat", "/main/boat"]
    values = series(line)
    assert values["return"][-1] == pytest.approx(float(np.sum(recording["rews"])))
    # A demonstration has no state after its last step: its return stops short.
    assert values["ghost.return"][-1] == pytest.approx(
        float(np.sum(demo.series["rews"][:-1]))
    )
    scene = read_replay(build_replay(main, ghost=demo, beams=False))
    dt = frame_period(USV_ENV_ID)
    assert scene.duration == pytest.approx(n * dt)
    late = scene.poses_at((n - 0.5) * dt)
    for prefix, episode in ((MAIN, main), (GHOST, demo)):
        expected = frame_poses(episode, episode.n_frames - 1, prefix)[f"{prefix}/boat"]
        np.testing.assert_allclose(late[f"{prefix}/boat"][0], expected[0])
    names = scene.node_names()
    assert f"{GHOST}/trail/{demo.n_frames - 1:04d}" in names
    assert f"{MAIN}/trail/{main.n_frames - 1:04d}" in names
    assert f"{MAIN}/boat/beams" not in names
    obstacles = {n for n in names if n.startswith("/lake/obstacles/")}
    assert len(obstacles) == len(demo.layout["obstacles"])


def test_the_usv_scene_draws_beams_and_a_growing_trail() -> None:
    recording, truth = record(USV_ENV_ID, 6, seed=6)
    scene = read_replay(build_replay(recording))
    dt = frame_period(USV_ENV_ID)
    beams = [
        t
        for t, m in scene.messages
        if m.get("name") == "/main/boat/beams" and "props" in m
    ]
    assert len(beams) == len(truth)
    trail = {
        m["name"]: t
        for t, m in scene.messages
        if m.get("name", "").startswith("/main/trail/") and "props" in m
    }
    assert sorted(trail.values()) == pytest.approx(
        [k * dt for k in range(1, len(truth))]
    )


def test_a_ghost_must_be_of_the_same_task(demo) -> None:
    recording, _ = record("Pendulum-v1", 3)
    with pytest.raises(ReplayError, match="ghost"):
        build_replay(recording, ghost=demo)


def test_mujoco_ghosts_are_drawn_translucent() -> None:
    main, _ = record("HalfCheetah-v5", 5, seed=1)
    ghost, _ = record("HalfCheetah-v5", 8, seed=2)
    scene = read_replay(build_replay(main, ghost=ghost))
    ghost_meshes = [
        m
        for _, m in scene.messages
        if m.get("name", "").startswith(f"{GHOST}/") and m["type"] == "MeshMessage"
    ]
    assert ghost_meshes and all(m["props"]["opacity"] < 1 for m in ghost_meshes)
    assert not [
        n for n in scene.node_names() if n.startswith(f"{GHOST}/") and "plane" in n
    ]
    line = timeline(main, ghost=ghost)
    assert line["frames"] == 9
    assert series(line)["return"][-1] == pytest.approx(float(np.sum(main["rews"])))
