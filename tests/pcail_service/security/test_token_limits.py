"""API tokens: the cap holds for every name, and no token outlives its maker
without the password or the operator's leave (issue 40, item 6).

The attacks: tokens named ``login`` or ``browser`` were left out of
``PCAIL_API_TOKENS_MAX``, so a loop made them without limit; and a 12-hour
browser session (say, a script injected into the dashboard) minted 365-day
tokens that outlived it.
"""

from __future__ import annotations

from datetime import UTC, datetime, timedelta

import pytest

from pcail_service.deps import CSRF_COOKIE, CSRF_HEADER


def _make(api, body: dict, headers: dict | None = None):
    return api.client.post(
        "/api/v1/auth/tokens", json=body, headers=headers or api.as_("researcher")
    )


@pytest.mark.parametrize("name", ["login", "browser", "Login "])
def test_session_names_cannot_escape_the_cap(api, name) -> None:
    api.settings.api_tokens_max = 3
    body = {"name": name, "expires_in_days": 1, "current_password": "password-1"}
    codes = [_make(api, body).status_code for _ in range(6)]
    assert codes == [422] * 6, codes
    assert "reserved" in _make(api, body).json()["detail"][0]["msg"]
    body["name"] = "ci"
    codes = [_make(api, body).status_code for _ in range(4)]
    assert codes == [201, 201, 201, 409], codes


def _expires(answer) -> datetime:
    return datetime.fromisoformat(answer.json()["expires_at"].replace("Z", "+00:00"))


def test_a_browser_session_cannot_mint_a_longer_token(api) -> None:
    r = api.client.post(
        "/api/v1/auth/session",
        data={"username": "researcher@x.org", "password": "password-1"},
    )
    assert r.status_code == 200
    csrf = {CSRF_HEADER: api.client.cookies[CSRF_COOKIE]}
    session_ends = _expires(r)
    long = api.client.post(
        "/api/v1/auth/tokens",
        json={"name": "stolen", "expires_in_days": 365},
        headers=csrf,
    )
    assert long.status_code == 422, (long.status_code, long.text)
    assert "outlive" in long.json()["detail"]
    wrong = api.client.post(
        "/api/v1/auth/tokens",
        json={"name": "guess", "expires_in_days": 365, "current_password": "nope-nope"},
        headers=csrf,
    )
    assert wrong.status_code == 403, wrong.text
    typed = api.client.post(
        "/api/v1/auth/tokens",
        json={"name": "ci", "expires_in_days": 365, "current_password": "password-1"},
        headers=csrf,
    )
    assert typed.status_code == 201, typed.text
    assert _expires(typed) > session_ends + timedelta(days=300)


def test_a_token_made_by_a_token_ends_with_it(api) -> None:
    short = _make(
        api, {"name": "short", "expires_in_days": 2, "current_password": "password-1"}
    )
    assert short.status_code == 201
    child = _make(
        api,
        {"name": "child", "expires_in_days": 1},
        {"Authorization": f"Bearer {short.json()['token']}"},
    )
    assert child.status_code == 201, child.text
    assert _expires(child) <= _expires(short)
    grandchild = _make(
        api,
        {"name": "grandchild", "expires_in_days": 30},
        {"Authorization": f"Bearer {short.json()['token']}"},
    )
    assert grandchild.status_code == 422, grandchild.text


def test_the_operator_may_let_tokens_outlive_their_maker(api) -> None:
    api.settings.api_tokens_outlive_creator = True
    r = _make(api, {"name": "ci", "expires_in_days": 365})
    assert r.status_code == 201, r.text
    assert _expires(r) > datetime.now(UTC) + timedelta(days=364)
