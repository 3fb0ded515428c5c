"""Datasets, labels, sweeps, algorithms, envs and health over HTTP."""

from __future__ import annotations

from pathlib import Path


def _register(api, path: str, name: str = "pendulum") -> dict:
    r = api.call("POST", "/datasets", json={"name": name, "path": path})
    assert r.status_code == 201, r.text
    return r.json()


def test_register_list_trajectories_and_arrays(api, pendulum_file) -> None:
    ds = _register(api, pendulum_file)
    assert (ds["env_id"], ds["n_transitions"], ds["n_trajectories"]) == (
        "Pendulum-v1",
        1000,
        5,
    )
    assert ds["obs_dim"] == 3 and len(ds["content_hash"]) == 64
    assert "return_mean" in ds["stats"]
    assert (
        api.call(
            "POST", "/datasets", json={"name": "pendulum", "path": pendulum_file}
        ).status_code
        == 409
    )
    trajs = api.call("GET", f"/datasets/{ds['id']}/trajectories", "labeler").json()
    assert trajs["count"] == 5 and trajs["data"][1]["start"] == 200
    arrays = api.call(
        "GET", f"/datasets/{ds['id']}/trajectories/1", params={"max_points": 50}
    ).json()
    assert arrays["stride"] == 4 and len(arrays["steps"]) == 50
    assert len(arrays["obs"][0]) == 3 and arrays["confidence"][0] > 0
    missing = api.call("GET", f"/datasets/{ds['id']}/trajectories/9")
    assert missing.status_code == 404


def test_upload_and_its_limits(api, pendulum_file, tmp_path) -> None:
    data = Path(pendulum_file).read_bytes()
    r = api.call(
        "POST",
        "/datasets/upload",
        files={"file": ("Pendulum-v1_mixture.npy", data)},
        data={"name": "uploaded", "env_id": "Pendulum-v1"},
    )
    assert r.status_code == 201, r.text
    assert r.json()["source"] == "upload"
    stored = Path(r.json()["path"])
    assert stored.is_file() and stored.is_relative_to(api.settings.artifacts_root)
    bad = api.call(
        "POST",
        "/datasets/upload",
        files={"file": ("junk.npz", b"not a dataset")},
        data={"name": "junk"},
    )
    assert bad.status_code == 422 and "junk.npz" in bad.json()["detail"]
    api.settings.max_upload_mb = 0.001
    big = api.call(
        "POST",
        "/datasets/upload",
        files={"file": ("big.npz", b"x" * 5000)},
        data={"name": "big"},
    )
    assert big.status_code == 413
    assert (
        api.call(
            "POST", "/datasets/upload", "labeler", files={"file": ("a", b"")}
        ).status_code
        == 403
    )
    assert api.call("GET", "/datasets").json()["count"] == 1


def test_labels_history_versions_coverage_and_runs(api, pendulum_file) -> None:
    ds = _register(api, pendulum_file)
    ls = api.call(
        "POST", "/labels/sets", "labeler", json={"dataset_id": ds["id"], "name": "mine"}
    ).json()

    def add(body):
        return api.call(
            "POST", f"/labels/sets/{ls['id']}/segments", "labeler", json=body
        )

    first = add({"trajectory": 0, "t0": 0, "t1": 100, "label": 1})
    assert first.status_code == 201, first.text
    assert add({"trajectory": 0, "t0": 50, "t1": 120, "label": 0}).status_code == 409
    assert add({"trajectory": 0, "t0": 150, "t1": 201, "label": 0}).status_code == 422
    assert add({"trajectory": 7, "t0": 0, "t1": 10, "label": 0}).status_code == 422
    assert add({"trajectory": 0, "t0": 5, "t1": 5, "label": 0}).status_code == 422
    add({"trajectory": 1, "t0": 0, "t1": 100, "label": 0})
    edited = api.call(
        "PATCH",
        f"/labels/segments/{first.json()['id']}",
        "labeler",
        json={"t1": 100, "label": 0.0},
    ).json()
    assert edited["replaces_id"] == first.json()["id"]
    cov = api.call("GET", f"/labels/sets/{ls['id']}/coverage", "labeler").json()
    assert (cov["labeled"], cov["total"], cov["reached"]) == (200, 1000, True)
    assert cov["optimal"] == 0
    history = api.call(
        "GET", f"/labels/sets/{ls['id']}/segments", "labeler", params={"history": True}
    ).json()
    assert len(history) == 3 and history[0]["superseded_at"] is not None

    config = {"algo": "bc", "env_id": "Pendulum-v1", "params": {"bc_steps": 50}}
    run = api.call(
        "POST",
        "/runs",
        json={"config": config, "dataset_id": ds["id"], "label_set_id": ls["id"]},
    )
    assert run.status_code == 202, run.text
    assert run.json()["config"]["dataset"] == pendulum_file
    frozen = add({"trajectory": 2, "t0": 0, "t1": 10, "label": 1})
    assert frozen.status_code == 409
    v2 = api.call("POST", f"/labels/sets/{ls['id']}/versions", "labeler").json()
    assert (v2["version"], v2["frozen"], v2["parent_id"]) == (2, False, ls["id"])
    assert (
        len(api.call("GET", f"/labels/sets/{v2['id']}/segments", "labeler").json()) == 2
    )
    from pcail.data import load_dataset
    from pcail.data.label_sets import LabelSet as LibraryLabels
    from pcail_service import label_store
    from pcail_service.db import session_factory
    from pcail_service.models import LabelSet

    with session_factory(api.settings.sqlalchemy_url)() as session:
        exported = label_store.export(session, session.get(LabelSet, ls["id"]))
    steps = LibraryLabels.from_dict(exported).to_step_labels(
        load_dataset(pendulum_file)
    )
    assert (steps[:100] == 0).all() and (steps[200:300] == 0).all()
    assert exported["segments"][0]["labeler"] == "labeler@x.org"


def test_sweep_creates_the_grid_or_nothing(api, pendulum_file) -> None:
    body = {
        "name": "grid",
        "base": {"dataset": pendulum_file, "params": {"bc_steps": 50}},
        "algos": ["bc", "gail"],
        "envs": ["Pendulum-v1"],
        "seeds": [0, 1, 2],
    }
    r = api.call("POST", "/sweeps", json=body)
    assert r.status_code == 202, r.text
    sweep = r.json()
    assert len(sweep["run_ids"]) == 6 and sweep["status_counts"] == {"pending": 6}
    runs = api.call("GET", "/runs", params={"sweep_id": sweep["id"], "algo": "gail"})
    assert runs.json()["count"] == 3
    bad = api.call("POST", "/sweeps", json={**body, "algos": ["bc", "nope"]})
    assert bad.status_code == 422 and bad.json()["field"] == "algo"
    assert api.call("GET", "/sweeps").json()["count"] == 1
    assert api.call("GET", "/runs").json()["count"] == 6


def test_algorithms_envs_health(api) -> None:
    algos = api.call("GET", "/algorithms", "labeler").json()
    assert [a["name"] for a in algos][:2] == ["pcail", "pcail-d"]
    fields = {f["name"]: f for f in algos[0]["fields"]}
    assert fields["params.window"]["default"] == 100
    assert "Rbar" in fields["params.ema"]["doc"]
    assert fields["total_timesteps"]["type"] == "int"
    assert api.call("GET", "/algorithms/nope").status_code == 404
    gail = {f["name"] for f in api.call("GET", "/algorithms/gail").json()["fields"]}
    assert {"params.disc_lr", "total_timesteps", "ppo.gamma"} <= gail
    assert "params.alpha0" not in gail and "params.bc_steps" not in gail
    bc = {f["name"] for f in algos[-2]["fields"] if f["group"] == "params"}
    assert bc == {
        "params.bc_steps",
        "params.bc_batch_size",
        "params.bc_lr",
        "params.bc_eval_every",
    }
    envs = api.call("GET", "/envs").json()
    assert {"env_id": "Hopper-v5", "obs_dim": 11, "act_dim": 3}.items() <= envs[
        1
    ].items()
    assert api.call("GET", "/envs/pcail/USVRecon-v0").status_code == 200
    health = api.client.get("/api/v1/health")
    assert health.status_code == 503  # no worker is alive
    assert health.json()["database"] == "ok" and health.json()["broker"] == "ok"
    assert health.json()["status"] == "degraded" and health.json()["workers"] == []


def test_dataset_roots_confine_server_paths(api, pendulum_file, tmp_path) -> None:
    api.settings.dataset_roots = [tmp_path]
    r = api.call("POST", "/datasets", json={"name": "p", "path": pendulum_file})
    assert r.status_code == 422 and "no such file in the folders" in r.json()["detail"]
    config = {"algo": "bc", "env_id": "Pendulum-v1", "dataset": pendulum_file}
    r = api.call("POST", "/runs", json={"config": config})
    assert r.status_code == 422 and r.json()["field"] == "dataset"
    assert api.call("GET", "/datasets").json()["count"] == 0
