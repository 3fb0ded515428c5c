"""Owners own their runs; labelers label blind; server paths are confined."""

from __future__ import annotations

from pcail.data.bundle import BUNDLED_DIR

BUNDLED = str(BUNDLED_DIR / "pendulum_mixture.npz")


def _second_researcher(api) -> None:
    r = api.call(
        "POST",
        "/users",
        "admin",
        json={
            "email": "other@x.org",
            "password": "password-2x",
            "role": "researcher",
            "must_change_password": False,
        },
    )
    assert r.status_code == 201
    api.tokens["other"] = api.login("other@x.org", "password-2x")


def _run(api, role: str = "researcher") -> dict:
    config = {"algo": "bc", "env_id": "Pendulum-v1", "dataset": BUNDLED}
    r = api.call("POST", "/runs", role, json={"config": config})
    assert r.status_code == 202, r.text
    return r.json()


def test_only_the_owner_or_an_admin_changes_a_run(api) -> None:
    _second_researcher(api)
    run = _run(api)
    rid = run["id"]
    assert api.call("POST", f"/runs/{rid}/cancel", "other").status_code == 403
    assert api.call("POST", f"/runs/{rid}/cancel").status_code == 200
    assert api.call("POST", f"/runs/{rid}/retry", "other").status_code == 403
    assert api.call("DELETE", f"/runs/{rid}", "other").status_code == 403
    assert api.call("GET", f"/runs/{rid}").status_code == 200
    clone = api.call("POST", f"/runs/{rid}/clone", "other", json={})
    assert (
        clone.status_code == 202
        and clone.json()["created_by_id"] != (run["created_by_id"])
    )
    assert api.call("POST", f"/runs/{clone.json()['id']}/cancel").status_code == 403
    assert api.call("DELETE", f"/runs/{rid}", "admin").status_code == 204


def test_labelers_see_no_ground_truth_quality(api) -> None:
    r = api.call("POST", "/datasets", json={"name": "p", "path": BUNDLED})
    assert r.status_code == 201, r.text
    ds = r.json()
    assert "confidence_mean" in ds["stats"] and ds["provenance"]
    seen = api.call("GET", f"/datasets/{ds['id']}", "labeler").json()
    assert "confidence_mean" not in seen["stats"]
    assert "generator" not in seen["provenance"]
    listed = api.call("GET", "/datasets", "labeler").json()["data"][0]
    assert "confidence_mean" not in listed["stats"]
    summary = api.call("GET", f"/datasets/{ds['id']}/summary", "labeler").json()
    assert summary["confidence_mean"] is None and summary["sources"] == []
    trajs = api.call("GET", f"/datasets/{ds['id']}/trajectories", "labeler").json()
    for t in trajs["data"]:
        assert t["confidence_mean"] is None
        assert "demonstrator" not in t["meta"]
    arrays = api.call("GET", f"/datasets/{ds['id']}/trajectories/0", "labeler").json()
    assert arrays["confidence"] is None
    timeline = api.call(
        "GET", f"/datasets/{ds['id']}/trajectories/0/timeline", "labeler"
    ).json()
    assert "demonstrator" not in timeline["info"]
    # researchers still see it all
    timeline = api.call("GET", f"/datasets/{ds['id']}/trajectories/0/timeline").json()
    assert "demonstrator" in timeline["info"]
    trajs = api.call("GET", f"/datasets/{ds['id']}/trajectories").json()
    assert "demonstrator" in trajs["data"][0]["meta"]


def test_server_paths_are_confined_and_answered_alike(api, tmp_path) -> None:
    api.settings.dataset_roots = []
    api.settings.data_dir = tmp_path / "var"
    answers = set()
    for path in ("/etc/shadow", "/etc/passwd", "/no/such/file.npz"):
        r = api.call("POST", "/datasets", json={"name": "x", "path": path})
        assert r.status_code == 422, r.text
        answers.add(r.json()["detail"].replace(path, "P"))
    assert len(answers) == 1, answers
    config = {
        "algo": "bc",
        "env_id": "Pendulum-v1",
        "dataset": BUNDLED,
        "label_file": "/etc/passwd",
    }
    r = api.call("POST", "/runs", json={"config": config})
    assert r.status_code == 422 and r.json()["field"] == "label_file"
    run = _run(api)
    r = api.call(
        "POST", f"/runs/{run['id']}/clone", json={"changes": {"label_file": "/x"}}
    )
    assert r.status_code == 422


def test_a_segment_edit_that_empties_it_is_422(api) -> None:
    ds = api.call("POST", "/datasets", json={"name": "p", "path": BUNDLED}).json()
    ls = api.call(
        "POST", "/labels/sets", "labeler", json={"dataset_id": ds["id"], "name": "a"}
    ).json()
    seg = api.call(
        "POST",
        f"/labels/sets/{ls['id']}/segments",
        "labeler",
        json={"trajectory": 0, "t0": 0, "t1": 10, "label": 1},
    ).json()
    r = api.call("PATCH", f"/labels/segments/{seg['id']}", "labeler", json={"t0": 20})
    assert r.status_code == 422, r.text
