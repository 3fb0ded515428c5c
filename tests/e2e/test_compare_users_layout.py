"""Compare, Users and the layout of issue 43 in headless Chromium on the real stack.

Compare pools only runs of the same budget and says which it kept apart, a
mean stops where its shortest run stops, the config diff leaves out fields
a method does not read, and bad ids are reported; an admin adds a user, changes
their role, resets their password and deactivates them from the Users page,
and the user must choose their own password at first sign-in; at 800 px in
the dark theme the Labeling page's 3D view keeps the page's width and its
panels are dark, phase-shift labels do not overlap and the Rollouts table
pages. Screenshots: ``test-artifacts/trust-*.png``.
"""

from __future__ import annotations

import json
from typing import Any

from playwright.sync_api import expect

from tests.e2e.stack import shot

DARK_PANEL = "rgb(27, 33, 48)"
"""The dark theme's panel colour (--panel)."""


def _set_config(stack, run_id: int, **fields: Any) -> None:
    from pcail_service.models import Run

    with stack.factory() as session:
        run = session.get(Run, run_id)
        run.config = {**run.config, **fields}
        session.commit()


def _page_width(page) -> int:
    """How wide the page's content is (over 800: it scrolls sideways)."""
    return int(page.evaluate("document.documentElement.scrollWidth"))


def _dark_800(stack, chromium):
    context = chromium.new_context(
        base_url=stack.url,
        viewport={"width": 800, "height": 900},
        color_scheme="dark",
    )
    context.set_default_timeout(60000)
    return context


def test_compare_pools_only_comparable_runs(stack, browser_page) -> None:
    a = stack.add_finished_run(
        "gail", "Pendulum-v1", 0, [-1000.0 + 10 * k for k in range(8)]
    )
    b = stack.add_finished_run(
        "gail", "Pendulum-v1", 1, [-950.0 + 10 * k for k in range(5)]
    )
    c = stack.add_finished_run(
        "gail", "Pendulum-v1", 2, [-900.0 + 30 * k for k in range(20)]
    )
    d = stack.add_finished_run("pcail", "Pendulum-v1", 0, [-800.0] * 8)
    _set_config(stack, a, total_timesteps=8000, params={"disc_lr": 1e-3, "window": 5})
    _set_config(stack, b, total_timesteps=8000, params={"disc_lr": 3e-3, "window": 9})
    _set_config(stack, c, total_timesteps=20000, params={"disc_lr": 1e-3, "window": 9})
    _set_config(stack, d, total_timesteps=8000, params={"window": 5})
    page = browser_page
    stack.open_as(page, "researcher", f"/compare?ids={a},{b},{c},{d},abc,999999")
    bad = page.get_by_test_id("bad-ids")
    expect(bad).to_contain_text('"abc" is not a run id')
    expect(bad).to_contain_text("run 999999: no such run")
    notices = page.get_by_role("list", name="Runs kept apart")
    expect(notices).to_contain_text(
        f"gail: run {c} (budget 20,000 steps) is not pooled with runs {a}, {b} "
        "(budget 8,000 steps): the budget differs."
    )
    expect(notices).to_contain_text("the groups differ in budget")
    chart = page.locator(".chart").filter(has_text="Evaluation return on Pendulum-v1")
    expect(chart).to_contain_text(
        f"gail (budget 8,000 steps)'s mean stops at 5,000 timesteps, "
        f"where run {b} stops"
    )
    scores = page.get_by_role("table", name="Final scores")
    expect(
        scores.get_by_role("rowheader", name="gail (budget 8,000 steps)")
    ).to_be_visible()
    expect(
        scores.get_by_role("rowheader", name="gail (budget 20,000 steps)")
    ).to_be_visible()
    diff = page.get_by_role("table", name="Config differences")
    expect(diff.get_by_role("rowheader", name="params.disc_lr")).to_be_visible()
    expect(diff.get_by_role("rowheader", name="params.window")).to_have_count(0)
    shot(page, "trust-compare")


def test_an_admin_manages_users_in_the_browser(stack, chromium, browser_page) -> None:
    stack.open_as(browser_page, "researcher", "/runs")
    nav = browser_page.get_by_role("navigation", name="Main")
    expect(nav.get_by_role("link", name="Runs")).to_be_visible()
    expect(nav.get_by_role("link", name="Users")).to_have_count(0)
    browser_page.goto("/users")
    expect(browser_page.get_by_role("alert")).to_contain_text(
        "not available to the researcher"
    )

    email = "newcomer@example.org"
    context = _dark_800(stack, chromium)
    page = context.new_page()
    try:
        stack.open_as(page, "admin", "/runs")
        page.get_by_role("navigation", name="Main").get_by_role(
            "link", name="Users"
        ).click()
        expect(page.get_by_label(f"Role of {stack.emails['admin']}")).to_be_disabled()
        form = page.get_by_role("form", name="Add a user")
        form.get_by_label("Email").fill(email)
        form.get_by_label("Name").fill("New Comer")
        form.get_by_label("Role").select_option("labeler")
        form.get_by_label("First password").fill("a first passphrase")
        form.get_by_role("button", name="Add user").click()
        expect(form.get_by_role("status")).to_contain_text(f"Added {email}")
        row = page.locator("tr", has_text=email)
        expect(row).to_contain_text("must change password")
        page.get_by_label(f"Role of {email}").select_option("researcher")
        expect(page.get_by_role("status").last).to_contain_text(
            f"{email} is now researcher"
        )

        page.get_by_role("button", name=f"Reset the password of {email}").click()
        page.get_by_label(f"New password for {email}").fill("a reset passphrase")
        row.get_by_role("button", name="Set password").click()
        row.get_by_role("button", name=f"Confirm new password for {email}").click()
        expect(page.get_by_role("status").last).to_contain_text("must change it")

        page.get_by_role("button", name=f"Deactivate {email}").click()
        row.get_by_role("button", name="Keep").click()
        expect(row).not_to_contain_text("deactivated")
        page.get_by_role("button", name=f"Deactivate {email}").click()
        row.get_by_role("button", name=f"Confirm deactivate {email}").click()
        expect(row).to_contain_text("deactivated")
        with stack.http("admin") as client:
            users = client.get("/users").json()["data"]
        made = next(u for u in users if u["email"] == email)
        assert made["role"] == "researcher" and not made["is_active"]
        assert made["must_change_password"]
        assert _page_width(page) <= 800
        users_table = page.locator(".table-scroll").filter(
            has=page.get_by_role("table", name="Users")
        )
        assert users_table.evaluate("el => el.scrollWidth <= el.clientWidth")
        shot(page, "trust-users-800-dark")
        page.get_by_role("button", name=f"Reactivate {email}").click()
        expect(row).to_contain_text("must change password")
    finally:
        context.close()

    # The user signs in with the password the admin set and must replace it.
    page = browser_page
    page.context.clear_cookies()
    page.goto("/signin")
    page.get_by_label("Email").fill(email)
    page.get_by_label("Password").fill("a reset passphrase")
    page.get_by_role("button", name="Sign in").click()
    expect(page.get_by_role("heading", name="Choose a new password")).to_be_visible()
    shot(page, "trust-users-first-sign-in")
    page.get_by_label("New password", exact=True).fill("my own passphrase 42")
    page.get_by_label("New password again").fill("my own passphrase 42")
    page.get_by_role("button", name="Set password").click()
    expect(page.get_by_role("button", name="Sign out")).to_be_visible()
    expect(page.get_by_label("Signed in as")).to_contain_text("researcher")


def _pendulum_id(stack) -> int:
    with stack.http("labeler") as client:
        rows = client.get("/datasets").json()["data"]
    return int(next(d["id"] for d in rows if d["name"] == "bundled/pendulum_mixture"))


def test_the_labeling_3d_view_at_800px_in_the_dark(stack, chromium) -> None:
    dataset = _pendulum_id(stack)
    with stack.http("labeler") as client:
        made = client.post(
            "/labels/sets", json={"name": "layout", "dataset_id": dataset}
        )
    assert made.status_code == 201, made.text
    context = _dark_800(stack, chromium)
    page = context.new_page()
    try:
        stack.open_as(
            page, "labeler", f"/labeling?dataset={dataset}&set={made.json()['id']}"
        )
        page.get_by_text("3D view in step").wait_for()
        frame = page.locator("iframe.replay").bounding_box()
        assert frame is not None and frame["width"] >= 600, frame
        assert _page_width(page) <= 800
        viewer = page.frame_locator("iframe.replay")
        side = viewer.locator(".pcail-replay-side")
        expect(side).to_have_css("background-color", DARK_PANEL)
        scene = viewer.locator("iframe.pcail-replay-scene")
        assert "darkMode=1" in (scene.get_attribute("src") or "")
        client_html = viewer.frame_locator("iframe.pcail-replay-scene").locator("html")
        expect(client_html).to_have_attribute("data-mantine-color-scheme", "dark")
        shot(page, "trust-labeling-800-dark")
    finally:
        context.close()


RHO = [0.02, 0.0, 0.02, -0.02, 0.0, 0.02] * 5
"""A progress rate that changes phase (eps 0.005) at neighbouring iterations."""
PHASES = [(r > 0.005) - (r < -0.005) for r in RHO]  # rising 1, steady 0, falling -1
SHIFTS = sum(1 for k in range(1, len(RHO)) if PHASES[k] != PHASES[k - 1])


def _pcail_run_with_shifts_and_rollouts(stack) -> int:
    """A pcail run whose rho shifts phase at neighbouring steps, with 25 episodes."""
    from pcail_service import metrics
    from pcail_service.models import Rollout

    run_id = stack.add_finished_run(
        "pcail", "Pendulum-v1", 0, [-900.0 + k for k in range(30)]
    )
    rho = RHO
    points = []
    for k, value in enumerate(rho):
        points.append((k, "schedule/rho", value))
        points.append((k, "schedule/alpha", 0.5 + 0.01 * k))
    with stack.factory() as session:
        metrics.write_points(session, run_id, points)
        for k in range(25):
            session.add(
                Rollout(
                    run_id=run_id,
                    step=k,
                    episode=0,
                    ret=-900.0 + k,
                    length=200,
                    artifact_key=f"runs/{run_id}/rollouts/{k}.npz",
                    info={"iteration": k},
                )
            )
        session.commit()
    return run_id


def _overlaps(boxes: list[dict]) -> list[tuple[dict, dict]]:
    return [
        (a, b)
        for i, a in enumerate(boxes)
        for b in boxes[i + 1 :]
        if a["row"] == b["row"]
        and a["left"] < b["left"] + b["width"]
        and b["left"] < a["left"] + a["width"]
    ]


def test_run_page_phase_labels_and_rollout_pages_at_800px_in_the_dark(
    stack, chromium
) -> None:
    run_id = _pcail_run_with_shifts_and_rollouts(stack)
    context = _dark_800(stack, chromium)
    page = context.new_page()
    try:
        stack.open_as(page, "researcher", f"/runs/{run_id}")
        for title in ("Alpha schedule", "Progress rate rho and smoothed return Rbar"):
            figure = page.get_by_role("img", name=title)
            expect(figure).to_have_attribute("data-markers", str(SHIFTS))
            boxes = json.loads(figure.get_attribute("data-marker-labels") or "[]")
            assert 0 < len(boxes) <= SHIFTS, boxes
            assert not _overlaps(boxes), _overlaps(boxes)
            assert len({b["row"] for b in boxes}) > 1  # neighbours stack in rows
        expect(page.get_by_text("Dashed lines: phase shifts").first).to_be_visible()
        pager = page.get_by_role("navigation", name="Rollout pages")
        expect(pager).to_contain_text("Page 1 of 2 · 25 episodes")
        rollouts = page.get_by_role("table", name="Rollouts")
        assert _page_width(page) <= 800
        expect(rollouts.locator("tbody tr")).to_have_count(20)
        shot(page, "trust-run-800-dark")
        pager.get_by_role("button", name="Older episodes").click()
        expect(rollouts.locator("tbody tr")).to_have_count(5)
    finally:
        context.close()
