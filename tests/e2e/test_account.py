"""Sign-in that lasts across tabs and reloads, sign-out everywhere, the Account page."""

from __future__ import annotations

import httpx

from tests.e2e.stack import PASSWORD, shot

FIRST_OWN = "my-first-own-pass-5"
"""The password a new account chooses in place of the one the admin set."""


def _session_token(page) -> str:
    cookies = {c["name"]: c for c in page.context.cookies()}
    session = cookies["pcail_session"]
    assert session["httpOnly"] and session["sameSite"] == "Strict"
    return session["value"]


def test_sign_in_survives_tabs_and_reloads_and_sign_out_ends_it(
    stack, browser_page
) -> None:
    page = browser_page
    stack.sign_in(page, "labeler")
    token = _session_token(page)
    assert page.evaluate("() => document.cookie").find(token) == -1  # HttpOnly
    page.reload()
    page.get_by_role("button", name="Sign out").wait_for()
    other = page.context.new_page()
    other.goto("/datasets")
    other.get_by_role("button", name="Sign out").wait_for()
    assert "/signin" not in other.url
    shot(other, "second-tab-signed-in")

    # a write signed by the cookie alone (no CSRF header) is refused
    status = other.evaluate(
        """() => fetch('/api/v1/auth/tokens', {method: 'POST',
             headers: {'Content-Type': 'application/json'},
             body: JSON.stringify({name: 'x', expires_in_days: 1})})
             .then(r => r.status)"""
    )
    assert status == 403

    page.get_by_role("button", name="Sign out").click()
    page.get_by_role("button", name="Sign in").wait_for()
    other.get_by_role("button", name="Sign in").wait_for()  # told by the first tab
    other.goto("/runs")
    other.get_by_role("button", name="Sign in").wait_for()
    answer = httpx.get(
        f"{stack.url}/api/v1/auth/me", headers={"Authorization": f"Bearer {token}"}
    )
    assert answer.status_code == 401  # revoked on the server too
    other.close()


def test_account_page_changes_the_password_and_manages_tokens(
    stack, browser_page
) -> None:
    made = stack.http("admin").post(
        "/users",
        json={
            "email": "account@example.org",
            "password": PASSWORD,
            "role": "researcher",
        },
    )
    assert made.status_code == 201, made.text
    page = browser_page
    page.goto("/signin")
    page.get_by_label("Email").fill("account@example.org")
    page.get_by_label("Password").fill(PASSWORD)
    page.get_by_role("button", name="Sign in").click()
    # the admin set that password: the sign-in page asks for a new one first
    page.get_by_role("heading", name="Choose a new password").wait_for()
    shot(page, "signin-new-password")
    page.get_by_label("New password", exact=True).fill(FIRST_OWN)
    page.get_by_label("New password again").fill(FIRST_OWN)
    page.get_by_role("button", name="Set password").click()
    page.get_by_role("link", name="Account").click()
    page.get_by_role("heading", name="API tokens").wait_for()

    page.get_by_label("Name").fill("ci script")
    days = page.get_by_label("Valid for (days)")
    assert days.get_attribute("max") == "365"
    days.fill("400")
    assert days.evaluate("e => e.validity.rangeOverflow")
    days.fill("30")
    page.get_by_label("Your password").fill(FIRST_OWN)
    page.get_by_role("button", name="Create token").click()
    secret = page.get_by_label("New token").inner_text()
    assert secret.startswith("pcail_")
    me = httpx.get(
        f"{stack.url}/api/v1/auth/me", headers={"Authorization": f"Bearer {secret}"}
    )
    assert me.status_code == 200 and me.json()["email"] == "account@example.org"
    table = page.get_by_role("table", name="Your API tokens")
    table.get_by_role("cell", name="ci script", exact=True).wait_for()
    shot(page, "account")
    page.get_by_role("button", name="Revoke ci script").click()
    page.get_by_role("button", name="Confirm revoke ci script").click()
    table.get_by_role("cell", name="revoked", exact=True).wait_for()
    me = httpx.get(
        f"{stack.url}/api/v1/auth/me", headers={"Authorization": f"Bearer {secret}"}
    )
    assert me.status_code == 401

    page.get_by_label("Current password").fill(FIRST_OWN)
    page.get_by_label("New password", exact=True).fill("a-brand-new-pass-77")
    page.get_by_label("New password again").fill("a-brand-new-pass-77")
    page.get_by_role("button", name="Change password").click()
    page.get_by_text("Password changed.").wait_for()
    page.reload()  # the renewed session cookie still signs this browser in
    page.get_by_role("heading", name="Account").wait_for()
    ok = httpx.post(
        f"{stack.url}/api/v1/auth/login",
        data={"username": "account@example.org", "password": "a-brand-new-pass-77"},
    )
    assert ok.status_code == 200
