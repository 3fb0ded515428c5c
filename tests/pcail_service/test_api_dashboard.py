"""What the dashboard asks of the API: sorted, filtered listings, logs, form hints."""

from __future__ import annotations

from pcail_service.db import session_factory
from pcail_service.models import Run


def _add_runs(api) -> list[int]:
    rows = [
        ("alpha pendulum", "pcail", "Pendulum-v1", "succeeded", -150.0),
        ("beta hopper", "gail", "Hopper-v5", "succeeded", 2400.0),
        ("gamma pendulum", "gail", "Pendulum-v1", "running", None),
        ("100%_done", "bc", "Pendulum-v1", "failed", -900.0),
    ]
    ids = []
    with session_factory(api.settings.sqlalchemy_url)() as session:
        for name, algo, env_id, state, score in rows:
            run = Run(name=name, algo=algo, env_id=env_id, config={}, score=score)
            run.status = state
            session.add(run)
            session.flush()
            ids.append(run.id)
        session.commit()
    return ids


def _names(api, **params) -> list[str]:
    answer = api.call("GET", "/runs", "labeler", params=params)
    assert answer.status_code == 200, answer.text
    return [r["name"] for r in answer.json()["data"]]


def test_runs_sort_by_a_column_either_way_with_missing_values_last(api) -> None:
    _add_runs(api)
    assert _names(api, sort="score", order="desc") == [
        "beta hopper",
        "alpha pendulum",
        "100%_done",
        "gamma pendulum",
    ]
    assert _names(api, sort="score", order="asc") == [
        "100%_done",
        "alpha pendulum",
        "beta hopper",
        "gamma pendulum",
    ]
    assert _names(api, sort="name", order="asc")[0] == "100%_done"
    assert _names(api)[0] == "100%_done"  # newest first by default


def test_runs_filter_by_ids_and_name_and_page(api) -> None:
    ids = _add_runs(api)
    picked = api.call("GET", "/runs", params={"ids": [ids[0], ids[2]]}).json()
    assert picked["count"] == 2
    assert {r["id"] for r in picked["data"]} == {ids[0], ids[2]}
    assert _names(api, q="pendulum", sort="name", order="asc") == [
        "alpha pendulum",
        "gamma pendulum",
    ]
    assert _names(api, q="%_") == ["100%_done"]  # LIKE wildcards are literal
    page = api.call("GET", "/runs", params={"limit": 2, "offset": 2, "sort": "id"})
    assert page.json()["count"] == 4
    assert [r["id"] for r in page.json()["data"]] == [ids[1], ids[0]]


def test_a_bad_sort_is_422_naming_it(api) -> None:
    answer = api.call("GET", "/runs", params={"sort": "password_hash"})
    assert answer.status_code == 422
    assert answer.json()["detail"][0]["loc"] == ["query", "sort"]
    answer = api.call("GET", "/runs", params={"order": "sideways"})
    assert answer.json()["detail"][0]["loc"] == ["query", "order"]


def test_run_log_is_its_tail_and_empty_before_one_exists(api) -> None:
    ids = _add_runs(api)
    empty = api.call("GET", f"/runs/{ids[0]}/log", "labeler").json()
    assert empty == {"run_id": ids[0], "size": 0, "truncated": False, "text": ""}
    folder = api.settings.artifacts_root / f"runs/{ids[0]}"
    folder.mkdir(parents=True)
    (folder / "run.log").write_text("first line\nsecond line\n")
    whole = api.call("GET", f"/runs/{ids[0]}/log").json()
    assert whole["text"] == "first line\nsecond line\n" and not whole["truncated"]
    end = api.call("GET", f"/runs/{ids[0]}/log", params={"tail": 12}).json()
    assert end == {
        "run_id": ids[0],
        "size": 23,
        "truncated": True,
        "text": "second line\n",
    }
    assert api.call("GET", "/runs/999/log").status_code == 404


def test_algorithm_fields_carry_what_a_form_validates(api) -> None:
    fields = {
        f["name"]: f
        for f in api.call("GET", "/algorithms/pcail", "labeler").json()["fields"]
    }
    assert fields["env_id"]["required"] and not fields["seed"]["required"]
    assert (
        fields["label_fraction"]["minimum"],
        fields["label_fraction"]["maximum"],
    ) == (
        0.0,
        1.0,
    )
    assert fields["total_timesteps"]["minimum"] == 1.0
    assert fields["params.disc_lr"]["exclusive_minimum"] is True
    assert fields["params.eps"]["minimum"] == 0.0
    assert fields["params.eps"]["exclusive_minimum"] is False
    assert fields["device"]["choices"] == ["auto", "cpu", "cuda"]
    assert fields["label_file"]["nullable"] is True
    # Empty takes the task's default; a number has the numbers' bounds.
    penalty = fields["params.disc_grad_penalty"]
    assert penalty["nullable"] is True and penalty["default"] is None
    assert (penalty["minimum"], penalty["exclusive_minimum"]) == (0.0, False)
    assert fields["ppo.sde_sample_freq"]["minimum"] is None
