"""Login throttling, password rules, token revocation, emails, cookie sessions."""

from __future__ import annotations

import logging
import statistics
import time

import pytest
from argon2 import PasswordHasher

from pcail_service.testing import make_settings, start_api


def _login(api, email: str, password: str, client=None):
    return (client or api.client).post(
        "/api/v1/auth/login", data={"username": email, "password": password}
    )


def test_repeated_wrong_logins_are_429_with_retry_after(api) -> None:
    codes = [_login(api, "researcher@x.org", "wrong-password").status_code]
    codes += [_login(api, "researcher@x.org", "wrong-password").status_code]
    for _ in range(10):
        codes.append(_login(api, "researcher@x.org", "wrong-password").status_code)
    assert codes[:5] == [401] * 5
    assert codes[-1] == 429, codes
    r = _login(api, "researcher@x.org", "password-1")
    assert r.status_code == 429  # locked, even with the right password
    assert int(r.headers["Retry-After"]) >= 1
    assert "try again" in r.json()["detail"]
    # another account from the same address is not locked (yet)
    assert _login(api, "labeler@x.org", "password-1").status_code == 200


def test_one_address_is_throttled_across_accounts(api) -> None:
    codes = [
        _login(api, f"nobody{i}@x.org", "wrong-password").status_code for i in range(25)
    ]
    assert codes[0] == 401 and codes[-1] == 429, codes


def test_unknown_email_takes_as_long_as_a_known_one(
    tmp_path, sqlite_url, monkeypatch
) -> None:
    from pcail_service import security

    api = start_api(
        make_settings(
            tmp_path,
            sqlite_url,
            login_failures_per_account=10**6,
            login_failures_per_client=10**6,
        )
    )
    monkeypatch.setattr(security, "_hasher", PasswordHasher())  # real cost

    def timed(email: str) -> float:
        start = time.perf_counter()
        assert _login(api, email, "wrong-password").status_code == 401
        return time.perf_counter() - start

    # the researcher's hash was made cheap by the fixture: make a real one
    r = api.call(
        "POST",
        "/users",
        "admin",
        json={"email": "real@x.org", "password": "a-real-password", "role": "labeler"},
    )
    assert r.status_code == 201
    known = statistics.median(timed("real@x.org") for _ in range(5))
    unknown = statistics.median(timed("ghost@x.org") for _ in range(5))
    assert unknown > 0.5 * known, (known, unknown)


def test_deactivated_account_answers_like_a_wrong_password(api) -> None:
    users = api.call("GET", "/users", "admin").json()["data"]
    lab = next(u for u in users if u["email"] == "labeler@x.org")
    r = api.call("PATCH", f"/users/{lab['id']}", "admin", json={"is_active": False})
    assert r.status_code == 200
    r = _login(api, "labeler@x.org", "password-1")
    assert r.status_code == 401
    assert r.json()["detail"] == "wrong email or password"


def test_weak_passwords_are_refused(api) -> None:
    for bad in (" " * 8, "short", "password123", "aaaaaaaaaaaa"):
        r = api.call(
            "POST",
            "/users",
            "admin",
            json={"email": "new@x.org", "password": bad, "role": "labeler"},
        )
        assert r.status_code == 422, (bad, r.text)
    with pytest.raises(ValueError, match="PCAIL_ADMIN_PASSWORD"):
        from pcail_service.settings import Settings

        Settings(admin_password="a")


def test_emails_are_case_insensitive(api) -> None:
    r = api.call(
        "POST",
        "/users",
        "admin",
        json={"email": "RESEARCHER@X.org", "password": "password-2x", "role": "admin"},
    )
    assert r.status_code == 409, r.text
    assert _login(api, "Researcher@X.ORG", "password-1").status_code == 200


def test_password_change_and_deactivation_revoke_tokens(api) -> None:
    users = {u["email"]: u for u in api.call("GET", "/users", "admin").json()["data"]}
    old = api.tokens["researcher"]
    script = api.call(
        "POST",
        "/auth/tokens",
        json={
            "name": "script",
            "expires_in_days": 30,
            "current_password": "password-1",
        },
    ).json()["token"]
    r = api.call(
        "PATCH",
        f"/users/{users['researcher@x.org']['id']}",
        "admin",
        json={"password": "a-new-password-1"},
    )
    assert r.status_code == 200
    for token in (old, script):
        r = api.client.get(
            "/api/v1/auth/me", headers={"Authorization": f"Bearer {token}"}
        )
        assert r.status_code == 401
    lab = api.tokens["labeler"]
    api.call(
        "PATCH",
        f"/users/{users['labeler@x.org']['id']}",
        "admin",
        json={"is_active": False},
    )
    api.call(
        "PATCH",
        f"/users/{users['labeler@x.org']['id']}",
        "admin",
        json={"is_active": True},
    )
    r = api.client.get("/api/v1/auth/me", headers={"Authorization": f"Bearer {lab}"})
    assert r.status_code == 401


def test_users_change_their_own_password(api) -> None:
    other = api.login("researcher@x.org", "password-1")
    r = api.call(
        "POST",
        "/auth/password",
        json={"current_password": "wrong", "new_password": "another-password-9"},
    )
    assert r.status_code == 403
    r = api.call(
        "POST",
        "/auth/password",
        json={"current_password": "password-1", "new_password": "12345678"},
    )
    assert r.status_code == 422
    r = api.call(
        "POST",
        "/auth/password",
        json={"current_password": "password-1", "new_password": "another-password-9"},
    )
    assert r.status_code == 204, r.text
    assert api.call("GET", "/auth/me").status_code == 200  # the caller's token
    r = api.client.get("/api/v1/auth/me", headers={"Authorization": f"Bearer {other}"})
    assert r.status_code == 401
    assert _login(api, "researcher@x.org", "another-password-9").status_code == 200


def test_first_admin_must_replace_the_one_time_password(tmp_path, sqlite_url) -> None:
    from fastapi.testclient import TestClient

    from pcail_service.main import create_app
    from pcail_service.server import prepare

    settings = make_settings(tmp_path, sqlite_url, admin_password="")
    password = prepare(settings)
    assert password
    with TestClient(create_app(settings)) as client:
        r = client.post(
            "/api/v1/auth/login",
            data={"username": settings.admin_email, "password": password},
        )
        assert r.json()["must_change_password"] is True
        auth = {"Authorization": f"Bearer {r.json()['access_token']}"}
        r = client.get("/api/v1/runs", headers=auth)
        assert r.status_code == 403 and "one-time password" in r.json()["detail"]
        assert client.get("/api/v1/auth/me", headers=auth).status_code == 200
        r = client.post(
            "/api/v1/auth/password",
            headers=auth,
            json={"current_password": password, "new_password": "my-own-password-7"},
        )
        assert r.status_code == 204, r.text
        assert client.get("/api/v1/runs", headers=auth).status_code == 200


def test_token_lifetime_limit_is_in_the_schema(api) -> None:
    r = api.call("POST", "/auth/tokens", json={"name": "x", "expires_in_days": 366})
    assert r.status_code == 422
    schema = api.client.get("/api/v1/openapi.json").json()
    days = schema["components"]["schemas"]["ApiTokenCreate"]["properties"]
    assert days["expires_in_days"]["maximum"] == 365


def test_browser_session_cookie_with_csrf(tmp_path, sqlite_url) -> None:
    api = start_api(make_settings(tmp_path, sqlite_url))
    with api.client as client:
        client.cookies.clear()
        r = client.post(
            "/api/v1/auth/session",
            data={"username": "researcher@x.org", "password": "password-1"},
        )
        assert r.status_code == 200, r.text
        cookie = r.headers.get_list("set-cookie")
        session = next(c for c in cookie if c.startswith("pcail_session="))
        assert "HttpOnly" in session and "SameSite=strict" in session
        csrf = r.json()["csrf_token"]
        assert client.get("/api/v1/auth/me").json()["email"] == "researcher@x.org"
        body = {
            "name": "cookie-token",
            "expires_in_days": 1,
            "current_password": "password-1",
        }
        r = client.post("/api/v1/auth/tokens", json=body)
        assert r.status_code == 403 and "CSRF" in r.json()["detail"]
        r = client.post("/api/v1/auth/tokens", json=body, headers={"X-CSRF-Token": "x"})
        assert r.status_code == 403
        r = client.post(
            "/api/v1/auth/tokens", json=body, headers={"X-CSRF-Token": csrf}
        )
        assert r.status_code == 201
        assert client.delete("/api/v1/auth/session").status_code == 204
        assert client.get("/api/v1/auth/me").status_code == 401


def test_query_string_tokens_never_reach_the_access_log(caplog) -> None:
    from pcail_service.logs import redact_access_log

    redact_access_log()
    logger = logging.getLogger("uvicorn.access")
    with caplog.at_level(logging.INFO, logger="uvicorn.access"):
        logger.info(
            '%s - "%s %s HTTP/%s" %d',
            "127.0.0.1",
            "GET",
            "/api/v1/runs/1/events?access_token=pcail_secret123&since=4",
            "1.1",
            200,
        )
    assert "pcail_secret123" not in caplog.text
    assert "since=4" in caplog.text
