"""What a W&B / MLflow / TensorBoard user expects of the dashboard (issue 17).

Charts with whole axis labels and a log scale, progress with speed and ETA,
offline API docs, not-found pages, downloads and notes on the run page,
comparing any metric grouped by tag with a config diff, tag search, the dark
theme, a phone-sized window and the favicon. Screenshots:
``test-artifacts/research-*.png``.
"""

from __future__ import annotations

import csv
import io
import re
from datetime import UTC, datetime, timedelta
from pathlib import Path

import httpx
from playwright.sync_api import expect

from tests.e2e.stack import ROOT, shot

BUNDLED = ROOT / "pcail" / "data" / "bundled" / "pendulum_mixture.npz"

AXES = """(name) => {
  const fig = [...document.querySelectorAll(`[aria-label="${name}"]`)]
    .find((e) => e.uplot);
  const u = fig && fig.uplot;
  if (!u) return null;
  const ctx = document.createElement("canvas").getContext("2d");
  return u.axes.map((a) => {
    ctx.font = a.font[0];
    const widest = Math.max(0, ...(a._values || []).map(
      (v) => ctx.measureText(v).width / devicePixelRatio));
    return {
      side: a.side, values: a._values, size: a._size, label: a.label,
      labelSize: a.labelSize, needed: a.ticks.size + a.gap + widest,
      distr: u.scales[a.scale || (a.side % 2 ? "y" : "x")].distr,
    };
  });
}"""
"""Each axis of a chart: its tick labels as drawn and the room they need."""


def _axes(page, name: str) -> list[dict]:
    try:
        page.wait_for_function(
            f"() => [...document.querySelectorAll('[aria-label=\"{name}\"]')]"
            ".find((e) => e.uplot)?.uplot.axes[1]._values?.length > 0"
        )
    except Exception:
        shot(page, "research-charts-not-drawn")  # what the page showed instead
        raise
    return page.evaluate(AXES, name)


def _whole(axes: list[dict]) -> None:
    for axis in axes:
        if axis["side"] % 2 == 1:  # vertical: labels fit beside the title
            assert axis["needed"] <= axis["size"], axis


def _add_metrics(stack, run_id: int, points: list[tuple[int, str, float]]) -> None:
    from pcail_service import metrics

    with stack.factory() as session:
        metrics.write_points(session, run_id, points)
        session.commit()


def test_charts_show_signs_and_thousands_and_a_log_scale(stack, browser_page) -> None:
    returns = [-1600.0, -1450.0, -1300.0, -1200.0, -1050.0, -1000.0]
    run_id = stack.add_finished_run(
        "pcail", "Pendulum-v1", 7, returns, steps_per_iteration=200_000
    )
    _add_metrics(
        stack,
        run_id,
        [(k, "schedule/rbar", -1500.0 + 100 * k) for k in range(6)]
        + [(k, "schedule/rho", 0.02 * (k - 2)) for k in range(6)]
        + [(k, "schedule/alpha", 1.0 - 0.1 * k) for k in range(6)],
    )
    page = browser_page
    stack.open_as(page, "researcher", f"/runs/{run_id}")
    axes = _axes(page, "Evaluation and training return")
    x, y = axes[0], axes[1]
    assert all(v.startswith("-") and "," in v for v in y["values"] if v), y
    assert any(v.endswith("M") for v in x["values"]), x  # 1.2M timesteps
    _whole(axes)
    rho = _axes(page, "Progress rate rho and smoothed return Rbar")
    rbar = rho[2]
    assert rbar["label"] == "Rbar" and all(v.startswith("-") for v in rbar["values"])
    _whole(rho)
    legend = page.locator(".u-legend").first.inner_text()
    assert "(mean" not in legend and "demonstrations" not in legend

    page.get_by_label("Evaluation and training return: log scale").check()
    page.wait_for_function(
        "() => document.querySelector('figure[aria-label=\"Evaluation and training "
        "return\"]')?.dataset.log === 'asinh'"
    )
    logged = _axes(page, "Evaluation and training return")
    assert logged[1]["distr"] == 4  # negative returns: asinh, signs kept
    signed = [v for v in logged[1]["values"] if v and v.startswith("-")]
    assert signed and all("," in v for v in signed if len(v) > 4), logged[1]
    _whole(logged)
    shot(page, "research-run-charts")

    page.goto(f"/compare?ids={run_id}")  # the Compare chart: "return" beside -1,000
    compared = _axes(page, "Evaluation return on Pendulum-v1")
    assert compared[1]["label"] == "return"
    assert all(v.startswith("-") and "," in v for v in compared[1]["values"] if v)
    _whole(compared)
    shot(page, "research-compare-negative")


def test_progress_shows_timesteps_speed_and_eta(stack, browser_page) -> None:
    from pcail_service.models import Run

    now = datetime.now(UTC)
    with stack.factory() as session:
        run = Run(
            name="still training",
            algo="pcail",
            env_id="Pendulum-v1",
            config={"algo": "pcail", "seed": 0},
            status="running",
            progress_done=2048,
            progress_total=1_000_448,
            started_at=now - timedelta(seconds=25),
        )
        session.add(run)
        session.commit()
        run_id = run.id
    _add_metrics(
        stack,
        run_id,
        [(0, "time/timesteps", 5120.0), (0, "perf/steps_per_s", 2000.0)],
    )
    page = browser_page
    stack.open_as(page, "researcher", f"/runs/{run_id}")
    expect(page.get_by_test_id("progress-text")).to_have_text(
        "5,120 / 1,000,448 timesteps (0 %)"
    )
    speed = page.get_by_test_id("progress-speed")
    expect(speed).to_contain_text("2,000 steps/s")
    expect(speed).to_contain_text("elapsed")
    expect(speed).to_contain_text("left")
    shot(page, "research-progress")
    page.goto("/runs?q=still+training")
    cell = page.locator(f"tr[data-run-id='{run_id}']")
    expect(cell).to_contain_text("/s")  # the average speed so far
    expect(cell).to_contain_text("left")
    with stack.factory() as session:
        row = session.get(Run, run_id)
        row.status = "cancelled"
        row.finished_at = datetime.now(UTC)
        session.commit()


def test_api_docs_render_with_no_outside_request(stack, browser_page) -> None:
    page = browser_page
    outside: list[str] = []
    page.on(
        "request",
        lambda r: (
            outside.append(r.url)
            if not r.url.startswith((stack.url, "blob:", "data:"))
            else None
        ),
    )
    page.goto("/docs")
    page.wait_for_url("**/api/v1/docs")
    page.locator(".swagger-ui .info .title").filter(
        has_text="PCAIL run service"
    ).wait_for()
    page.locator(".opblock-tag", has_text="runs").first.wait_for()
    shot(page, "research-swagger")
    page.goto("/api/v1/redoc")
    page.locator("h1", has_text="PCAIL run service").wait_for()
    shot(page, "research-redoc")
    assert outside == [], outside
    assert httpx.get(f"{stack.url}/favicon.ico").status_code == 200


def test_bad_or_missing_run_ids_show_a_way_back(stack, browser_page) -> None:
    page = browser_page
    asked: list[str] = []
    page.on("request", lambda r: asked.append(r.url))
    stack.open_as(page, "researcher", "/runs/abc")
    page.get_by_role("heading", name="No such run").wait_for()
    assert not [u for u in asked if "/api/v1/runs/abc" in u or "NaN" in u], asked
    assert "Input should be" not in page.content()
    page.get_by_role("link", name="Back to the runs").wait_for()
    page.goto("/runs/9999")
    page.get_by_role("heading", name="Run 9999 does not exist").wait_for()
    shot(page, "research-run-not-found")
    page.get_by_role("link", name="Back to the runs").click()
    page.wait_for_url("**/runs")
    page.goto("/nowhere")
    page.get_by_role("heading", name="No such page").wait_for()


def test_launch_presets_and_the_schedule_warning(stack, browser_page) -> None:
    page = browser_page
    stack.open_as(page, "researcher", "/launch")
    budget = page.get_by_role("group", name="Budget")
    expect(budget.get_by_role("radio", name=re.compile("^Quick look"))).to_be_checked()
    for name in ("Standard", "Paper budget"):
        expect(budget.get_by_text(name, exact=True)).to_be_visible()
    expect(page.get_by_test_id("budget-expected")).to_contain_text("steps/s")
    # a quick look never reaches PCAIL's schedule window, and says so
    expect(page.get_by_test_id("schedule-warning")).to_have_count(1)
    # two of Pendulum's 2048-transition iterations
    page.get_by_label("total_timesteps", exact=True).fill("4096")
    warning = page.get_by_test_id("schedule-warning")
    expect(warning).to_contain_text("This run has 2 iterations")
    expect(warning).to_contain_text("alpha stays at alpha0")
    shot(page, "research-launch-presets")
    budget.get_by_role("radio", name=re.compile("^Paper budget")).check()
    paper_budget = "614400"  # paper-core's Pendulum budget: 300 iterations of 2048
    expect(page.get_by_label("total_timesteps", exact=True)).to_have_value(paper_budget)
    expect(warning).to_have_count(0)


def test_run_page_names_labels_offers_downloads_and_keeps_notes(
    stack, browser_page
) -> None:
    from pcail_service.models import Run

    with stack.http("researcher") as client:
        me = client.get("/auth/me").json()["id"]
        # A dataset of its own: the labeling test expects the bundled one unlabeled.
        bundled = client.post(
            "/datasets/upload",
            files={"file": ("pendulum.npz", BUNDLED.read_bytes())},
            data={"name": "labeled for a run"},
        ).json()
        labels = client.post(
            "/labels/sets", json={"dataset_id": bundled["id"], "name": "my labels"}
        )
        assert labels.status_code == 201, labels.text
    run_id = stack.add_finished_run("pcail", "Pendulum-v1", 4, [-900.0, -700.0])
    with stack.factory() as session:
        run = session.get(Run, run_id)
        run.created_by_id = me
        run.dataset_id = bundled["id"]
        run.label_set_id = labels.json()["id"]
        session.commit()
    page = browser_page
    stack.open_as(page, "researcher", f"/runs/{run_id}")
    link = page.get_by_label("Label set").get_by_role("link", name="my labels v1")
    expect(link).to_have_attribute(
        "href", f"/labeling?dataset={bundled['id']}&set={labels.json()['id']}"
    )
    with page.expect_download() as got:
        page.get_by_role("button", name="Metrics (.csv)").click()
    download = got.value
    assert download.suggested_filename == f"run-{run_id}-metrics.csv"
    rows = list(csv.reader(io.StringIO(Path(download.path()).read_text())))
    assert rows[0] == ["step", "eval/return_mean", "time/timesteps"]
    assert rows[1] == ["0", "-900.0", "1000.0"]
    with page.expect_download() as got:
        page.get_by_role("button", name="Config (.json)").click()
    assert got.value.suggested_filename == f"run-{run_id}-config.json"
    page.get_by_role("button", name="Final policy (.zip)").click()
    expect(page.get_by_role("alert")).to_contain_text("has no final policy yet")

    page.get_by_label("Run notes").fill("lr too high: alpha never moved")
    page.get_by_role("button", name="Save note").click()
    page.get_by_role("status").filter(has_text="Note saved.").wait_for()
    page.reload()
    expect(page.get_by_label("Run notes")).to_have_value(
        "lr too high: alpha never moved"
    )
    shot(page, "research-run-extras")


def test_compare_any_metric_grouped_by_tag_with_a_config_diff(
    stack, browser_page
) -> None:
    from pcail_service.models import Run, RunTag

    made = []
    for seed, tag in ((0, "lr-high"), (1, "lr-high"), (2, "lr-low")):
        run_id = stack.add_finished_run(
            "gail", "Swimmer-v5", seed, [10.0 * seed, 20.0 * seed, 30.0]
        )
        _add_metrics(stack, run_id, [(k, "disc/loss", 0.7 - 0.1 * k) for k in range(3)])
        with stack.factory() as session:
            run = session.get(Run, run_id)
            run.tags = [RunTag(tag=tag), RunTag(tag="abl-swim")]
            run.config = {
                **run.config,
                "params": {"disc_lr": 0.01 if seed < 2 else 1e-4},
            }
            session.commit()
        made.append(run_id)
    page = browser_page
    stack.open_as(page, "researcher", "/runs?tag=abl,+lr-h")
    table = page.get_by_role("table", name="Runs")
    table.locator(f"tr[data-run-id='{made[0]}']").wait_for()
    expect(table.locator("tbody tr")).to_have_count(2)  # both parts match
    page.get_by_label("Tags contain").fill("no-such-tag")
    page.get_by_role("button", name="Clear the filters").click()

    page.goto(f"/compare?ids={','.join(map(str, made))}")
    page.locator("option", has_text="disc/loss").wait_for(state="attached")
    page.get_by_label("Metric").select_option("disc/loss")
    page.get_by_label("Group by").select_option("tag")
    chart = page.get_by_role("img", name="disc/loss on Swimmer-v5")
    chart.wait_for()
    assert int(chart.get_attribute("data-points")) > 0
    legend = page.locator(".u-legend").first  # redrawn once the grouping applies
    expect(legend).to_contain_text("lr-high mean (2 runs)")
    expect(legend).to_contain_text("lr-low mean (1 run)")
    diff = page.get_by_role("table", name="Config differences")
    rows = {
        r.locator("th").inner_text(): [c.inner_text() for c in r.locator("td").all()]
        for r in diff.locator("tbody tr").all()
    }
    assert rows["params.disc_lr"] == ["0.01", "0.01", "0.0001"]
    assert rows["seed"] == ["0", "1", "2"]
    assert "algo" not in rows  # the same in every run
    shot(page, "research-compare")


def test_datasets_uploads_confirm_refuse_in_sentences_and_delete(
    stack, browser_page
) -> None:
    page = browser_page
    stack.open_as(page, "researcher", "/datasets")
    form = page.get_by_role("form", name="Upload a dataset")
    form.get_by_label("Dataset file").set_input_files(
        {"name": "notes.txt", "mimeType": "text/plain", "buffer": b"hello"}
    )
    form.get_by_role("button", name="Upload").click()
    refused = form.get_by_role("alert")
    expect(refused).to_contain_text("notes.txt was not added")
    assert "/tmp" not in refused.inner_text()
    form.get_by_label("Dataset file").set_input_files(
        {
            "name": "mine.npz",
            "mimeType": "application/octet-stream",
            "buffer": BUNDLED.read_bytes(),
        }
    )
    form.get_by_label("Name").fill("my upload")
    form.get_by_role("button", name="Upload").click()
    expect(form.get_by_role("status")).to_contain_text('Added "my upload"')
    page.get_by_role("button", name="Trajectory 1", exact=True).click()
    _whole(_axes(page, "Trajectory 1 per step"))  # the per-step chart too
    shot(page, "research-datasets-uploaded")
    form.get_by_label("Dataset file").set_input_files(
        {
            "name": "mine.npz",
            "mimeType": "application/octet-stream",
            "buffer": BUNDLED.read_bytes(),
        }
    )
    form.get_by_label("Name").fill("my upload")
    form.get_by_role("button", name="Upload").click()
    expect(form.get_by_role("alert")).to_contain_text("choose another name")
    page.get_by_role("button", name="Delete this dataset").click()
    page.get_by_role("button", name="Confirm: delete dataset my upload").click()
    expect(
        page.get_by_role("status").filter(has_text="Deleted dataset")
    ).to_be_visible()
    expect(page.get_by_role("button", name="my upload")).to_have_count(0)


def test_dark_theme_and_a_phone_sized_window(stack, chromium) -> None:
    context = chromium.new_context(
        base_url=stack.url,
        viewport={"width": 390, "height": 844},
        color_scheme="dark",
    )
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    try:
        run_id = stack.add_finished_run("bc", "Pendulum-v1", 8, [-1200.0, -1100.0])
        stack.open_as(page, "researcher", f"/runs/{run_id}")
        page.get_by_role("img", name="Evaluation and training return").wait_for()
        background = page.evaluate("getComputedStyle(document.body).backgroundColor")
        page_bg = page.evaluate(
            "getComputedStyle(document.documentElement).backgroundColor"
        )
        assert page_bg in ("rgb(18, 22, 31)",) or background == "rgb(18, 22, 31)"
        stroke = page.evaluate(
            "(() => { const u = document.querySelector('figure[aria-label="
            '"Evaluation and training return"]\').uplot; const s = u.axes[1].stroke;'
            " return typeof s === 'function' ? s(u, 1) : s; })()"
        )
        assert stroke == "#e3e8f2"  # tick labels in the dark theme's ink
        shot(page, "research-dark-phone-run")
        page.goto("/runs")
        page.get_by_role("table", name="Runs").wait_for()
        for link in (
            page.get_by_role("navigation", name="Main").get_by_role("link").all()
        ):
            box = link.bounding_box()
            assert box and box["x"] >= 0 and box["x"] + box["width"] <= 390, box
        width = page.evaluate("document.documentElement.scrollWidth")
        assert width <= 392, width  # the table scrolls inside its box
        shot(page, "research-dark-phone-runs")
        for path, name in (
            ("/launch", "launch"),
            ("/datasets", "datasets"),
            (f"/compare?ids={run_id}", "compare"),
            ("/labeling", "labeling"),
            ("/drive", "drive"),
        ):
            page.goto(path)
            page.get_by_role("heading", level=1).first.wait_for()
            page.wait_for_timeout(500)
            width = page.evaluate("document.documentElement.scrollWidth")
            shot(page, f"research-dark-phone-{name}")
            assert width <= 392, (path, width)
    finally:
        context.close()
    assert not errors, errors
