"""``pcail tune --remote``: the search's trials are runs on a real service (API
over HTTP, a Celery worker), pruned ones cancelled, the study resumed."""

from __future__ import annotations

import json
import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest

from pcail.cli.main import main
from pcail.data.bundle import bundled_dataset_path
from pcail_service.testing import serving

optuna = pytest.importorskip("optuna")
ITERATIONS = 20


@pytest.fixture
def service_url(embedded) -> Iterator[str]:
    """The embedded stack's API under uvicorn on a loopback port, one worker."""
    embedded.start_worker()
    with serving(embedded.api.client.app) as url:
        yield url


def _search_file(tmp_path: Path) -> Path:
    demos = shutil.copy(bundled_dataset_path("pendulum_mixture"), tmp_path)
    path = tmp_path / "search.yaml"
    path.write_text(
        f"""
base:
  algo: gail
  env_id: Pendulum-v1
  dataset: {demos}
  total_timesteps: {64 * ITERATIONS}
  eval_every: 1
  eval_episodes: 1
  checkpoint_every: 0
  ppo: {{n_envs: 1, n_steps: 64, batch_size: 64, n_epochs: 1}}
search:
  params.disc_lr: {{low: 1.0e-5, high: 1.0e-3, log: true}}
trials: 1
"""
    )
    return path


def test_trials_run_on_the_service_and_a_pruned_one_is_cancelled(
    tmp_path, embedded, service_url, capsys
):
    search, out = _search_file(tmp_path), tmp_path / "tune"
    token = embedded.api.tokens["researcher"]
    remote = ["--remote", service_url, "--token", token, "--poll-s", "0.2"]
    assert main(["tune", str(search), "--out", str(out), *remote]) == 0

    storage = f"sqlite:///{out / 'optuna.db'}"
    study = optuna.load_study(study_name="pcail", storage=storage)
    (first,) = study.trials
    assert first.state == optuna.trial.TrialState.COMPLETE
    run = embedded.api.call("GET", f"/runs/{first.user_attrs['run_id']}").json()
    assert (run["status"], run["name"]) == ("succeeded", "pcail trial 0")
    assert first.value == pytest.approx(run["score"])
    assert run["config"]["params"]["disc_lr"] == pytest.approx(
        first.params["params.disc_lr"]
    )
    evals = embedded.api.call(
        "GET", f"/runs/{run['id']}/metrics", params={"keys": ["eval/return_mean"]}
    ).json()["series"][0]
    assert first.intermediate_values == dict(
        zip(evals["steps"], evals["values"], strict=True)
    )
    assert len(first.intermediate_values) == ITERATIONS
    assert not list(out.glob("trial_*"))  # the runs live on the service

    # A finished trial that beat every evaluation: the next one is below the
    # median from its first evaluation on, so the search cancels its run.
    study.add_trial(
        optuna.trial.create_trial(
            value=-1e6,
            params={"params.disc_lr": 1e-4},
            distributions={"params.disc_lr": first.distributions["params.disc_lr"]},
            intermediate_values={step: 1e6 for step in range(ITERATIONS + 1)},
        )
    )
    assert main(["tune", str(search), "--out", str(out), "--trials", "3", *remote]) == 0
    study = optuna.load_study(study_name="pcail", storage=storage)
    assert len(study.trials) == 3  # the second command continued the study
    pruned = study.trials[2]
    assert pruned.state == optuna.trial.TrialState.PRUNED
    stopped = embedded.wait_status(pruned.user_attrs["run_id"], "cancelled")
    assert stopped["iterations"] is None or stopped["iterations"] < ITERATIONS
    assert len(pruned.intermediate_values) < ITERATIONS

    best = json.loads((out / "best.json").read_text())
    assert best["trials"] == {"complete": 2, "pruned": 1}
    assert (best["best"]["number"], best["best"]["run_id"]) == (0, run["id"])
    assert (
        f"| 0 | {first.value:.2f} | service run {run['id']} |"
        in (out / "report.md").read_text()
    )
    assert '"run_id": ' + str(run["id"]) in capsys.readouterr().out


def test_a_refused_token_is_an_error_naming_the_status(tmp_path, service_url, capsys):
    search, out = _search_file(tmp_path), tmp_path / "tune"
    argv = ["tune", str(search), "--out", str(out), "--remote", service_url]
    assert main([*argv, "--token", "not-a-token"]) == 2
    assert "pcail tune: error: HTTP 401" in capsys.readouterr().err
    assert main([*argv[:4], "--jobs", "2"]) == 2  # parallel trials need workers
    assert "pcail tune: error: jobs: 1 locally" in capsys.readouterr().err
