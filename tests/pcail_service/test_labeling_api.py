"""What the labeling page needs: authors, several labelers, coverage, suggestions."""

from __future__ import annotations

import numpy as np
import pytest

from pcail.data import Dataset
from pcail_service import suggest


def _register(api, path: str) -> dict:
    r = api.call("POST", "/datasets", json={"name": "pendulum", "path": path})
    assert r.status_code == 201, r.text
    return r.json()


def _labeler(api, email: str) -> str:
    r = api.call(
        "POST",
        "/users",
        "admin",
        json={
            "email": email,
            "password": "password-1",
            "role": "labeler",
            "must_change_password": False,
        },
    )
    assert r.status_code == 201, r.text
    api.tokens[email] = api.login(email, "password-1")
    return email


@pytest.fixture
def label_set(api, pendulum_file) -> dict:
    ds = _register(api, pendulum_file)
    r = api.call(
        "POST",
        "/labels/sets",
        "labeler",
        json={"dataset_id": ds["id"], "name": "team", "target_fraction": 0.3},
    )
    assert r.status_code == 201, r.text
    return r.json()


def test_segments_of_several_labelers_keep_their_authors(api, label_set) -> None:
    bob = _labeler(api, "bob@x.org")
    url = f"/labels/sets/{label_set['id']}/segments"

    def add(role, traj, t0, t1, label):
        body = {"trajectory": traj, "t0": t0, "t1": t1, "label": label}
        return api.call("POST", url, role, json=body)

    alice_seg = add("labeler", 0, 10, 60, 1)
    assert alice_seg.status_code == 201, alice_seg.text
    assert alice_seg.json()["author"] == "labeler@x.org"
    bob_seg = add(bob, 0, 60, 100, 0).json()
    assert bob_seg["author"] == bob
    overlap = add(bob, 0, 50, 70, 0)
    assert overlap.status_code == 409 and f"{alice_seg.json()['id']}" in overlap.text

    foreign = api.call(
        "PATCH", f"/labels/segments/{alice_seg.json()['id']}", bob, json={"t0": 0}
    )
    assert foreign.status_code == 403 and "labeler@x.org" in foreign.json()["detail"]
    gone = api.call("DELETE", f"/labels/segments/{alice_seg.json()['id']}", bob)
    assert gone.status_code == 403

    live = api.call("GET", url, "labeler").json()
    assert [(s["t0"], s["t1"], s["label"], s["author"]) for s in live] == [
        (10, 60, 1.0, "labeler@x.org"),
        (60, 100, 0.0, bob),
    ]
    moved = api.call(
        "PATCH", f"/labels/segments/{bob_seg['id']}", bob, json={"t1": 120}
    ).json()
    assert (moved["t0"], moved["t1"], moved["author"]) == (60, 120, bob)
    edited = api.call(
        "PATCH",
        f"/labels/segments/{alice_seg.json()['id']}",
        "researcher",
        json={"label": 0},
    ).json()
    assert edited["author"] == "researcher@x.org"
    history = api.call("GET", url, "labeler", params={"history": True}).json()
    assert {s["author"] for s in history} == {
        "labeler@x.org",
        bob,
        "researcher@x.org",
    }

    cov = api.call("GET", f"/labels/sets/{label_set['id']}/coverage", bob).json()
    assert (cov["labeled"], cov["total"], cov["target_fraction"]) == (110, 1000, 0.3)
    assert cov["fraction"] == pytest.approx(0.11) and cov["reached"] is False
    assert cov["labelers"] == [
        {"author": bob, "segments": 1, "labeled": 60},
        {"author": "researcher@x.org", "segments": 1, "labeled": 50},
    ]


def _clusters() -> Dataset:
    """Five 50-step trajectories: 0 and 2 near A, 1 and 3 near B, 4 far from both."""
    rng = np.random.default_rng(0)
    centres = np.array([[0, 0], [5, 0], [0, 0.05], [5, 0.05], [0, 5]], float)
    obs = np.concatenate([c + 0.01 * rng.standard_normal((50, 2)) for c in centres])
    return Dataset(
        obs=obs.astype(np.float32),
        acts=np.zeros((250, 1), np.float32),
        episode_starts=np.arange(0, 250, 50),
        env_id="Pendulum-v1",
    )


def test_rank_prefers_the_trajectory_far_from_every_label() -> None:
    data = _clusters()
    labels = np.full(250, np.nan)
    unlabeled = suggest.rank(data, labels)
    assert [s.trajectory for s in unlabeled] == [0, 1, 2, 3, 4]
    assert all(s.uncertainty == pytest.approx(1.0) for s in unlabeled)

    labels[0:50], labels[50:100] = 1.0, 0.0
    ranked = {s.trajectory: s for s in suggest.rank(data, labels)}
    assert set(ranked) == {2, 3, 4}, "fully labeled trajectories are not suggested"
    assert ranked[4].uncertainty == pytest.approx(1.0, abs=1e-6)
    assert ranked[2].estimate > 0.9 and ranked[3].estimate < 0.1
    assert ranked[2].uncertainty < 0.5 and ranked[3].uncertainty < 0.5
    assert suggest.rank(data, labels)[0].trajectory == 4

    labels[200:225] = 1.0
    half = {s.trajectory: s for s in suggest.rank(data, labels)}[4]
    assert half.labeled == 25 and half.uncertainty < ranked[4].uncertainty


def test_suggestion_route_follows_the_labels(api, label_set) -> None:
    url = f"/labels/sets/{label_set['id']}/suggestion"
    first = api.call("GET", url, "labeler")
    assert first.status_code == 200, first.text
    body = first.json()
    assert body["trajectory"] == 0 and len(body["ranking"]) == 5
    assert body["ranking"][0]["uncertainty"] == pytest.approx(1.0)
    for traj in (0, 1):
        r = api.call(
            "POST",
            f"/labels/sets/{label_set['id']}/segments",
            "labeler",
            json={"trajectory": traj, "t0": 0, "t1": 200, "label": 1 - traj},
        )
        assert r.status_code == 201, r.text
    after = api.call("GET", url, "labeler", params={"limit": 2}).json()
    assert after["trajectory"] in (2, 3, 4) and len(after["ranking"]) == 2
    scores = [row["uncertainty"] for row in after["ranking"]]
    assert scores == sorted(scores, reverse=True) and scores[0] < 1.0
    assert api.call("GET", url, "labeler", params={"limit": 0}).status_code == 422
    assert api.call("GET", "/labels/sets/999/suggestion", "labeler").status_code == 404


def test_summary_per_source_hides_confidence_from_labelers(api) -> None:
    from pcail.data.bundle import BUNDLED_DIR

    path = str(BUNDLED_DIR / "pendulum_mixture.npz")
    url = f"/datasets/{_register(api, path)['id']}/summary"
    researcher = api.call("GET", url).json()
    assert (researcher["trajectories"], researcher["transitions"]) == (5, 1000)
    assert researcher["length_min"] == researcher["length_max"] == 200
    assert researcher["return_min"] <= researcher["return_mean"]
    assert researcher["confidence_mean"] is not None
    by_source = {s["name"]: s for s in researcher["sources"]}
    assert by_source["demonstrator optimal"]["trajectories"] == 1
    assert by_source["demonstrator sub-optimal"]["transitions"] == 800
    assert (
        by_source["demonstrator optimal"]["mean_return"]
        > by_source["demonstrator sub-optimal"]["mean_return"]
    )
    labeler = api.call("GET", url, "labeler").json()
    assert labeler["confidence_mean"] is None
    assert all(s["mean_confidence"] is None for s in labeler["sources"])
    assert api.call("GET", "/datasets/999/summary", "labeler").status_code == 404
