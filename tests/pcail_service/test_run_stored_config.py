"""A run's config is validated once on the way in and stored resolved; its
``progress_total`` is written then, in the run's unit of work."""

from __future__ import annotations

import json

from pcail.config import TrainConfig
from pcail.task_defaults import PPO_DEFAULTS
from pcail_service.db import session_factory
from pcail_service.models import Run


def _stored(api, run_id: int) -> Run:
    with session_factory(api.settings.sqlalchemy_url)() as session:
        run = session.get(Run, run_id)
        session.expunge(run)
        return run


def _post(api, **config):
    body = {"config": {"env_id": "Pendulum-v1", **config}}
    return api.call("POST", "/runs", json=body)


def test_the_stored_config_is_resolved_and_reads_back_as_it_is(
    api, pendulum_file
) -> None:
    r = _post(api, algo="gail", dataset=pendulum_file, total_timesteps=5000)
    assert r.status_code == 202, r.text
    run = _stored(api, r.json()["id"])
    config = TrainConfig.from_dict(run.config)
    assert json.loads(config.to_json()) == run.config
    assert run.config["ppo"] == PPO_DEFAULTS["Pendulum-v1"].__dict__
    assert run.config["params"]["disc_grad_penalty"] == 0.1  # the task's default
    assert config.dataset == pendulum_file
    # Environment steps of whole iterations: 3 x 2048 cover 5000.
    assert run.progress_total == config.progress_total == 6144
    assert r.json()["progress_total"] == 6144


def test_a_dataset_named_by_id_is_stored_by_path(api, pendulum_file) -> None:
    first = _post(api, algo="gail", dataset=pendulum_file, total_timesteps=512)
    dataset_id = first.json()["dataset_id"]
    body = {"config": {"algo": "gail", "env_id": "Pendulum-v1"}}
    r = api.call("POST", "/runs", json={**body, "dataset_id": dataset_id})
    assert r.status_code == 202, r.text
    assert _stored(api, r.json()["id"]).config["dataset"] == pendulum_file


def test_bc_progress_counts_gradient_steps(api, pendulum_file) -> None:
    params = {"bc_steps": 5000, "bc_eval_every": 2000}
    r = _post(api, algo="bc", dataset=pendulum_file, params=params)
    assert r.status_code == 202, r.text
    assert _stored(api, r.json()["id"]).progress_total == 6000


def test_a_wrong_field_is_named_before_the_dataset_is_looked_up(api) -> None:
    r = _post(api, algo="gail", dataset="/nowhere/x.npz", total_timesteps=0)
    assert r.status_code == 422
    assert r.json()["field"] == "total_timesteps"
    missing = _post(api, algo="gail")
    assert missing.status_code == 422
    assert "dataset_id is required" in missing.json()["detail"]
