"""Labeling campaigns over the API: overlap, blind answers, agreement, review,
freezing into a label set, gold checks, export and import in every format."""

from __future__ import annotations

import json

import pytest

from pcail.data.label_formats import FORMATS


def _register(api, path: str) -> dict:
    r = api.call("POST", "/datasets", json={"name": "pendulum", "path": path})
    assert r.status_code == 201, r.text
    return r.json()


def _user(api, email: str, role: str = "labeler") -> dict:
    r = api.call(
        "POST",
        "/users",
        "admin",
        json={
            "email": email,
            "password": "password-1",
            "role": role,
            "must_change_password": False,
        },
    )
    assert r.status_code == 201, r.text
    api.tokens[email] = api.login(email, "password-1")
    return r.json()


@pytest.fixture
def team(api, pendulum_file):
    ds = _register(api, pendulum_file)
    ann = _user(api, "ann@x.org")
    ben = _user(api, "ben@x.org")
    return ds, ann, ben


def _open(api, ds, people, **changes) -> dict:
    body = {
        "dataset_id": ds["id"],
        "name": "team",
        "fraction": 0.1,
        "segment_length": 20,
        "overlap": 1.0,
        "raters": 2,
        "labelers": [p["id"] for p in people],
        **changes,
    }
    r = api.call("POST", "/campaigns", json=body)
    assert r.status_code == 201, r.text
    return r.json()


def _answer_all(api, campaign, who: str, label_of) -> int:
    n = 0
    while True:
        r = api.call("GET", f"/campaigns/{campaign['id']}/next", who)
        assert r.status_code == 200, r.text
        item = r.json()
        if item is None:
            return n
        r = api.call(
            "POST",
            f"/campaigns/{campaign['id']}/items/{item['id']}/answer",
            who,
            json={"label": label_of(item)},
        )
        assert r.status_code == 200, r.text
        n += 1


def test_overlap_blind_answers_agreement_review_and_freeze(api, team) -> None:
    ds, ann, ben = team
    campaign = _open(api, ds, [ann, ben])
    # 10 % of 1000 transitions in 20-step segments: 5 items, each to both
    assert campaign["items"] == 5
    assert {p["labeler"]: p["assigned"] for p in campaign["progress"]} == {
        "ann@x.org": 5,
        "ben@x.org": 5,
    }
    cid = campaign["id"]
    first = api.call("GET", f"/campaigns/{cid}/next", "ann@x.org").json()
    assert first["others"] is None and first["gold"] is None and first["status"] is None
    ben_sees = api.call("GET", f"/campaigns/{cid}/items/{first['id']}", "ben@x.org")
    assert ben_sees.json()["others"] is None, "answers stay hidden before answering"
    after = api.call(
        "POST",
        f"/campaigns/{cid}/items/{first['id']}/answer",
        "ann@x.org",
        json={"label": 1},
    ).json()
    assert after["your_label"] == 1.0
    assert after["others"] == [
        {"labeler": "ben@x.org", "label": None, "answered_at": None}
    ]
    ben_now = api.call("GET", f"/campaigns/{cid}/items/{first['id']}", "ben@x.org")
    assert ben_now.json()["others"] is None, "ann's answer hidden until ben answers"
    mine = api.call("GET", f"/campaigns/{cid}", "ann@x.org").json()
    assert mine["progress"] == [{"labeler": "ann@x.org", "assigned": 5, "answered": 1}]
    assert mine["status"] == {}

    _answer_all(api, campaign, "ann@x.org", lambda item: 1)
    # ben agrees on trajectories 0-2 only: items elsewhere go to review
    _answer_all(api, campaign, "ben@x.org", lambda item: int(item["trajectory"] <= 2))
    items = api.call("GET", f"/campaigns/{cid}/items").json()
    disagree = [i for i in items if i["trajectory"] > 2]
    assert {i["status"] for i in disagree} <= {"review"}
    assert all(i["status"] == "agreed" for i in items if i["trajectory"] <= 2)

    agreement = api.call("GET", f"/campaigns/{cid}/agreement")
    assert agreement.status_code == 200, agreement.text
    body = agreement.json()
    pair = body["pairs"][0]
    assert (pair["a"], pair["b"], pair["items"]) == ("ann@x.org", "ben@x.org", 5)
    assert pair["observed"] == pytest.approx((5 - len(disagree)) / 5)
    assert body["status"]["review"] == len(disagree)
    assert "cohen_kappa_score" in body["method"]
    assert (
        api.call("GET", f"/campaigns/{cid}/agreement", "ann@x.org").status_code == 403
    )

    if disagree:
        blocked = api.call("POST", f"/campaigns/{cid}/freeze")
        assert blocked.status_code == 409 and "await review" in blocked.text
        for item in disagree:
            r = api.call(
                "POST",
                f"/campaigns/{cid}/items/{item['id']}/resolve",
                json={"label": 0},
            )
            assert r.status_code == 200 and r.json()["status"] == "resolved", r.text
        denied = api.call(
            "POST",
            f"/campaigns/{cid}/items/{disagree[0]['id']}/resolve",
            "ann@x.org",
            json={"label": 1},
        )
        assert denied.status_code == 403

    frozen = api.call("POST", f"/campaigns/{cid}/freeze")
    assert frozen.status_code == 201, frozen.text
    label_set = frozen.json()
    assert label_set["frozen"] is True
    assert label_set["provenance"]["rule"] == "majority"
    assert label_set["provenance"]["labelers"] == ["ann@x.org", "ben@x.org"]
    assert label_set["provenance"]["resolved_by_review"] == len(disagree)
    segments = api.call("GET", f"/labels/sets/{label_set['id']}/segments").json()
    assert len(segments) == 5
    assert all(s["label"] == (1.0 if s["trajectory"] <= 2 else 0.0) for s in segments)
    again = api.call(
        "POST",
        f"/campaigns/{cid}/items/{first['id']}/answer",
        "ann@x.org",
        json={"label": 0},
    )
    assert again.status_code == 409 and "frozen" in again.text

    config = {"algo": "2iwil", "env_id": "Pendulum-v1", "total_timesteps": 2048}
    run = api.call(
        "POST",
        "/runs",
        json={
            "config": config,
            "dataset_id": ds["id"],
            "label_set_id": label_set["id"],
        },
    )
    assert run.status_code == 202, run.text


def test_labelers_see_only_their_campaigns_and_never_gold(api, team) -> None:
    ds, ann, ben = team
    cara = _user(api, "cara@x.org")
    campaign = _open(api, ds, [ann, ben], overlap=0.0, gold_items=3)
    cid = campaign["id"]
    assert campaign["items"] == 5 + 3
    # gold items go to every labeler, the rest to one each: 5 + 2 * 3 assignments
    assigned = {p["labeler"]: p["assigned"] for p in campaign["progress"]}
    assert sum(assigned.values()) == 5 + 2 * 3
    assert api.call("GET", f"/campaigns/{cid}", cara["email"]).status_code == 404
    assert api.call("GET", "/campaigns", cara["email"]).json() == []
    for who in ("ann@x.org", "ben@x.org"):
        for item in api.call("GET", f"/campaigns/{cid}/items", who).json():
            assert item["gold"] is None and item["status"] is None
        text = api.call("GET", f"/campaigns/{cid}/items", who).text
        assert '"gold":null' in text.replace(" ", "")
    truth = {
        i["id"]: i["gold"]
        for i in api.call("GET", f"/campaigns/{cid}/items").json()
        if i["gold"] is not None
    }
    assert len(truth) == 3
    # ann answers every gold item right, ben every one wrong
    _answer_all(api, campaign, "ann@x.org", lambda i: int(truth.get(i["id"], 1)))
    _answer_all(api, campaign, "ben@x.org", lambda i: int(1 - truth.get(i["id"], 1)))
    per = {
        p["labeler"]: p
        for p in api.call("GET", f"/campaigns/{cid}/agreement").json()["per_labeler"]
    }
    assert (per["ann@x.org"]["gold_items"], per["ann@x.org"]["gold_accuracy"]) == (
        3,
        1.0,
    )
    assert (per["ben@x.org"]["gold_items"], per["ben@x.org"]["gold_accuracy"]) == (
        3,
        0.0,
    )
    anns_only = next(
        i["id"]
        for i in api.call("GET", f"/campaigns/{cid}/items").json()
        if [a["labeler"] for a in i["others"]] == ["ann@x.org"]
    )
    r = api.call("GET", f"/campaigns/{cid}/items/{anns_only}", "ben@x.org")
    assert r.status_code == 404, "an item of another labeler's queue is not shown"


def test_bad_campaigns_are_refused_with_the_field(api, team) -> None:
    ds, ann, ben = team
    base = {"dataset_id": ds["id"], "name": "x", "labelers": [ann["id"]]}
    r = api.call("POST", "/campaigns", json={**base, "raters": 2, "overlap": 0.5})
    assert r.status_code == 422 and r.json()["detail"].startswith("raters:")
    r = api.call("POST", "/campaigns", json={**base, "labelers": [9999]})
    assert r.status_code == 422 and "labelers: no active user 9999" in r.text
    r = api.call("POST", "/campaigns", "ann@x.org", json=base)
    assert r.status_code == 403
    _open(api, ds, [ann, ben])
    r = api.call(
        "POST", "/campaigns", json={**base, "name": "team", "labelers": [ann["id"]]}
    )
    assert r.status_code == 409


def _labeled_set(api, ds) -> dict:
    r = api.call("POST", "/labels/sets", json={"dataset_id": ds["id"], "name": "hand"})
    label_set = r.json()
    for traj, t0, t1, label in ((0, 0, 20, 1), (1, 40, 80, 0), (4, 10, 30, 1)):
        r = api.call(
            "POST",
            f"/labels/sets/{label_set['id']}/segments",
            json={"trajectory": traj, "t0": t0, "t1": t1, "label": label},
        )
        assert r.status_code == 201, r.text
    return label_set


def _upload(api, path, text, **form):
    data = {k: str(v) for k, v in form.items()}
    return api.call("POST", path, files={"file": ("f.txt", text)}, data=data)


@pytest.mark.parametrize("fmt", FORMATS)
def test_label_set_round_trip_over_http(api, pendulum_file, fmt) -> None:
    ds = _register(api, pendulum_file)
    source = _labeled_set(api, ds)
    out = api.call("GET", f"/labels/sets/{source['id']}/export", params={"format": fmt})
    assert out.status_code == 200, out.text
    assert out.headers["content-type"].startswith(
        "text/csv" if fmt == "csv" else "application/json"
    )
    made = _upload(
        api,
        "/labels/sets/import",
        out.content,
        dataset_id=ds["id"],
        name=f"in-{fmt}",
        format=fmt,
    )
    assert made.status_code == 201, made.text
    assert made.json()["provenance"]["imported"] == fmt
    assert made.json()["provenance"]["labelers"] == ["researcher@x.org"]

    def spans(set_id):
        rows = api.call("GET", f"/labels/sets/{set_id}/segments").json()
        return [(s["trajectory"], s["t0"], s["t1"], s["label"]) for s in rows]

    assert spans(made.json()["id"]) == spans(source["id"])
    back = api.call(
        "GET", f"/labels/sets/{made.json()['id']}/export", params={"format": fmt}
    )
    if fmt == "csv":
        assert [r.split(",")[:4] for r in back.text.splitlines()] == [
            r.split(",")[:4] for r in out.text.splitlines()
        ]


@pytest.mark.parametrize("fmt", FORMATS)
def test_campaign_round_trip_over_http(api, team, fmt) -> None:
    ds, ann, ben = team
    campaign = _open(api, ds, [ann, ben])
    _answer_all(api, campaign, "ann@x.org", lambda i: 1)
    _answer_all(api, campaign, "ben@x.org", lambda i: i["trajectory"] % 2)
    out = api.call("GET", f"/campaigns/{campaign['id']}/export", params={"format": fmt})
    assert out.status_code == 200, out.text
    made = _upload(
        api,
        "/campaigns/import",
        out.content,
        dataset_id=ds["id"],
        name=f"in-{fmt}",
        format=fmt,
    )
    assert made.status_code == 201, made.text
    again = api.call(
        "GET", f"/campaigns/{made.json()['id']}/export", params={"format": fmt}
    )
    if fmt == "json":
        assert json.loads(again.text)["items"] == json.loads(out.text)["items"]
    else:
        assert again.text.replace("campaign-", "") == out.text.replace("campaign-", "")
    before = api.call("GET", f"/campaigns/{campaign['id']}/agreement").json()
    after = api.call("GET", f"/campaigns/{made.json()['id']}/agreement").json()
    assert after["pairs"] == before["pairs"]
    # imported answers stay the labelers' own: ann can go on from where she was
    assert (
        api.call("GET", f"/campaigns/{made.json()['id']}", "ann@x.org").status_code
        == 200
    )


@pytest.mark.parametrize(
    ("path", "fmt", "text", "status", "message"),
    [
        (
            "/labels/sets/import",
            "json",
            b"{broken",
            422,
            "f.txt: not a JSON label-set file",
        ),
        (
            "/labels/sets/import",
            "csv",
            b"traj,t0,t1,value\n9,0,5,1\n",
            422,
            "the dataset has 5",
        ),
        (
            "/labels/sets/import",
            "csv",
            b"traj,t0,t1,value\n0,0,500,1\n",
            422,
            "ends past",
        ),
        ("/labels/sets/import", "labelstudio", b"{}", 422, "a list of tasks"),
        ("/labels/sets/import", "xml", b"<a/>", 422, "format"),
        ("/campaigns/import", "json", b"[]", 422, "format: expected 'pcail-campaign'"),
        (
            "/campaigns/import",
            "csv",
            b"traj,t0,t1,labeler,value\n0,0,20,a,1\n0,10,30,a,1\n",
            422,
            "overlapping",
        ),
    ],
)
def test_malformed_files_are_refused_and_nothing_is_stored(
    api, pendulum_file, path, fmt, text, status, message
) -> None:
    ds = _register(api, pendulum_file)
    r = _upload(api, path, text, dataset_id=ds["id"], name="bad", format=fmt)
    assert r.status_code == status, r.text
    assert message in r.text
    assert api.call("GET", "/labels/sets", params={"dataset_id": ds["id"]}).json() == []
    assert api.call("GET", "/campaigns").json() == []


def test_import_is_for_researchers_and_bounded(api, pendulum_file, monkeypatch) -> None:
    from pcail_service import label_files

    ds = _register(api, pendulum_file)
    r = api.call(
        "POST",
        "/labels/sets/import",
        "labeler",
        files={"file": ("f.csv", b"traj,t0,t1,value\n")},
        data={"dataset_id": str(ds["id"]), "name": "x", "format": "csv"},
    )
    assert r.status_code == 403
    monkeypatch.setattr(label_files, "MAX_LABEL_FILE_BYTES", 10)
    r = _upload(
        api,
        "/labels/sets/import",
        b"x" * 11,
        dataset_id=ds["id"],
        name="x",
        format="csv",
    )
    assert r.status_code == 413


def test_cli_exports_and_imports_over_http(api, pendulum_file, tmp_path) -> None:
    from fastapi.testclient import TestClient

    from pcail.cli.labels_io import ServiceError, export_labels, import_labels

    ds = _register(api, pendulum_file)
    source = _labeled_set(api, ds)
    http = TestClient(
        api.client.app,
        base_url="http://testserver/api/v1",
        headers=api.as_("researcher"),
    )
    text = export_labels(http, fmt="labelstudio", set_id=source["id"])
    path = tmp_path / "tasks.json"
    path.write_text(text)
    made = import_labels(http, path, dataset_id=ds["id"], name="cli", fmt="labelstudio")
    rows = api.call("GET", f"/labels/sets/{made['id']}/segments").json()
    assert [(s["trajectory"], s["t0"], s["t1"], s["label"]) for s in rows] == [
        (0, 0, 20, 1.0),
        (1, 40, 80, 0.0),
        (4, 10, 30, 1.0),
    ]
    path.write_text("traj,t0,t1,value\n0,0,20,maybe\n")
    with pytest.raises(ServiceError, match=r"422.*value: expected 0 or 1"):
        import_labels(http, path, dataset_id=ds["id"], name="bad", fmt="csv")


def test_queue_follows_the_suggestion_ranking_then_plan_order() -> None:
    from pcail_service.campaigns import next_for
    from pcail_service.models import CampaignAnswer, CampaignItem

    items = [
        CampaignItem(id=k, position=k, trajectory=traj, t0=0, t1=20)
        for k, traj in enumerate([0, 1, 2, 1])
    ]
    answers = {
        k: [CampaignAnswer(item_id=k, labeler="ann", label=None)] for k in range(4)
    }
    answers[1][0].label = 1.0  # answered: never next again
    assert next_for("ann", items, answers, {}).id == 0  # no ranking: plan order
    # trajectory 1 most uncertain, then 2; trajectory 0 unranked (fully labeled)
    assert next_for("ann", items, answers, {1: 0, 2: 1}).id == 3
    assert next_for("ann", items, answers, {2: 0, 1: 1}).id == 2
    assert next_for("ben", items, answers, {}) is None


def test_a_researcher_labeling_answers_blind_too(api, team) -> None:
    ds, ann, _ = team
    me = api.call("GET", "/auth/me").json()
    campaign = _open(api, ds, [ann, me], gold_items=1)
    cid = campaign["id"]
    _answer_all(api, campaign, "ann@x.org", lambda item: 1)
    item = api.call("GET", f"/campaigns/{cid}/next").json()
    assert item["others"] is None and item["gold"] is None and item["status"] is None
    after = api.call(
        "POST", f"/campaigns/{cid}/items/{item['id']}/answer", json={"label": 1}
    ).json()
    assert after["others"][0]["labeler"] == "ann@x.org"
    assert after["status"] == "agreed"
