"""The public Python API and the trackers, on a user's own task and data.

One tiny run (PointMass from examples/, 512 timesteps, in-memory
trajectories, all three trackers) is read back by each tool's own reader.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

import pcail
from pcail.config import ConfigError

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ENV_ID = "point_mass:PointMass-v0"
TINY = {
    "algo": "gail",
    "total_timesteps": 512,
    "eval_every": 1,
    "eval_episodes": 1,
    "checkpoint_every": 0,
    "ppo": {"n_envs": 1, "n_steps": 256, "batch_size": 64, "n_epochs": 2},
    "params": {"disc_updates": 2},
}


def _trajectories(n: int = 4) -> list[dict[str, object]]:
    sys.path.insert(0, str(EXAMPLES))
    from point_mass import PointMass, expert_action

    env, out = PointMass(), []
    for i in range(n):
        obs, _ = env.reset(seed=i)
        states, acts = [obs], []
        for _ in range(30):
            act = expert_action(obs)
            obs, *_ = env.step(act)
            states.append(obs)
            acts.append(act)
        out.append({"obs": np.array(states), "acts": np.array(acts), "terminal": False})
    return out


@pytest.fixture(scope="module")
def tracked(tmp_path_factory):
    pytest.importorskip("tensorboard")
    pytest.importorskip("mlflow")
    pytest.importorskip("wandb")
    root = tmp_path_factory.mktemp("api")
    env = pytest.MonkeyPatch()
    env.setenv("MLFLOW_TRACKING_URI", f"sqlite:///{root / 'mlflow.db'}")
    env.setenv("WANDB_MODE", "offline")
    env.setenv("WANDB_SILENT", "true")
    env.delenv("WANDB_API_KEY", raising=False)
    env.syspath_prepend(str(EXAMPLES))
    result = pcail.train(
        TINY,
        demos=_trajectories(),
        env=ENV_ID,
        out_dir=root / "run",
        log=["tensorboard", "mlflow", "wandb"],
    )
    yield result, root
    env.undo()


def test_train_returns_policy_reward_metrics_and_folder(tracked):
    result, _ = tracked
    assert result.config.env_id == ENV_ID and result.config.ppo.n_envs == 1
    assert result.iterations == 2 and result.timesteps == 512
    assert [m["step"] for m in result.metrics if "eval/return_mean" in m]
    obs = np.zeros((3, 2), np.float32)
    acts = result.policy(obs)
    assert acts.shape == (3, 1) and np.all(np.abs(acts) <= 1.0 + 1e-6)
    rew = result.reward(obs, np.zeros((3, 1)), obs, np.zeros(3))
    assert rew.shape == (3,) and np.all(rew > 0)  # -log D > 0
    task = json.loads((result.run_dir / "task.json").read_text())
    assert task["ppo_defaults"] == "generic" and task["obs_shape"] == [2]
    assert (result.run_dir / "demos.npz").is_file()
    assert result.config.dataset == str(result.run_dir / "demos.npz")


def test_reloaded_policy_and_reward_match_the_trained_ones(tracked):
    result, _ = tracked
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(5, 2)).astype(np.float32)
    acts = rng.uniform(-1, 1, size=(5, 1)).astype(np.float32)
    np.testing.assert_allclose(
        pcail.load_policy(result.run_dir)(obs), result.policy(obs)
    )
    reward = pcail.load_reward(result.run_dir)
    np.testing.assert_allclose(
        reward(obs, acts, obs, np.zeros(5)), result.reward(obs, acts, obs, np.zeros(5))
    )
    assert reward(obs[:1], acts[:1], obs[:1], np.zeros(1)).shape == (1,)
    with pytest.raises(ValueError, match=r"obs must be \(batch, 2\)"):
        reward(np.zeros((2, 3)), acts[:2], obs[:2], np.zeros(2))
    # The learned reward tells the demonstrations from random actions apart
    # only after training; here it is enough that it depends on the action.
    assert not np.allclose(
        reward(obs, acts, obs, np.zeros(5)), reward(obs, -acts, obs, np.zeros(5))
    )


def test_evaluate_runs_the_shared_protocol(tracked):
    result, _ = tracked
    metrics = pcail.evaluate(result.run_dir, episodes=2)
    assert 0 < metrics["eval/length_mean"] <= 100  # the registration's limit
    assert metrics["eval/return_mean"] < 0  # every step costs -(x^2 + 0.1 a^2)
    assert set(metrics) == {"eval/return_mean", "eval/return_std", "eval/length_mean"}


def test_tensorboard_events_read_back(tracked):
    from tensorboard.backend.event_processing.event_accumulator import (
        EventAccumulator,
    )

    result, _ = tracked
    events = EventAccumulator(str(result.run_dir / "tensorboard"))
    events.Reload()
    tags = set(events.Tags()["scalars"])
    assert {"eval/return_mean", "disc/loss", "gen/approx_kl", "result/score"} <= tags
    logged = [m["eval/return_mean"] for m in result.metrics if "eval/return_mean" in m]
    read = [e.value for e in events.Scalars("eval/return_mean")]
    np.testing.assert_allclose(read, logged, rtol=1e-6)
    assert events.Scalars("result/score")[0].value == pytest.approx(result.score)


def test_mlflow_run_reads_back(tracked):
    from mlflow.tracking import MlflowClient

    result, root = tracked
    client = MlflowClient(f"sqlite:///{root / 'mlflow.db'}")
    experiment = client.get_experiment_by_name("pcail")
    (run,) = client.search_runs([experiment.experiment_id])
    assert run.info.status == "FINISHED"
    assert run.data.params["algo"] == "gail"
    assert run.data.params["ppo.n_steps"] == "256"
    assert run.data.metrics["result/score"] == pytest.approx(result.score)
    history = client.get_metric_history(run.info.run_id, "disc/loss")
    logged = [(m["step"], m["disc/loss"]) for m in result.metrics if "disc/loss" in m]
    assert [h.step for h in history] == [step for step, _ in logged]
    assert [h.value for h in history] == pytest.approx([v for _, v in logged])


def test_wandb_offline_run_reads_back(tracked):
    from tests.pcail.wandb_records import read_run

    result, _ = tracked
    (path,) = (result.run_dir / "wandb").glob("offline-run-*/run-*.wandb")
    run = read_run(path)
    assert run["config"]["algo"] == "gail"
    assert run["summary"]["result/score"] == pytest.approx(result.score)
    logged = [m["eval/return_mean"] for m in result.metrics if "eval/return_mean" in m]
    read = [h["eval/return_mean"] for h in run["history"] if "eval/return_mean" in h]
    assert read == pytest.approx(logged)


def test_missing_tracker_package_names_the_extra(monkeypatch, tmp_path):
    from pcail.trackers import open_trackers

    config = pcail.make_config({"algo": "gail", "env_id": "Pendulum-v1"})
    monkeypatch.setitem(sys.modules, "mlflow", None)  # import mlflow now fails
    with pytest.raises(ConfigError, match=r"pip install 'pcail\[mlflow\]'"):
        open_trackers("tensorboard,mlflow", config, tmp_path)
    assert not (tmp_path / "tensorboard").exists()  # nothing opened before
    with pytest.raises(ConfigError, match="unknown tracker 'neptune'"):
        open_trackers("neptune", config, tmp_path)


def test_train_without_demos_or_dataset_is_an_error(tmp_path):
    with pytest.raises(ConfigError, match="dataset: give a dataset"):
        pcail.train({"algo": "gail", "env_id": "Pendulum-v1"}, out_dir=tmp_path)


def test_airls_exported_reward_is_its_shaped_reward(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(EXAMPLES))
    result = pcail.train(
        {**TINY, "algo": "airl", "total_timesteps": 256, "ppo": {**TINY["ppo"]}},
        demos=_trajectories(2),
        env=ENV_ID,
        out_dir=tmp_path / "airl",
    )
    meta = json.loads((result.run_dir / "reward.json").read_text())
    assert meta["algo"] == "airl" and meta["formula"].startswith("f(s, a, s')")
    obs = np.zeros((2, 2), np.float32)
    f = result.reward(obs, np.zeros((2, 1)), obs, np.zeros(2))
    assert f.shape == (2,) and np.isfinite(f).all()


def test_a_run_with_an_absorbing_state_per_end_logs_both_sides_and_exports_it(
    tmp_path, monkeypatch
):
    monkeypatch.syspath_prepend(str(EXAMPLES))
    from point_mass import PointMass

    env, pushed_out = PointMass(), []
    for i in range(3):  # demonstrations that end: pushed until |x| > 2
        obs, _ = env.reset(seed=i)
        states, acts, terminated = [obs], [], False
        while not terminated:
            obs, _, terminated, *_ = env.step(np.ones(1, np.float32))
            states.append(obs)
            acts.append(np.ones(1, np.float32))
        pushed_out.append(
            {"obs": np.array(states), "acts": np.array(acts), "terminal": True}
        )
    result = pcail.train(
        {**TINY, "episode_ends": "absorbing-by-end"},
        demos=pushed_out,
        env=ENV_ID,
        out_dir=tmp_path / "by-end",
    )
    logged = [m for m in result.metrics if "disc/absorbing_demo" in m]
    assert len(logged) == 2 and all(
        0.0 < m["disc/absorbing_demo"] < 1.0 for m in logged
    )
    meta = json.loads((result.run_dir / "reward.json").read_text())
    assert meta["absorbing"] and meta["absorbing_by_end"]
    obs = np.array([[2.5, 1.0], [-2.5, -1.0]], np.float32)
    rew = result.reward(obs, np.ones((2, 1)), obs, np.ones(2))  # two terminal steps
    assert rew.shape == (2,) and np.isfinite(rew).all()
