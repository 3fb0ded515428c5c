"""Runs over HTTP: launch, list, cancel, retry, clone, delete, metrics."""

from __future__ import annotations

from sqlalchemy import func, select

from pcail_service import metrics
from pcail_service.db import session_factory
from pcail_service.models import Run


def _config(dataset: str, **changes) -> dict:
    return {
        "algo": "bc",
        "env_id": "Pendulum-v1",
        "dataset": dataset,
        "params": {"bc_steps": 50},
        "tags": ["smoke"],
        **changes,
    }


def _runs(api) -> int:
    with session_factory(api.settings.sqlalchemy_url)() as session:
        return session.scalar(select(func.count()).select_from(Run))


def test_create_is_202_pending_and_queued(api, pendulum_file) -> None:
    r = api.call("POST", "/runs", json={"config": _config(pendulum_file), "name": "a"})
    assert r.status_code == 202, r.text
    run = r.json()
    assert run["status"] == "pending"
    assert run["queued_at"] is not None
    assert run["config"]["ppo"]["n_envs"] == 4
    assert run["tags"] == ["smoke"]
    queued = list((api.settings.broker_dir / "queue").iterdir())
    assert len(queued) == 1
    listing = api.call("GET", "/runs", "labeler", params={"tag": "smoke"}).json()
    assert listing["count"] == 1
    assert api.call("GET", "/runs", params={"status": "running"}).json()["count"] == 0
    assert api.call("GET", f"/runs/{run['id']}", "labeler").status_code == 200


def test_bad_configs_are_4xx_with_the_field_and_store_nothing(
    api, pendulum_file
) -> None:
    cases = [
        (_config(pendulum_file, algo="nope"), "algo"),
        (_config(pendulum_file, env_id="Nope-v0"), "env_id"),
        (_config(pendulum_file, seed="zero"), "seed"),
        (_config(pendulum_file, total_timesteps=0), "total_timesteps"),
        (_config(pendulum_file, params={"bc_stepz": 1}), "params.bc_stepz"),
        (_config("/no/such/file.npz"), "dataset"),
        (_config(pendulum_file, env_id="Hopper-v5"), "dataset"),
    ]
    for config, field in cases:
        r = api.call("POST", "/runs", json={"config": config})
        assert r.status_code == 422, (field, r.text)
        assert r.json()["field"] == field, r.text
        assert r.json()["detail"]
    r = api.call(
        "POST",
        "/runs",
        content=b"{not json",
        headers={"Content-Type": "application/json"},
    )
    assert r.status_code == 422
    assert _runs(api) == 0
    assert api.call("GET", "/datasets").json()["count"] == 0


def test_roles_and_tokens(api, pendulum_file) -> None:
    body = {"config": _config(pendulum_file)}
    assert api.call("POST", "/runs", "labeler", json=body).status_code == 403
    r = api.client.post("/api/v1/runs", json=body)
    assert r.status_code == 401
    r = api.client.post(
        "/api/v1/runs", json=body, headers={"Authorization": "Bearer pcail_wrong"}
    )
    assert r.status_code == 401
    assert api.call("GET", "/users", "researcher").status_code == 403
    assert _runs(api) == 0

    made = api.call(
        "POST",
        "/auth/tokens",
        json={"name": "ci", "expires_in_days": 1, "current_password": "password-1"},
    )
    assert made.status_code == 201
    token = made.json()["token"]
    headers = {"Authorization": f"Bearer {token}"}
    assert api.client.get("/api/v1/auth/me", headers=headers).json()["role"] == (
        "researcher"
    )
    api.call("DELETE", f"/auth/tokens/{made.json()['id']}")
    assert api.client.get("/api/v1/auth/me", headers=headers).status_code == 401


def test_expired_token_is_refused(api) -> None:
    from datetime import UTC, datetime, timedelta

    from pcail_service.models import ApiToken

    with session_factory(api.settings.sqlalchemy_url)() as session:
        for row in session.scalars(select(ApiToken)):
            row.expires_at = datetime.now(UTC) - timedelta(seconds=1)
        session.commit()
    r = api.call("GET", "/auth/me")
    assert r.status_code == 401
    assert "expired" in r.json()["detail"]


def test_cancel_retry_clone_delete(api, pendulum_file) -> None:
    run = api.call("POST", "/runs", json={"config": _config(pendulum_file)}).json()
    assert api.call("POST", f"/runs/{run['id']}/cancel", "labeler").status_code == 403
    r = api.call("POST", f"/runs/{run['id']}/cancel")
    assert r.json()["status"] == "cancelled"
    assert api.call("POST", f"/runs/{run['id']}/cancel").status_code == 409
    r = api.call("POST", f"/runs/{run['id']}/retry")
    assert r.status_code == 202
    assert (r.json()["status"], r.json()["attempt"], r.json()["resume"]) == (
        "pending",
        2,
        False,
    )
    assert api.call("DELETE", f"/runs/{run['id']}").status_code == 409
    clone = api.call(
        "POST",
        f"/runs/{run['id']}/clone",
        json={"changes": {"params": {"bc_lr": 0.01}}},
    )
    assert clone.status_code == 202
    config = clone.json()["config"]
    assert config["params"]["bc_lr"] == 0.01
    assert config["params"]["bc_steps"] == 50
    assert clone.json()["parent_id"] == run["id"]
    bad = api.call("POST", f"/runs/{run['id']}/clone", json={"changes": {"seed": -1.5}})
    assert bad.status_code == 422
    api.call("POST", f"/runs/{run['id']}/cancel")
    assert api.call("DELETE", f"/runs/{run['id']}").status_code == 204
    assert api.call("GET", f"/runs/{run['id']}").status_code == 404


def test_metrics_since_downsampling_and_alpha(api, pendulum_file) -> None:
    run = api.call("POST", "/runs", json={"config": _config(pendulum_file)}).json()
    with session_factory(api.settings.sqlalchemy_url)() as session:
        points = [(s, "schedule/alpha", 1 - s / 1000) for s in range(1000)]
        points += [(s, "eval/return_mean", float(s)) for s in range(0, 1000, 10)]
        metrics.write_points(session, run["id"], points)
        session.commit()
    keys = api.call("GET", f"/runs/{run['id']}/metrics/keys", "labeler").json()
    assert keys == ["eval/return_mean", "schedule/alpha"]
    r = api.call(
        "GET",
        f"/runs/{run['id']}/metrics",
        params={"keys": ["eval/return_mean"], "since": 900},
    ).json()
    assert r["series"][0]["steps"] == list(range(910, 1000, 10))
    assert r["last_step"] == 990
    alpha = api.call(
        "GET", f"/runs/{run['id']}/alpha", params={"max_points": 100}
    ).json()
    series = alpha["series"][0]
    assert series["key"] == "schedule/alpha" and series["downsampled"]
    assert len(series["steps"]) == 100
    assert series["steps"][-1] == 999
    assert series["maxs"][0] == 1.0
    assert abs(series["values"][0] - (1 - 4.5 / 1000)) < 1e-9


def test_event_stream_needs_a_token_and_a_run(api) -> None:
    assert api.client.get("/api/v1/runs/1/events").status_code == 401
    r = api.client.get("/api/v1/runs/1/events", params={"access_token": "pcail_bad"})
    assert r.status_code == 401
    token = api.tokens["labeler"]
    r = api.client.get("/api/v1/runs/999/events", params={"access_token": token})
    assert r.status_code == 404


def test_a_runs_rows_are_401_to_a_stranger_and_404_for_no_run(api, pendulum_file):
    run = api.call("POST", "/runs", json={"config": _config(pendulum_file)}).json()
    for tail in ("metrics/keys", "rollouts", "rollouts/latest"):
        assert api.client.get(f"/api/v1/runs/999999/{tail}").status_code == 401
        r = api.call("GET", f"/runs/999999/{tail}", "labeler")
        assert r.status_code == 404 and "There is no run 999999" in r.text
    assert api.call("GET", f"/runs/{run['id']}/metrics/keys", "labeler").json() == []
    assert api.call("GET", f"/runs/{run['id']}/rollouts", "labeler").json() == []
    r = api.call("GET", f"/runs/{run['id']}/rollouts/latest", "labeler")
    assert r.status_code == 404 and "has no rollout yet" in r.text
