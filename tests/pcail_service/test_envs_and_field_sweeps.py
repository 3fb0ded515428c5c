"""The service's task allowlist and sweeps over any config field, over HTTP."""

from __future__ import annotations

import numpy as np


def _demos(tmp_path) -> str:
    rng = np.random.default_rng(0)
    path = tmp_path / "ip_demos.npz"
    ends = np.zeros(40, bool)
    ends[19::20] = True
    np.savez(
        path,
        obs=rng.normal(size=(40, 4)),
        acts=rng.uniform(-3, 3, size=(40, 1)),
        truncated=ends,
        env_id="InvertedPendulum-v5",
    )
    return str(path)


def test_tasks_outside_the_allowlist_are_refused_before_anything_is_stored(
    api, tmp_path
) -> None:
    dataset = _demos(tmp_path)
    for env_id in ("os:Anything-v0", "point_mass:PointMass-v0", "CartPole-v1"):
        r = api.call(
            "POST",
            "/runs",
            json={"config": {"algo": "gail", "env_id": env_id, "dataset": dataset}},
        )
        assert r.status_code == 422, r.text
        assert r.json()["field"] == "env_id"
        assert "not allowed on this service" in r.json()["detail"]
        assert "PCAIL_ALLOWED_ENVS" in r.json()["detail"]
    assert api.call("GET", "/runs").json()["count"] == 0
    assert api.call("GET", "/datasets").json()["count"] == 0  # nothing registered
    ok = api.call(
        "POST",
        "/runs",
        json={
            "config": {
                "algo": "gail",
                "env_id": "InvertedPendulum-v5",
                "dataset": dataset,
            }
        },
    )
    assert ok.status_code == 202, ok.text
    assert ok.json()["config"]["ppo"]["n_envs"] == 4  # the generic defaults
    api.settings.allowed_envs = [*api.settings.allowed_envs, "point_mass:*"]
    mine = api.call(
        "POST",
        "/runs",
        json={
            "config": {
                "algo": "gail",
                "env_id": "point_mass:PointMass-v0",
                "dataset": dataset,
            }
        },
    )
    assert mine.status_code == 202, mine.text


def test_envs_lists_the_allowed_tasks_with_their_widths(api) -> None:
    envs = {e["env_id"]: e for e in api.call("GET", "/envs", "labeler").json()}
    assert envs["InvertedPendulum-v5"]["obs_dim"] == 4
    assert envs["InvertedPendulum-v5"]["act_dim"] == 1
    assert envs["MountainCarContinuous-v0"]["ppo_defaults"]["n_steps"] == 512
    assert envs["Hopper-v5"]["obs_dim"] == 11 and "CartPole-v1" not in envs
    facts = ("max_episode_steps", "can_terminate", "ppo_source")
    assert [envs["Hopper-v5"][k] for k in facts] == [1000, True, "tuned"]
    assert [envs["Pendulum-v1"][k] for k in facts] == [200, False, "tuned"]
    assert [envs["Reacher-v5"][k] for k in facts] == [50, False, "generic"]
    assert envs["pcail/USVRecon-v0"]["max_episode_steps"] == 400
    one = api.call("GET", "/envs/pcail/USVRecon-v0").json()
    assert (one["obs_dim"], one["act_dim"], one["can_terminate"]) == (32, 2, True)
    api.settings.allowed_envs = ["Hopper-v5"]
    assert [e["env_id"] for e in api.call("GET", "/envs").json()] == ["Hopper-v5"]
    assert api.call("GET", "/envs/InvertedPendulum-v5").status_code == 404


def test_sweep_over_config_fields_makes_every_combination_or_nothing(
    api, tmp_path
) -> None:
    body = {
        "name": "lr",
        "base": {"dataset": _demos(tmp_path), "total_timesteps": 1000},
        "algos": ["gail"],
        "envs": ["InvertedPendulum-v5"],
        "seeds": [0],
        "fields": {"params.disc_lr": [1e-4, 3e-4], "ppo.n_steps": [128, 256]},
    }
    r = api.call("POST", "/sweeps", json=body)
    assert r.status_code == 202, r.text
    sweep = r.json()
    assert sweep["grid"]["fields"] == body["fields"]
    listed = api.call("GET", "/runs", params={"sweep_id": sweep["id"]}).json()["data"]
    # the list holds summaries; each run's own endpoint has its config
    runs = [api.call("GET", f"/runs/{run['id']}").json() for run in listed]
    got = sorted(
        (run["config"]["params"]["disc_lr"], run["config"]["ppo"]["n_steps"])
        for run in runs
    )
    assert got == [(1e-4, 128), (1e-4, 256), (3e-4, 128), (3e-4, 256)]
    for run in runs:  # a partial ppo keeps the task's other defaults
        assert run["config"]["ppo"]["n_envs"] == 4
        assert "params.disc_lr=" in run["name"] and "ppo.n_steps=" in run["name"]
    for fields, field in (
        ({"params.disc_lrr": [1e-4]}, "params.disc_lrr"),
        ({"ppo.n_steps": [128, -5]}, "ppo.n_steps"),
    ):
        bad = api.call("POST", "/sweeps", json={**body, "fields": fields})
        assert bad.status_code == 422, bad.text
        assert bad.json()["field"] == field
    own_axis = api.call("POST", "/sweeps", json={**body, "fields": {"seed": [1, 2]}})
    assert own_axis.status_code == 422
    assert "own lists" in own_axis.text
    assert api.call("GET", "/sweeps").json()["count"] == 1
    assert api.call("GET", "/runs").json()["count"] == 4
