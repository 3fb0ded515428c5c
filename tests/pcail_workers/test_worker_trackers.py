"""PCAIL_TRACKERS: a worker sends each run's metrics to the trackers too."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pcail_service.testing import make_settings, start_api

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_worker_writes_tensorboard_events_of_a_run(tmp_path, monkeypatch) -> None:
    pytest.importorskip("tensorboard")
    from tensorboard.backend.event_processing.event_accumulator import (
        EventAccumulator,
    )

    from pcail_workers.execution import execute

    monkeypatch.syspath_prepend(str(EXAMPLES))
    rng = np.random.default_rng(0)
    dataset = tmp_path / "demos.npz"
    obs = rng.uniform(-1, 1, size=(60, 2))
    np.savez(dataset, obs=obs, acts=np.clip(-2 * obs[:, :1], -1, 1))
    settings = make_settings(
        tmp_path,
        f"sqlite:///{tmp_path / 'db.sqlite'}",
        trackers=["tensorboard"],
        allowed_envs=["point_mass:*"],
    )
    api = start_api(settings)
    config = {
        "algo": "gail",
        "env_id": "point_mass:PointMass-v0",
        "dataset": str(dataset),
        "total_timesteps": 256,
        "eval_every": 1,
        "eval_episodes": 1,
        "checkpoint_every": 0,
        "ppo": {"n_envs": 1, "n_steps": 256, "batch_size": 64, "n_epochs": 1},
    }
    with api.client:
        r = api.call("POST", "/runs", json={"config": config})
        assert r.status_code == 202, r.text
        run = r.json()
        assert execute(settings, run["id"], run["attempt"], "test-worker") == (
            "succeeded"
        )
        done = api.call("GET", f"/runs/{run['id']}").json()
    (events_dir,) = settings.artifacts_root.rglob("tensorboard")
    events = EventAccumulator(str(events_dir))
    events.Reload()
    assert events.Scalars("result/score")[0].value == pytest.approx(done["score"])
    assert "disc/loss" in events.Tags()["scalars"]
