"""The dashboard's shell on the real stack: served at /, sign-in, navigation by role."""

from __future__ import annotations

import httpx

from tests.e2e.stack import shot


def test_the_app_is_served_at_root_without_shadowing_the_api(stack) -> None:
    index = httpx.get(f"{stack.url}/")
    assert index.status_code == 200 and '<div id="root">' in index.text
    deep = httpx.get(f"{stack.url}/runs/12")
    assert deep.status_code == 200 and deep.text == index.text
    assert httpx.get(f"{stack.url}/api/v1/nothing-here").status_code == 404
    assert httpx.get(f"{stack.url}/viewer/nothing").status_code == 404
    assert httpx.get(f"{stack.url}/assets/missing.js").status_code == 404
    assert httpx.get(f"{stack.url}/api/v1/viewer/").status_code == 200


def test_sign_in_shows_the_navigation_and_a_wrong_password_is_explained(
    stack, browser_page
) -> None:
    page = browser_page
    page.goto("/runs")
    page.wait_for_url("**/signin?next=%2Fruns")
    page.get_by_label("Email").fill(stack.emails["researcher"])
    page.get_by_label("Password").fill("not-the-password")
    page.get_by_role("button", name="Sign in").click()
    assert page.get_by_role("alert").inner_text() == "wrong email or password"
    shot(page, "signin")
    stack.sign_in(page, "researcher")
    page.wait_for_url("**/runs")
    nav = page.get_by_role("navigation", name="Main")
    assert nav.get_by_role("link", name="Runs").is_visible()
    page.get_by_role("button", name="Sign out").click()
    page.get_by_role("button", name="Sign in").wait_for()
