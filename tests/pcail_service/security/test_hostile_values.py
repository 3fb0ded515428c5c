"""NaN, Infinity and lone surrogates are 422s, and tags are bounded (issue 40, item 7).

The attacks: a body that fails validation with ``NaN`` (or ``Infinity``, or a
lone surrogate such as ``"\\ud800"``) as the offending input crashed FastAPI's
default validation handler with a 500 and printed the input to the log; a
lone surrogate in a name that passed validation crashed the database write;
a run's tags were unbounded (20,000 tags, or one of 100 kB, were stored).
"""

from __future__ import annotations

import logging

import pytest

BUNDLED = "pcail/data/bundled/pendulum_mixture.npz"
MARK = "zz-hostile-input-zz"


def _post(api, path: str, raw: str, role: str = "researcher"):
    return api.call(
        "POST",
        path,
        role,
        content=raw.encode(),
        headers={"Content-Type": "application/json"},
    )


@pytest.mark.parametrize(
    ("path", "raw"),
    [
        ("/labels/sets/1/segments", '{"trajectory":0,"t0":1,"t1":2,"label":NaN}'),
        ("/labels/sets/1/segments", '{"trajectory":0,"t0":1,"t1":2,"label":Infinity}'),
        ("/labels/sets/1/segments", '{"trajectory":-Infinity,"t0":1,"t1":2}'),
        ("/runs", '{"name": {"x": "\\ud800' + MARK + '"}, "config": {}}'),
        ("/runs", '{"name": "' + "\\ud800" * 300 + '", "config": {}}'),
    ],
    ids=["nan", "infinity", "minus-infinity", "surrogate", "long-surrogates"],
)
def test_validation_errors_with_hostile_inputs_are_422(api, caplog, path, raw) -> None:
    caplog.set_level(logging.DEBUG)
    r = _post(api, path, raw)
    assert r.status_code == 422, (r.status_code, r.text[:300])
    body = r.json()
    assert isinstance(body["detail"], list) and body["detail"][0]["loc"]
    assert MARK not in caplog.text


def test_a_lone_surrogate_that_passes_validation_is_422(api) -> None:
    raw = '{"name": "run \\udfff", "config": {"algo": "bc", "env_id": "Pendulum-v1"}}'
    r = _post(api, "/runs", raw)
    assert r.status_code == 422, (r.status_code, r.text[:300])
    assert "unicode" in r.text
    raw = '{"email": "x\\ud800@x.org", "password": "password-12", "role": "labeler"}'
    r = _post(api, "/users", raw, "admin")
    assert r.status_code == 422, (r.status_code, r.text[:300])
    assert len(api.call("GET", "/users", "admin").json()["data"]) == 3


@pytest.mark.parametrize(
    ("tags", "words"),
    [([f"t{i}" for i in range(20_000)], "at most"), (["x" * 100_000], "long")],
    ids=["20000-tags", "100kB-tag"],
)
def test_tags_are_bounded(api, tags, words) -> None:
    config = {"algo": "bc", "env_id": "Pendulum-v1", "dataset": BUNDLED, "tags": tags}
    r = api.call("POST", "/runs", json={"config": config})
    assert r.status_code == 422, (r.status_code, r.text[:300])
    assert r.json()["field"] == "tags" and words in r.json()["detail"]
    assert api.call("GET", "/runs").json()["count"] == 0
