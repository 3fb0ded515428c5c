"""The Datasets and Labeling pages on the real stack, in headless Chromium.

A researcher browses the bundled Pendulum set (statistics per source, a
trajectory's per-step chart) and uploads a file; a labeler labels two
segments of a demonstration, one brushed with the mouse and one marked with
the keyboard, undoes one, sees the coverage follow, moves and resizes the
other with the arrow keys, and the service returns the live segment with its
range, value and author. Screenshots:
``test-artifacts/datasets.png`` and ``test-artifacts/labeling.png``.
"""

from __future__ import annotations

import re

from playwright.sync_api import expect

from pcail.data.bundle import bundled_dataset_path
from tests.e2e.stack import shot

BRUSHED = re.compile(r"Brushed \[(\d+), (\d+)\)")


def _unlabeled_pendulum(stack) -> dict:
    """A copy of the bundled Pendulum set of this test's own: other tests (a
    frozen campaign) leave label sets on the bundled one."""
    with stack.http("researcher") as client:
        r = client.post(
            "/datasets/upload",
            files={
                "file": (
                    "pendulum.npz",
                    bundled_dataset_path("pendulum_mixture").read_bytes(),
                )
            },
            data={"name": "pendulum to label"},
        )
    assert r.status_code == 201, r.text
    return r.json()


def test_datasets_page_statistics_chart_and_upload(stack, browser_page) -> None:
    page = browser_page
    stack.open_as(page, "researcher", "/datasets")
    page.get_by_role("button", name="bundled/pendulum_mixture").click()
    stats = page.get_by_role("definition")
    stats.first.wait_for()
    assert stats.nth(0).inner_text() == "5" and stats.nth(1).inner_text() == "1000"
    sources = page.get_by_role("table", name="Return per source")
    assert "demonstrator optimal" in sources.inner_text()
    page.get_by_role("button", name="Trajectory 1").click()
    chart = page.get_by_role("figure", name="Trajectory 1 per step")
    chart.locator("canvas").wait_for()
    page.get_by_role("checkbox", name="action 0").check()
    assert page.locator(".u-legend .u-series").count() == 3  # step, reward, action 0
    shot(page, "datasets")

    form = page.get_by_role("form", name="Upload a dataset")
    form.get_by_label("Dataset file").set_input_files(
        str(bundled_dataset_path("pendulum_mixture"))
    )
    form.get_by_label("Name", exact=True).fill("uploaded-pendulum")
    form.get_by_role("button", name="Upload").click()
    page.get_by_role("button", name="uploaded-pendulum").wait_for()
    page.get_by_role("region", name="Dataset uploaded-pendulum").wait_for()
    assert form.get_by_label("Name", exact=True).input_value() == ""


def test_label_two_segments_undo_one_and_read_them_back(stack, browser_page) -> None:
    page = browser_page
    page.set_default_timeout(60000)  # the 3D client may stall a loaded machine for 30 s
    dataset = _unlabeled_pendulum(stack)
    stack.open_as(page, "labeler", f"/labeling?dataset={dataset['id']}")
    page.get_by_role("button", name="Create label set").click()
    page.get_by_text("Suggested next: trajectory 0").wait_for()
    coverage = page.get_by_label("Coverage")
    coverage.get_by_text("0 of 1000 steps labeled").wait_for()

    over = page.get_by_role("figure", name="Trajectory 0 per step").locator(".u-over")
    over.wait_for()
    box = over.bounding_box()
    y = box["y"] + box["height"] / 2
    page.mouse.move(box["x"] + box["width"] * 0.1, y)
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] * 0.3, y, steps=5)
    page.mouse.up()
    brushed = BRUSHED.search(page.get_by_label("Brushed range").inner_text())
    assert brushed, page.get_by_label("Brushed range").inner_text()
    t0, t1 = int(brushed[1]), int(brushed[2])
    assert 10 <= t0 < t1 <= 70
    page.keyboard.press("1")
    segments = page.get_by_role("table", name="Segments")
    segments.get_by_text(f"[{t0}, {t1})").wait_for()

    page.get_by_role("slider", name="Step").fill("150")
    page.keyboard.press("[")
    page.get_by_role("slider", name="Step").fill("179")
    page.keyboard.press("]")
    assert page.get_by_label("Brushed range").inner_text() == "Brushed [150, 180)"
    page.keyboard.press("0")
    segments.get_by_text("[150, 180)").wait_for()
    coverage.get_by_text(f"{t1 - t0 + 30} of 1000 steps labeled").wait_for()
    page.get_by_text(re.compile(r"Suggested next: trajectory [1-4]")).wait_for()
    rows = segments.get_by_role("row")
    assert rows.count() == 3
    assert "sub-optimal" in rows.nth(2).inner_text()
    assert "labeler@example.org" in rows.nth(2).inner_text()

    page.keyboard.press("Control+z")
    coverage.get_by_text(f"{t1 - t0} of 1000 steps labeled").wait_for()
    assert segments.get_by_role("row").count() == 2
    progress = page.get_by_role(
        "progressbar", name="Progress toward the target labeled fraction"
    )
    assert float(progress.get_attribute("value")) == (t1 - t0) / 1000

    segments.get_by_role("button", name=f"Select segment [{t0}, {t1})").click()
    page.keyboard.press("ArrowRight")
    page.keyboard.press("ArrowRight")
    page.keyboard.press("Shift+ArrowLeft")
    t0, t1 = t0 + 2, t1 + 1
    segments.get_by_text(f"[{t0}, {t1})").wait_for()

    with stack.http("labeler") as client:
        (label_set,) = client.get(
            "/labels/sets", params={"dataset_id": dataset["id"]}
        ).json()
        live = client.get(f"/labels/sets/{label_set['id']}/segments").json()
        history = client.get(
            f"/labels/sets/{label_set['id']}/segments", params={"history": True}
        ).json()
    fields = ("trajectory", "t0", "t1", "label", "author")
    assert [tuple(s[f] for f in fields) for s in live] == [
        (0, t0, t1, 1.0, "labeler@example.org")
    ]
    undone = {(s["t0"], s["t1"], s["label"]) for s in history if s["superseded_at"]}
    assert (150, 180, 0.0) in undone and len(undone) == 4  # the undo, three edits

    page.get_by_text("3D view in step").wait_for()
    page.get_by_role("slider", name="Step").fill("40")
    viewer = page.frame_locator("iframe.replay")
    # One play control: the viewer's own bar is hidden, the page's drives both.
    expect(viewer.locator(".pcail-replay-bar")).to_be_hidden()
    assert page.get_by_role("button", name="Play").count() == 1
    scrub = viewer.locator(".pcail-replay-scrub")
    expect(scrub).to_have_value("40")
    page.get_by_role("button", name="Play").click()
    expect(page.get_by_label("Current step")).not_to_have_text("40 / 199")
    page.get_by_role("button", name="Pause").click()
    shown = int(scrub.input_value())
    assert shown > 40
    expect(page.get_by_label("Current step")).to_have_text(f"{shown} / 199")
    shot(page, "labeling")
