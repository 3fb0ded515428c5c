"""An upload of the plain documented arrays, with the task chosen in the form."""

from __future__ import annotations

import io

import numpy as np


def _npz(**arrays) -> bytes:
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()


def test_plain_obs_acts_episode_starts_upload_with_the_forms_task(api) -> None:
    rng = np.random.default_rng(0)
    data = _npz(
        obs=rng.normal(size=(30, 3)).astype(np.float32),
        acts=rng.uniform(-1, 1, size=(30, 1)).astype(np.float32),
        episode_starts=np.array([0, 10, 20]),
    )
    r = api.call(
        "POST",
        "/datasets/upload",
        files={"file": ("plain.npz", data)},
        data={"name": "plain", "env_id": "Pendulum-v1"},
    )
    assert r.status_code == 201, r.text
    row = r.json()
    assert (row["env_id"], row["n_transitions"], row["n_trajectories"]) == (
        "Pendulum-v1",
        30,
        3,
    )
    trajs = api.call("GET", f"/datasets/{row['id']}/trajectories").json()["data"]
    assert [t["length"] for t in trajs] == [10, 10, 10]


def test_bad_episode_starts_are_named(api) -> None:
    data = _npz(
        obs=np.zeros((10, 3)), acts=np.zeros((10, 1)), episode_starts=np.array([2, 5])
    )
    r = api.call(
        "POST",
        "/datasets/upload",
        files={"file": ("bad.npz", data)},
        data={"name": "bad", "env_id": "Pendulum-v1"},
    )
    assert r.status_code == 422
    assert "episode_starts: must begin with 0" in r.json()["detail"]
