"""The Runs table fits its box at 1280 and 800 px (issue 43, item 6).

Long names and tags are cut with an ellipsis (their whole text as the
title), Duration goes under 1400 px and Seed and Tags under 1000 px, so
Status, Score, Progress and every row's actions stay inside the table's box
with nothing to scroll sideways. Screenshots: ``test-artifacts/runs-table-*.png``.
"""

from __future__ import annotations

from datetime import UTC, datetime, timedelta

import pytest
from playwright.sync_api import expect

from tests.e2e.stack import shot

LONG = "a rather long run name that says everything about the sweep it came from"
TAGS = ["paper-core", "paper-cell:usv-operators/pcail-s/lf200", "sweep:lr-3e-4"]


@pytest.fixture(scope="module")
def runs(stack) -> list[int]:
    """Runs of every width that matters: long names and tags, a running run's
    speed and time left, an errored run's three actions."""
    from pcail_service.models import Run, RunTag

    ids = [
        stack.add_finished_run("pcail-s", "pcail/USVRecon-v0", s, [-5.0] * 6, name=LONG)
        for s in range(3)
    ]
    now = datetime.now(UTC)
    with stack.factory() as session:
        for run_id in ids:
            session.add_all(RunTag(run_id=run_id, tag=t) for t in TAGS)
        session.get(Run, ids[1]).status = "errored"
        running = session.get(Run, ids[2])
        running.status = "running"
        running.finished_at = None
        running.progress_done, running.progress_total = 400_000, 1_000_000
        running.started_at = now - timedelta(seconds=200)
        session.commit()
    return ids


def _right(locator) -> float:
    box = locator.bounding_box()
    assert box is not None
    return box["x"] + box["width"]


@pytest.mark.parametrize("width", [1280, 800])
def test_the_runs_table_fits_its_box(stack, chromium, runs, width) -> None:
    context = chromium.new_context(
        base_url=stack.url, viewport={"width": width, "height": 900}
    )
    context.set_default_timeout(60000)
    page = context.new_page()
    stack.open_as(page, "researcher", "/runs")
    table = page.get_by_role("table", name="Runs")
    expect(table.locator(f'tr[data-run-id="{runs[1]}"]')).to_be_visible()
    box = page.locator(".table-scroll")
    overflow = box.evaluate("e => e.scrollWidth - e.clientWidth")
    assert overflow <= 0, f"the table is {overflow} px wider than its box"
    edge = _right(box)
    for name in ("Status", "Score", "Progress", "Actions"):
        header = table.get_by_role("columnheader", name=name)
        expect(header).to_be_visible()
        assert _right(header) <= edge + 0.5, name
    for run_id in runs[:2]:
        delete = page.get_by_role("button", name=f"Delete run {run_id}")
        expect(delete).to_be_visible()
        assert _right(delete) <= edge + 0.5
    cancel = page.get_by_role("button", name=f"Cancel run {runs[2]}")
    assert _right(cancel) <= edge + 0.5
    name = table.locator(f'tr[data-run-id="{runs[0]}"] td[title="{LONG}"]')
    assert name.evaluate("e => e.scrollWidth > e.clientWidth")  # cut, whole on hover
    duration = table.get_by_role("columnheader", name="Duration")
    expect(duration).to_be_hidden()
    tags = table.get_by_role("columnheader", name="Tags")
    if width >= 1000:
        cell = table.locator(f'tr[data-run-id="{runs[0]}"] td.col-tags')
        assert set(str(cell.get_attribute("title")).split(", ")) == set(TAGS)
        assert cell.evaluate("e => e.scrollWidth > e.clientWidth")
    else:
        expect(tags).to_be_hidden()
    shot(page, f"runs-table-{width}")
    context.close()
