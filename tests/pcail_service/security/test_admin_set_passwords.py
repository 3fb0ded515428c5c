"""A password an admin set must be changed at first sign-in (issue 40, item 9).

The fault: an admin who made an account, or reset its password, knew that
password for as long as the user kept it; the account worked at once with
it. Now it may only read ``/auth/me`` and change its password until it has.
"""

from __future__ import annotations


def _make(api, email: str, **extra):
    r = api.call(
        "POST",
        "/users",
        "admin",
        json={
            "email": email,
            "password": "handed-over-1",
            "role": "researcher",
            **extra,
        },
    )
    assert r.status_code == 201, r.text
    return r.json()


def _login(api, email: str, password: str) -> dict[str, str]:
    return {"Authorization": f"Bearer {api.login(email, password)}"}


def _must_change_then_may(api, email: str, old: str) -> None:
    headers = _login(api, email, old)
    me = api.client.get("/api/v1/auth/me", headers=headers).json()
    assert me["must_change_password"] is True
    r = api.client.get("/api/v1/runs", headers=headers)
    assert r.status_code == 403 and "change your one-time password" in r.text
    changed = api.client.post(
        "/api/v1/auth/password",
        json={"current_password": old, "new_password": "my-own-secret-77"},
        headers=headers,
    )
    assert changed.status_code == 204, changed.text
    assert api.client.get("/api/v1/runs", headers=headers).status_code == 200


def test_a_new_account_must_change_its_password(api) -> None:
    made = _make(api, "new@x.org")
    assert made["must_change_password"] is True
    _must_change_then_may(api, "new@x.org", "handed-over-1")


def test_a_password_reset_by_an_admin_must_be_changed(api) -> None:
    made = _make(api, "reset@x.org", must_change_password=False)
    assert made["must_change_password"] is False
    r = api.call(
        "PATCH", f"/users/{made['id']}", "admin", json={"password": "reset-by-admin-2"}
    )
    assert r.status_code == 200 and r.json()["must_change_password"] is True
    _must_change_then_may(api, "reset@x.org", "reset-by-admin-2")


def test_an_admin_may_waive_it_explicitly(api) -> None:
    made = _make(api, "service@x.org", must_change_password=False)
    headers = _login(api, "service@x.org", "handed-over-1")
    assert made["must_change_password"] is False
    assert api.client.get("/api/v1/runs", headers=headers).status_code == 200
