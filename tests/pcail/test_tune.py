"""pcail tune: TPE over config fields, median pruning, resumable storage."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from pcail.cli.main import main
from pcail.config import ConfigError
from pcail.tune import _PruningReporter, load_search, with_field

optuna = pytest.importorskip("optuna")
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _demos(path: Path) -> Path:
    rng = np.random.default_rng(0)
    obs = rng.uniform(-1, 1, size=(200, 2))
    acts = np.clip(-2 * obs[:, :1] - 2.5 * obs[:, 1:], -1, 1)
    ends = np.zeros(200, bool)
    ends[99::100] = True
    np.savez(path, obs=obs, acts=acts, truncated=ends)
    return path


def _search_file(tmp_path: Path, trials: int) -> Path:
    path = tmp_path / "search.yaml"
    path.write_text(
        f"""
base:
  algo: gail
  env_id: point_mass:PointMass-v0
  dataset: {_demos(tmp_path / "demos.npz")}
  total_timesteps: 256
  eval_every: 1
  eval_episodes: 1
  checkpoint_every: 0
  ppo: {{n_envs: 1, n_steps: 128, batch_size: 64, n_epochs: 1}}
search:
  params.disc_lr: {{low: 1.0e-5, high: 1.0e-2, log: true}}
  params.disc_updates: {{low: 1, high: 3, type: int}}
  ppo.learning_rate: {{choices: [0.0003, 0.001]}}
trials: {trials}
seed: 3
"""
    )
    return path


def test_search_runs_resumes_and_reports_the_best_trial(tmp_path, monkeypatch, capsys):
    monkeypatch.syspath_prepend(str(EXAMPLES))
    search = _search_file(tmp_path, trials=2)
    out = tmp_path / "tune"
    assert main(["tune", str(search), "--out", str(out)]) == 0
    assert main(["tune", str(search), "--out", str(out), "--trials", "3"]) == 0
    study = optuna.load_study(
        study_name="pcail", storage=f"sqlite:///{out / 'optuna.db'}"
    )
    assert len(study.trials) == 3  # the second command continued the first's study
    assert sorted(p.name for p in out.glob("trial_*")) == [
        "trial_0000",
        "trial_0001",
        "trial_0002",
    ]
    best = json.loads((out / "best.json").read_text())
    assert sum(best["trials"].values()) == 3 and best["trials"]["complete"] >= 2
    for trial in study.trials:  # a pruned trial's run stopped at its evaluation
        result = json.loads(
            Path(trial.user_attrs["run_dir"], "result.json").read_text()
        )
        pruned = trial.state == optuna.trial.TrialState.PRUNED
        assert result["stopped"] is pruned
        assert result["iterations"] < 2 if pruned else result["iterations"] == 2
    assert best["best"]["number"] == study.best_trial.number
    assert best["best"]["score"] == pytest.approx(study.best_value)
    chosen = json.loads(Path(best["best"]["run_dir"], "config.json").read_text())
    assert chosen["params"]["disc_lr"] == pytest.approx(
        best["best"]["params"]["params.disc_lr"]
    )
    assert 1 <= chosen["params"]["disc_updates"] <= 3
    assert chosen["ppo"]["learning_rate"] in (0.0003, 0.001)
    assert chosen["ppo"]["n_steps"] == 128
    report = (out / "report.md").read_text()
    assert "| trial | score |" in report and "params.disc_lr" in report


def test_a_trial_below_the_median_is_pruned_and_stops_its_run():
    study = optuna.create_study(
        direction="maximize", pruner=optuna.pruners.MedianPruner(n_startup_trials=1)
    )
    dist = optuna.distributions.FloatDistribution(0, 1)
    study.add_trial(
        optuna.trial.create_trial(
            value=10.0,
            params={"x": 0.5},
            distributions={"x": dist},
            intermediate_values={0: 10.0, 5: 10.0},
        )
    )
    trial = study.ask()
    reporter = _PruningReporter(trial)
    reporter.on_metrics(0, {"disc/loss": 1.0})  # no evaluation: nothing reported
    assert not reporter.should_stop()
    reporter.on_metrics(5, {"eval/return_mean": 20.0})  # above the median
    assert not reporter.should_stop()
    low = _PruningReporter(study.ask())
    low.on_metrics(5, {"eval/return_mean": -50.0})  # below it
    assert low.should_stop()


def test_search_file_errors_name_the_key(tmp_path):
    path = _search_file(tmp_path, trials=1)
    text = path.read_text()
    for bad, field in (
        ("params.disc_lr: {low: 1.0e-5", "params.disc_lrr: {low: 1.0e-5"),
        ("trials: 1", "trials: 0"),
        ("type: int}", "type: integer}"),
    ):
        path.write_text(text.replace(bad, field))
        with pytest.raises(ConfigError) as err:
            load_search(path)
        assert err.value.field in (
            "params.disc_lrr",
            "trials",
            "search.params.disc_updates.type",
        )
    assert with_field({"ppo": {"a": 1}}, "ppo.b", 2) == {"ppo": {"a": 1, "b": 2}}
