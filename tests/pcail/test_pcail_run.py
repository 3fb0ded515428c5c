"""PCAIL in a run: the schedule reads real, raw returns; the promise's R^2 and
the targets per label group are reported; simulated labels are binary."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from pcail.config import PPO_DEFAULTS, AlgoParams, TrainConfig
from pcail.data.loading import load_dataset
from pcail.reporting import read_metrics
from pcail.run_inputs import step_labels
from pcail.trainer.setup import return_range
from pcail.training import run

PARAMS = AlgoParams(
    assess_pretrain_steps=20,
    assess_updates=4,
    disc_updates=2,
    promise_horizon=2,
    promise_anchors=200,
)


def config(peer_demos: Path, n_steps: int, **kw) -> TrainConfig:
    return TrainConfig(
        algo="pcail",
        env_id="Pendulum-v1",
        dataset=str(peer_demos / "pn-gail/Pendulum-v1_mixture.npy"),
        ppo=dataclasses.replace(PPO_DEFAULTS["Pendulum-v1"], n_steps=n_steps),
        params=PARAMS,
        eval_every=100,
        eval_episodes=1,
        **kw,
    )


def test_pendulum_return_range_is_the_demonstrations(peer_demos):
    data = load_dataset(peer_demos / "pn-gail/Pendulum-v1_mixture.npy")
    low, high = return_range(data, "Pendulum-v1")
    # PN-GAIL's five trajectories: about -801 (worst) to -114 (optimal)
    assert -850 < low < -750 and -130 < high < -100
    pairs = load_dataset(peer_demos / "2iwil/Hopper-v2_mixture.npy")
    low, high = return_range(pairs, "Hopper-v5")  # no rewards: random -> expert
    assert low < 100 and high > 3000


def test_schedule_waits_for_a_real_return_and_reads_it_raw(peer_demos, tmp_path):
    # 4 envs x 128 steps: no 200-step Pendulum episode ends in iteration 0
    cfg = config(peer_demos, 128, total_timesteps=3 * 512)
    run(cfg, out_dir=tmp_path)
    rows = read_metrics(tmp_path / "metrics.jsonl")
    assert "rollout/return_mean" not in rows[0]
    assert rows[0]["schedule/alpha"] == 1.0 and "schedule/return" not in rows[0]
    assert "schedule/rbar" not in rows[0]
    first = next(r for r in rows if "rollout/return_mean" in r)
    # the paper's "return at iteration k", as measured (Eq. 9-11)
    assert first["schedule/return"] == pytest.approx(first["rollout/return_mean"])
    assert first["schedule/rbar"] == pytest.approx(first["schedule/return"])


def test_the_demo_range_option_reads_the_return_scaled(peer_demos, tmp_path):
    params = dataclasses.replace(PARAMS, progress_scale="demo_range")
    cfg = dataclasses.replace(
        config(peer_demos, 128, total_timesteps=3 * 512), params=params
    )
    run(cfg, out_dir=tmp_path)
    rows = read_metrics(tmp_path / "metrics.jsonl")
    assert "rollout/return_mean" not in rows[0]
    assert rows[0]["schedule/alpha"] == 1.0 and "schedule/return" not in rows[0]
    assert "schedule/rbar" not in rows[0]
    data = load_dataset(cfg.dataset)
    low, high = return_range(data, "Pendulum-v1")
    first = next(r for r in rows if "rollout/return_mean" in r)
    expected = (first["rollout/return_mean"] - low) / (high - low)
    assert first["schedule/return"] == pytest.approx(expected)
    assert first["schedule/rbar"] == pytest.approx(expected)  # R_0 is real


def test_promise_r2_and_targets_per_label_group(peer_demos, tmp_path):
    run(config(peer_demos, 256, total_timesteps=6 * 1024), out_dir=tmp_path)
    rows = read_metrics(tmp_path / "metrics.jsonl")
    # R^2 and the promise head's training wait for H = 2 iterations of evidence
    assert all("assess/promise_r2" not in r for r in rows[:2])
    assert all("assess/promise_loss" not in r for r in rows[:2])
    assert all("assess/promise_loss" in r for r in rows[2:])
    r2 = [r["assess/promise_r2"] for r in rows if "assess/promise_r2" in r]
    assert r2 and all(np.isfinite(v) and v <= 1.0 for v in r2)
    last = rows[-1]
    for group in ("optimal", "suboptimal", "unlabeled"):
        assert 0.0 <= last[f"assess/target_mean_{group}"] <= 1.0
        assert 0.0 <= last[f"assess/conf_mean_{group}"] <= 1.0
    # while alpha is 1 the targets are 1 - p: the prior p0 = 0.8 leans expert
    assert rows[0]["schedule/alpha"] == 1.0
    assert rows[0]["assess/target_mean"] == pytest.approx(0.2, abs=0.05)
    log = (tmp_path / "run.log").read_text()
    assert "promise target 'fixed_disc' on 200 anchors (40 held out" in log


def test_simulated_labels_are_binary_unless_soft(peer_demos):
    cfg = config(peer_demos, 256)
    data = load_dataset(cfg.dataset)
    labels = step_labels(cfg, data)
    seen = labels[~np.isnan(labels)]
    assert set(np.unique(seen)) <= {0.0, 1.0} and len(seen) == 200
    # the optimal trajectory (confidence 1.0) is 1, the others (<= 0.51) are 0
    conf = data.confidence[~np.isnan(labels)]
    assert np.array_equal(seen, (conf >= 0.9).astype(float))
    soft = step_labels(dataclasses.replace(cfg, soft_labels=True), data)
    np.testing.assert_allclose(soft[~np.isnan(soft)], conf, rtol=1e-6)
    both = step_labels(dataclasses.replace(cfg, stratified_labels=True), data)
    assert np.sum(both == 1) == 40 and np.sum(both == 0) == 160
