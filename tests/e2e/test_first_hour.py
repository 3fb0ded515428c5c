"""A researcher's first hour (issue 43) in headless Chromium against the real stack.

The paper's cell is launched from the form and shown beside its stored
paper-core result; runs that cannot succeed are refused at submission in the
form's terms; a label-free method shows no label fields; cancelling asks for
confirmation; a name at the length limit is cut with the full name on hover
at 800 px in the dark theme. Screenshots: ``test-artifacts/first-hour-*.png``.
"""

from __future__ import annotations

import io
import re

import numpy as np
import pytest
from playwright.sync_api import expect

from tests.conftest import peer_demos_skip_reason
from tests.e2e.stack import shot

CELL = "pendulum-pngail/pcail/lf200"
STORED = re.compile(
    r"± [\d.,]+ std over [1-5] seeds?|[1-5] seeds? made under earlier settings"
)
"""The stored result as the picker shows it, whichever of the cell's five seeds
the store holds under the current settings."""


def _bare_dataset(stack) -> int:
    """A plain obs/acts/episode_starts upload without confidence (item 7)."""
    rng = np.random.default_rng(0)
    buffer = io.BytesIO()
    np.savez(
        buffer,
        obs=rng.normal(size=(60, 3)).astype(np.float32),
        acts=rng.uniform(-1, 1, size=(60, 1)).astype(np.float32),
        episode_starts=np.array([0, 30]),
    )
    with stack.http("researcher") as client:
        made = client.post(
            "/datasets/upload",
            files={"file": ("bare.npz", buffer.getvalue())},
            data={"name": "first-hour bare", "env_id": "Pendulum-v1"},
        )
    assert made.status_code == 201, made.text
    return int(made.json()["id"])


@pytest.mark.skipif(peer_demos_skip_reason() is not None, reason="public files absent")
def test_the_papers_cell_launches_and_shows_its_stored_result(
    stack, browser_page
) -> None:
    page = browser_page
    stack.open_as(page, "researcher", "/launch")
    page.get_by_label("Paper cell").select_option(CELL)
    page.get_by_role("button", name="Use the paper's cell").click()
    chosen = page.get_by_test_id("paper-cell-chosen")
    expect(chosen).to_contain_text(CELL)
    # the seeds the report counts, or those made under earlier settings, apart
    expect(chosen).to_contain_text(STORED)
    assert (
        page.get_by_label("Dataset")
        .locator("option:checked")
        .inner_text()
        .startswith("suite/pendulum-pngail")
    )
    expect(page.get_by_label("total_timesteps", exact=True)).to_have_value("614400")
    shot(page, "first-hour-paper-cell-form")
    page.get_by_label("total_timesteps", exact=True).fill("2048")  # CPU is scarce
    page.get_by_role("button", name="Launch", exact=True).click()
    page.wait_for_url("**/runs/*")
    result = page.get_by_test_id("paper-result")
    expect(result).to_contain_text(f"paper-core {CELL}")
    expect(result).to_contain_text("this run")
    shot(page, "first-hour-paper-cell-run")
    # cancelling asks first (item 8); the run then ends cancelled
    page.get_by_role("button", name="Cancel", exact=True).click()
    page.get_by_role("button", name="Keep").click()
    expect(page.get_by_label("Run status")).not_to_contain_text("cancelled")
    page.get_by_role("button", name="Cancel", exact=True).click()
    page.get_by_role("button", name="Confirm cancel run", exact=False).click()
    expect(page.get_by_label("Run status")).to_contain_text("cancel", timeout=90000)


def test_a_run_that_cannot_succeed_is_refused_in_the_forms_terms(
    stack, browser_page
) -> None:
    bare = _bare_dataset(stack)
    page = browser_page
    stack.open_as(page, "researcher", "/launch")
    page.get_by_label("Algorithm", exact=True).select_option("pcail")
    page.get_by_label("Dataset", exact=True).select_option(str(bare))
    page.get_by_role("button", name="Launch", exact=True).click()
    alert = page.get_by_role("alert").filter(has_text="no ground-truth confidence")
    expect(alert).to_contain_text("choose a label set")
    assert "/" not in alert.inner_text().split("confidence")[0].replace("n/a", "")
    shot(page, "first-hour-refused")
    page.get_by_label("Algorithm", exact=True).select_option("gail")
    expect(page.get_by_test_id("no-labels")).to_contain_text("gail reads no labels")
    expect(page.get_by_label("Label set")).to_have_count(0)
    expect(page.get_by_label("label_fraction", exact=True)).to_have_count(0)
    shot(page, "first-hour-gail-no-labels")


def test_a_name_at_the_limit_is_cut_at_800px_in_the_dark(stack, chromium) -> None:
    name = "n" * 190 + " the end."
    assert len(name) <= 200
    run_id = stack.add_finished_run("gail", "Pendulum-v1", 0, [-900.0] * 6, name=name)
    context = chromium.new_context(
        base_url=stack.url,
        viewport={"width": 800, "height": 700},
        color_scheme="dark",
    )
    page = context.new_page()
    try:
        stack.open_as(page, "researcher", "/runs")
        row = page.locator(f"tr[data-run-id='{run_id}']")
        cell = row.locator("td.clip").first
        expect(cell).to_have_attribute("title", name)
        clone = row.get_by_role("button", name=f"Clone run {run_id}")
        box = clone.bounding_box()
        table = page.get_by_role("table", name="Runs").bounding_box()
        assert box is not None and table is not None
        assert cell.bounding_box()["width"] < 300
        background = page.evaluate(
            "getComputedStyle(document.querySelector('table.grid')).backgroundColor"
        )
        assert background == "rgb(27, 33, 48)", background  # the dark panel
        shot(page, "first-hour-long-name-800-dark")
        stack.open_as(page, "researcher", f"/runs/{run_id}")
        expect(page.get_by_label("Label set")).to_contain_text("no labels")
        title = page.locator("#run-title")
        assert title.bounding_box()["width"] <= 800
        expect(title).to_have_attribute("title", name)
        shot(page, "first-hour-run-page-800-dark")
    finally:
        context.close()
