"""Login CSRF: a page of another site may not sign a browser in (issue 40, item 4).

The attack: an auto-submitting form on another site posts the attacker's
credentials to ``POST /auth/session``; before the fix the service answered
200 and replaced the victim's session cookie with the attacker's, so the
victim went on working (and uploading) as the attacker.
"""

from __future__ import annotations

import pytest

from pcail_service.deps import SESSION_COOKIE

ATTACKER = {"username": "researcher@x.org", "password": "password-1"}


def _victim_session(api) -> str:
    r = api.client.post(
        "/api/v1/auth/session",
        data={"username": "labeler@x.org", "password": "password-1"},
    )
    assert r.status_code == 200, r.text
    return api.client.cookies[SESSION_COOKIE]


@pytest.mark.parametrize(
    "headers",
    [
        {"Origin": "http://evil.example", "Sec-Fetch-Site": "cross-site"},
        {"Origin": "http://evil.example"},
        {"Sec-Fetch-Site": "cross-site"},
        {"Origin": "null"},
    ],
    ids=["origin+fetch-site", "origin", "fetch-site", "null-origin"],
)
def test_cross_site_sign_in_is_403_and_keeps_the_session(api, headers) -> None:
    victim = _victim_session(api)
    for path in ("/api/v1/auth/session", "/api/v1/auth/login"):
        r = api.client.post(path, data=ATTACKER, headers=headers)
        assert r.status_code == 403, (path, r.status_code, r.text)
        assert "another site" in r.json()["detail"]
        assert "set-cookie" not in r.headers
    assert api.client.cookies[SESSION_COOKIE] == victim
    me = api.client.get("/api/v1/auth/me")
    assert me.json()["email"] == "labeler@x.org"


def test_same_origin_and_scripted_sign_ins_still_work(api) -> None:
    same = {"Origin": "http://testserver", "Sec-Fetch-Site": "same-origin"}
    r = api.client.post("/api/v1/auth/session", data=ATTACKER, headers=same)
    assert r.status_code == 200, r.text
    typed = {"Sec-Fetch-Site": "none"}  # the user typed the address
    assert (
        api.client.post("/api/v1/auth/login", data=ATTACKER, headers=typed).status_code
        == 200
    )
    assert api.client.post("/api/v1/auth/login", data=ATTACKER).status_code == 200


def test_an_allowed_cors_origin_may_sign_in(api) -> None:
    api.settings.cors_origins = ["http://dashboard.example"]
    r = api.client.post(
        "/api/v1/auth/login",
        data=ATTACKER,
        headers={"Origin": "http://dashboard.example", "Sec-Fetch-Site": "cross-site"},
    )
    assert r.status_code == 200, r.text
