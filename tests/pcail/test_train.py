"""Every method end to end on tiny budgets, resume, stop, determinism, errors."""

from __future__ import annotations

import dataclasses
import json
import math
import shutil
from pathlib import Path

import pytest

from pcail.algorithms import METHODS
from pcail.algorithms.base import MethodError
from pcail.config import (
    ALGORITHMS,
    DISC_ENTROPY_BONUS,
    DISC_GRAD_PENALTY,
    PPO_DEFAULTS,
    AlgoParams,
    ConfigError,
    PPOParams,
    TrainConfig,
)
from pcail.methods import method_spec
from pcail.reporting import NullReporter, read_metrics
from pcail.training import run

TINY = AlgoParams(
    assess_pretrain_steps=20,
    assess_updates=2,
    promise_horizon=1,  # the promise head trains from the second iteration
    classifier_steps=20,
    disc_updates=2,
    wgail_every=1,
    bc_steps=40,
    bc_eval_every=20,
)
COMMON = {
    "time/iteration",
    "time/timesteps",
    "time/wall_s",
    "perf/steps_per_s",
    "disc/loss",
    "disc/expert_mean",
    "disc/policy_mean",
    "disc/accuracy",
    "disc/policy_median",
    "gen/value_loss",
    "gen/approx_kl",
}
EVAL = {"eval/return_mean", "eval/return_std"}
SCHEDULE = {"schedule/alpha", "schedule/rho", "schedule/rbar", "schedule/return"}
ASSESS = {"assess/conf_mean", "assess/target_mean", "assess/conf_loss"}
PROMISE = {"assess/promise_mean", "assess/promise_loss"}


# Tests keep iterations short (1024 transitions); benchmarks use the defaults.
PENDULUM_PPO = dataclasses.replace(PPO_DEFAULTS["Pendulum-v1"], n_steps=256)


def pendulum(peer_demos: Path, algo: str, **kw) -> TrainConfig:
    kw.setdefault("ppo", PENDULUM_PPO)
    return TrainConfig(
        algo=algo,
        env_id="Pendulum-v1",
        dataset=str(peer_demos / "pn-gail/Pendulum-v1_mixture.npy"),
        total_timesteps=kw.pop("total_timesteps", 2048),
        eval_every=2,
        eval_episodes=1,
        params=TINY,
        **kw,
    )


def hopper(peer_demos: Path, algo: str) -> TrainConfig:
    return TrainConfig(
        algo=algo,
        env_id="Hopper-v5",
        dataset=str(peer_demos / "2iwil/Hopper-v2_mixture.npy"),
        total_timesteps=1024,
        eval_every=2,
        eval_episodes=1,
        ppo=PPOParams(n_steps=512, n_epochs=2),
        params=TINY,
    )


def expected_keys(algo: str, structured: bool) -> set[str]:
    if algo in ("bc", "bc-conf"):
        return EVAL | {"bc/nll", "time/iteration"}
    keys = COMMON | EVAL
    if algo.startswith("pcail"):
        keys |= ASSESS | ({"assess/cons_loss"} if structured else set())
    if algo in ("pcail", "pcail-s"):
        keys |= PROMISE | {"schedule/alpha"}
    if algo == "pcail":
        keys |= SCHEDULE
    if algo == "wgail":
        keys |= {"assess/weight_max", "assess/weight_ess"}
    if algo in METHODS and method_spec(algo).reads_labels:
        keys |= {"disc/labeled_optimal_median", "disc/labeled_suboptimal_median"}
    return keys


@pytest.mark.parametrize("algo", ALGORITHMS)
def test_every_method_on_pendulum(peer_demos, tmp_path, algo):
    result = run(pendulum(peer_demos, algo), out_dir=tmp_path)
    metrics = read_metrics(tmp_path / "metrics.jsonl")
    assert len(metrics) == result.iterations >= 2
    seen = set().union(*metrics)
    missing = expected_keys(algo, structured=True) - seen
    assert not missing, missing
    if algo != "pcail":
        assert not (SCHEDULE - {"schedule/alpha"}) & seen
    if algo not in ("bc", "bc-conf"):
        assert metrics[-1]["time/timesteps"] == 2048
        assert (tmp_path / "policy.zip").exists()
    assert json.loads((tmp_path / "result.json").read_text())["score"] == result.score
    evals = [m["eval/return_mean"] for m in metrics if "eval/return_mean" in m]
    assert result.score == pytest.approx(sum(evals[-5:]) / len(evals[-5:]))


class _Progress(NullReporter):
    def __init__(self) -> None:
        self.seen: list[tuple[int, int]] = []

    def on_progress(self, done: int, total: int) -> None:
        self.seen.append((done, total))


@pytest.mark.parametrize(("algo", "total"), [("gail", 2048), ("bc", 40)])
def test_progress_counts_to_the_configs_progress_total(
    peer_demos, tmp_path, algo, total
):
    """Environment steps (2 iterations of 4 x 256), or BC's gradient steps."""
    config = pendulum(peer_demos, algo, total_timesteps=1500)
    progress = _Progress()
    run(config, out_dir=tmp_path, reporter=progress)
    assert config.progress_total == total
    assert {t for _, t in progress.seen} == {total}
    assert progress.seen[-1][0] == total


@pytest.mark.parametrize("algo", [a for a in ALGORITHMS if a != "airl"])
def test_every_method_on_hopper_pairs(peer_demos, tmp_path, algo):
    result = run(hopper(peer_demos, algo), out_dir=tmp_path)
    metrics = read_metrics(tmp_path / "metrics.jsonl")
    seen = set().union(*metrics)
    missing = expected_keys(algo, structured=False) - seen
    assert not missing, missing
    assert "assess/cons_loss" not in seen  # bare pairs: no consistency term
    assert result.iterations == len(metrics)


def test_airl_refuses_pairs_without_next_states(peer_demos, tmp_path):
    with pytest.raises(MethodError, match="needs next states"):
        run(hopper(peer_demos, "airl"), out_dir=tmp_path)


class StopAfter(NullReporter):
    def __init__(self, iterations: int) -> None:
        self.seen, self.iterations = 0, iterations

    def on_metrics(self, step, metrics):
        self.seen += 1

    def should_stop(self) -> bool:
        return self.seen >= self.iterations


class CrashAt(NullReporter):
    def __init__(self, step: int) -> None:
        self.step = step

    def on_metrics(self, step, metrics):
        if step == self.step:
            raise RuntimeError("worker died")


def test_should_stop_ends_the_run_with_metrics_kept(peer_demos, tmp_path):
    result = run(
        pendulum(peer_demos, "pcail", total_timesteps=8192),
        out_dir=tmp_path,
        reporter=StopAfter(2),
    )
    assert result.stopped and result.iterations == 2
    assert [m["step"] for m in read_metrics(tmp_path / "metrics.jsonl")] == [0, 1]
    assert result.timesteps == 2048


def test_resume_after_interruption_continues_the_series(peer_demos, tmp_path):
    config = pendulum(peer_demos, "pcail", total_timesteps=4096, checkpoint_every=1)
    with pytest.raises(RuntimeError, match="worker died"):
        run(config, out_dir=tmp_path, reporter=CrashAt(2))
    result = run(config, out_dir=tmp_path, resume=True)
    metrics = read_metrics(tmp_path / "metrics.jsonl")
    assert [m["step"] for m in metrics] == [0, 1, 2, 3]
    assert [m["time/timesteps"] for m in metrics] == [1024, 2048, 3072, 4096]
    assert result.timesteps == 4096 and not result.stopped
    assert metrics[-1]["schedule/rbar"] != metrics[1]["schedule/rbar"]


@pytest.mark.parametrize("killed", ["between the renames", "before the clean-up"])
def test_resume_survives_a_checkpoint_swap_cut_short(peer_demos, tmp_path, killed):
    """A kill inside the swap (``latest`` -> ``old``, ``tmp`` -> ``latest``)
    loses no checkpoint and does not break the next one."""
    config = pendulum(peer_demos, "gail", total_timesteps=4096, checkpoint_every=1)
    with pytest.raises(RuntimeError, match="worker died"):
        run(config, out_dir=tmp_path, reporter=CrashAt(2))
    latest = tmp_path / "checkpoints" / "latest"
    if killed == "between the renames":
        latest.rename(latest.with_name("old"))
    else:
        shutil.copytree(latest, latest.with_name("old"))
    result = run(config, out_dir=tmp_path, resume=True)
    assert result.timesteps == 4096
    assert [m["step"] for m in read_metrics(tmp_path / "metrics.jsonl")] == [0, 1, 2, 3]
    assert "resumed at iteration 2" in (tmp_path / "run.log").read_text()
    assert not latest.with_name("old").exists()


def test_resume_without_checkpoint_starts_fresh(peer_demos, tmp_path):
    result = run(pendulum(peer_demos, "gail"), out_dir=tmp_path, resume=True)
    assert result.iterations == 2
    log = (tmp_path / "run.log").read_text()
    assert "no checkpoint" in log and "starting over" in log
    assert "resumed at" not in log


def _comparable(path: Path) -> list[dict]:
    return [
        {k: v for k, v in m.items() if not k.startswith(("time/wall", "perf/"))}
        for m in read_metrics(path)
    ]


@pytest.mark.parametrize("algo", ["pcail", "2iwil"])
def test_same_config_and_seed_give_the_same_metrics(peer_demos, tmp_path, algo):
    config = pendulum(peer_demos, algo)
    run(config, out_dir=tmp_path / "a")
    run(config, out_dir=tmp_path / "b")
    assert _comparable(tmp_path / "a/metrics.jsonl") == _comparable(
        tmp_path / "b/metrics.jsonl"
    )
    other = pendulum(peer_demos, algo, seed=1)
    run(other, out_dir=tmp_path / "c")
    assert _comparable(tmp_path / "a/metrics.jsonl") != _comparable(
        tmp_path / "c/metrics.jsonl"
    )


@pytest.mark.parametrize(
    ("data", "field", "message"),
    [
        (
            {"algo": "nope", "env_id": "Hopper-v5", "dataset": "x"},
            "algo",
            "unknown algorithm",
        ),
        (
            {"algo": "gail", "env_id": "Hopper-v9", "dataset": "x"},
            "env_id",
            "unknown environment",
        ),
        (
            {"algo": "gail", "env_id": "Hopper-v5", "dataset": "x", "lr": 1},
            "lr",
            "unknown field",
        ),
        (
            {"algo": "gail", "env_id": "Hopper-v5", "dataset": "x", "seed": "0"},
            "seed",
            "integer",
        ),
        (
            {
                "algo": "gail",
                "env_id": "Hopper-v5",
                "dataset": "x",
                "params": {"alpha0": 2.0},
            },
            "params.alpha0",
            "[0, 1]",
        ),
        (
            {
                "algo": "gail",
                "env_id": "Hopper-v5",
                "dataset": "x",
                "ppo": {"n_steps": 0},
            },
            "ppo.n_steps",
            "> 0",
        ),
        (
            {
                "algo": "gail",
                "env_id": "Swimmer-v5",
                "dataset": "x",
                "params": {"disc_grad_penalty": -1.0},
            },
            "params.disc_grad_penalty",
            ">= 0",
        ),
        (
            {"algo": "pngail", "env_id": "Ant-v5", "dataset": "x"}
            | {"params": {"disc_entropy_bonus": -0.5}},
            "params.disc_entropy_bonus",
            ">= 0",
        ),
        ({"algo": "gail", "env_id": "Hopper-v5"}, "dataset", "missing"),
    ],
)
def test_bad_config_names_the_field(data, field, message):
    with pytest.raises(ConfigError) as info:
        TrainConfig.from_dict(data)
    assert info.value.field == field
    assert message in str(info.value) and str(info.value).startswith(field)


def test_config_round_trips_through_json():
    config = TrainConfig(
        algo="pcail", env_id="Swimmer-v5", dataset="d.npz", tags=("a",)
    )
    assert TrainConfig.from_json(config.to_json()) == config
    assert config.ppo_params.gamma == 0.9999  # per-environment default
    assert config.n_iterations == 489


def test_gradient_penalty_takes_the_tasks_default_unless_given():
    def penalty(env_id: str, **params: float) -> float | None:
        config = TrainConfig.from_dict(
            {"algo": "gail", "env_id": env_id, "dataset": "d", "params": params}
        )
        return config.params.disc_grad_penalty

    assert penalty("Swimmer-v5") == DISC_GRAD_PENALTY["Swimmer-v5"] > 0
    assert penalty("HalfCheetah-v5") == DISC_GRAD_PENALTY["HalfCheetah-v5"] > 0
    assert penalty("Hopper-v5") == 0.0
    assert penalty("Swimmer-v5", disc_grad_penalty=0.0) == 0.0
    assert penalty("Hopper-v5", disc_grad_penalty=2.5) == 2.5
    assert penalty("Swimmer-v5", disc_lr=1e-4) == DISC_GRAD_PENALTY["Swimmer-v5"]


def test_the_entropy_bonus_takes_the_tasks_default_unless_given():
    def bonus(env_id: str, **params: float) -> float | None:
        config = TrainConfig.from_dict(
            {"algo": "gail", "env_id": env_id, "dataset": "d", "params": params}
        )
        return config.params.disc_entropy_bonus

    for env_id in DISC_ENTROPY_BONUS:
        assert bonus(env_id) == DISC_ENTROPY_BONUS[env_id]
        assert bonus(env_id, disc_entropy_bonus=0.5) == 0.5


def test_hopper_and_walker2d_feed_ppo_the_learned_reward_unscaled_by_default():
    def scaled(env_id: str) -> bool:
        config = TrainConfig.from_dict(
            {"algo": "gail", "env_id": env_id, "dataset": "d"}
        )
        return config.ppo_params.norm_reward

    assert not scaled("Hopper-v5") and not scaled("Walker2d-v5")  # measured
    assert scaled("Pendulum-v1") and scaled("Swimmer-v5") and scaled("Ant-v5")


def test_dataset_without_confidence_needs_a_label_file(peer_demos, tmp_path):
    from pcail.data.loading import load_dataset

    ds = load_dataset(peer_demos / "pn-gail/Pendulum-v1_mixture.npy")
    path = ds.replace(confidence=None).save(tmp_path / "noconf.npz")
    config = TrainConfig(
        algo="pcail",
        env_id="Pendulum-v1",
        dataset=str(path),
        total_timesteps=1024,
        params=TINY,
    )
    with pytest.raises(ConfigError, match="label_file"):
        run(config, out_dir=tmp_path / "run")


def test_pcail_on_the_usv_task_reports_task_metrics(tmp_path):
    from pcail.data.generators import generate

    path = generate("usv-operators", seed=0, n_trajectories=20).save(
        tmp_path / "usv.npz"
    )
    config = TrainConfig(
        algo="pcail",
        env_id="pcail/USVRecon-v0",
        dataset=str(path),
        total_timesteps=1024,
        eval_every=1,
        eval_episodes=2,
        ppo=PPOParams(n_envs=4, n_steps=128, n_epochs=2),
        params=TINY,
    )
    run(config, out_dir=tmp_path / "run")
    last = read_metrics(tmp_path / "run/metrics.jsonl")[-1]
    assert 0.0 <= last["eval/success_rate"] <= 1.0
    assert 0.0 <= last["eval/safety_rate"] <= 1.0
    assert all(math.isfinite(v) for v in last.values())
    assert (tmp_path / "run/rollouts").is_dir()


def test_recorded_episodes_carry_learned_reward_and_pcail_scores(peer_demos, tmp_path):
    from pcail.recording_files import load_recording

    run(pendulum(peer_demos, "pcail"), out_dir=tmp_path)
    recordings = sorted((tmp_path / "rollouts").glob("iter_*.npz"))
    assert [p.name for p in recordings] == ["iter_000001.npz"]  # eval_every = 2
    rec = load_recording(recordings[0])
    steps = rec["length"]
    assert rec["obs"].shape == (steps + 1, 3) and rec["states"]["qpos"].shape == (
        201,
        1,
    )
    for key in ("learned_rews", "confidence", "promise"):
        assert rec[key].shape == (steps,)
    assert (rec["learned_rews"] > 0).all()  # -log D with D < 1
    assert ((rec["confidence"] > 0) & (rec["confidence"] < 1)).all()
    # The assessor's view of the demonstrations (PN-GAIL file: 1000 samples).
    for key in ("demo_confidence", "demo_promise"):
        assert rec[key].shape == (1000,)
        assert ((rec[key] > 0) & (rec[key] < 1)).all()


def test_every_evaluation_episode_is_recorded_unless_told_not(peer_demos, tmp_path):
    config = dataclasses.replace(pendulum(peer_demos, "gail"), eval_episodes=2)
    run(config, out_dir=tmp_path / "all")
    names = sorted(p.name for p in (tmp_path / "all" / "rollouts").iterdir())
    assert names == ["iter_000001.npz", "iter_000001_ep1.npz"]
    first = dataclasses.replace(config, record_all_episodes=False)
    run(first, out_dir=tmp_path / "first")
    names = sorted(p.name for p in (tmp_path / "first" / "rollouts").iterdir())
    assert names == ["iter_000001.npz"]
