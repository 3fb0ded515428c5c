"""The dashboard in headless Chromium against the real stack (tests/e2e/stack.py).

A PCAIL run is launched from the form with a tiny budget, trained by the
real worker and watched to its end; the runs table, the comparison and the
roles are checked on the same service. Screenshots of every page go to
``test-artifacts/dashboard-*.png``.
"""

from __future__ import annotations

import importlib.metadata
import re

import httpx
from playwright.sync_api import expect

import pcail
from tests.e2e.stack import ROOT, shot

BUNDLED = ROOT / "pcail" / "data" / "bundled" / "pendulum_mixture.npz"

TINY = {
    "total_timesteps": "512",
    "eval_every": "1",
    "eval_episodes": "1",
    "device": "cpu",
    "ppo.n_steps": "64",
    "params.assess_pretrain_steps": "20",
    "params.assess_updates": "2",
}
"""Two PPO iterations of 4 x 64 steps on Pendulum, one evaluation episode each."""


def _field(page, name: str):
    return page.get_by_label(name, exact=True)


def test_the_app_is_served_at_root_without_shadowing_the_api(stack) -> None:
    index = httpx.get(f"{stack.url}/")
    assert index.status_code == 200 and '<div id="root">' in index.text
    deep = httpx.get(f"{stack.url}/runs/12")
    assert deep.status_code == 200 and deep.text == index.text
    assert httpx.get(f"{stack.url}/api/v1/nothing-here").status_code == 404
    assert httpx.get(f"{stack.url}/viewer/nothing").status_code == 404
    assert httpx.get(f"{stack.url}/assets/missing.js").status_code == 404
    assert httpx.get(f"{stack.url}/api/v1/viewer/").status_code == 200


def test_sign_in_explains_a_wrong_password_then_shows_the_navigation(
    stack, browser_page
) -> None:
    page = browser_page
    page.goto("/runs")
    page.wait_for_url("**/signin?next=%2Fruns")
    page.get_by_label("Email").fill(stack.emails["researcher"])
    page.get_by_label("Password").fill("not-the-password")
    page.get_by_role("button", name="Sign in").click()
    assert page.get_by_role("alert").inner_text() == "wrong email or password"
    shot(page, "dashboard-signin")
    stack.sign_in(page, "researcher")
    page.wait_for_url("**/runs")
    nav = page.get_by_role("navigation", name="Main")
    for link in ("Runs", "Launch", "Compare"):
        assert nav.get_by_role("link", name=link).is_visible()
    page.get_by_role("button", name="Sign out").click()
    page.get_by_role("button", name="Sign in").wait_for()


def test_launch_a_pcail_run_from_the_form_and_watch_it_train(
    stack, browser_page
) -> None:
    page = browser_page
    stack.open_as(page, "researcher", "/launch")
    page.get_by_role("heading", name="Launch a run").wait_for()
    with stack.http() as client:
        presets = {t["env_id"]: t for t in client.get("/presets").json()}
        before = client.get("/runs").json()["count"]
    quick = presets["Pendulum-v1"]["presets"][0]
    # The quick preset is the default: a few minutes, with evaluations.
    expect(page.get_by_role("radio", name=re.compile("^Quick look"))).to_be_checked()
    expect(_field(page, "total_timesteps")).to_have_value(str(quick["total_timesteps"]))
    assert _field(page, "eval_every").input_value() == str(quick["eval_every"])
    assert (
        _field(page, "Dataset")
        .locator("option:checked")
        .inner_text()
        .startswith("bundled/pendulum_mixture")
    )

    # An invalid value is explained before anything is sent.
    _field(page, "total_timesteps").fill("-5")
    page.get_by_role("button", name="Launch", exact=True).click()
    problem = page.get_by_text("total_timesteps: must be >= 1, got -5")
    assert problem.is_visible()
    assert _field(page, "total_timesteps").get_attribute("aria-invalid") == "true"
    shot(page, "dashboard-launch-invalid")

    # A task without data lists none of another task's and says where to get
    # some (a gymnasium task outside the suites: the paper's tasks have the
    # suites' datasets wherever the public files were fetched).
    _field(page, "total_timesteps").fill("512")
    expect(page.get_by_role("radio", name=re.compile("^Custom"))).to_be_checked()
    _field(page, "Environment").select_option("InvertedPendulum-v5")
    expect(_field(page, "Dataset").locator("option")).to_have_count(1)
    hint = page.get_by_role("note").filter(has_text="pcail data import")
    expect(hint).to_be_visible()
    page.get_by_role("button", name="Launch", exact=True).click()
    expect(
        page.get_by_text("there is no InvertedPendulum-v5 dataset yet")
    ).to_be_visible()
    shot(page, "dashboard-launch-no-data")

    # A value only the server can judge (a dataset deleted meanwhile) comes
    # back under its field, once.
    with stack.http() as client:
        doomed = client.post(
            "/datasets/upload",
            files={"file": ("pendulum.npz", BUNDLED.read_bytes())},
            data={"name": "soon gone"},
        )
        assert doomed.status_code == 201, doomed.text
    page.reload()
    _field(page, "Dataset").locator("option", has_text="soon gone").wait_for(
        state="attached"
    )
    _field(page, "Dataset").select_option(str(doomed.json()["id"]))
    with stack.http("admin") as client:
        gone = client.delete(f"/datasets/{doomed.json()['id']}")
        assert gone.status_code == 204, gone.text
    _field(page, "total_timesteps").fill("512")
    page.get_by_role("button", name="Launch", exact=True).click()
    refused = page.get_by_role("alert").filter(has_text="does not exist")
    refused.wait_for()
    assert refused.count() == 1  # said once, under the field
    assert _field(page, "Dataset").get_attribute("aria-invalid") == "true"
    with stack.http() as client:
        assert client.get("/runs").json()["count"] == before

    page.reload()
    _field(page, "Environment").select_option("Pendulum-v1")
    page.get_by_text("PPO (the environment's defaults)").click()
    page.get_by_text("Method hyper-parameters").click()
    for name, value in TINY.items():
        if name == "device":
            _field(page, name).select_option(value)
        else:
            _field(page, name).fill(value)
    _field(page, "Run name").fill("e2e pcail")
    _field(page, "Tags").fill("e2e, tiny")
    page.get_by_role("button", name="Launch", exact=True).click()
    page.wait_for_url(re.compile(r".*/runs/\d+$"))
    run_id = int(page.url.rsplit("/", 1)[1])
    page.get_by_role("heading", name=f"Run {run_id}: e2e pcail").wait_for()

    status = page.get_by_label("Run status")
    status.filter(has_text="succeeded").wait_for(timeout=150_000)
    run = stack.wait_run(run_id, lambda r: r["status"] == "succeeded", timeout=10)
    assert run["config"]["total_timesteps"] == 512
    assert run["config"]["ppo"]["n_steps"] == 64 and run["tags"] == ["e2e", "tiny"]

    alpha = page.get_by_role("img", name="Alpha schedule")
    page.wait_for_function(
        "() => Number(document.querySelector('[aria-label=\"Alpha schedule\"]')"
        "?.dataset.points) >= 2"
    )
    assert int(alpha.get_attribute("data-points")) >= 2
    returns = page.get_by_role("img", name="Evaluation and training return")
    assert int(returns.get_attribute("data-points")) >= 2
    assert '"total_timesteps": 512' in page.get_by_label("Run config").inner_text()
    expect(page.get_by_test_id("progress-text")).to_have_text(
        "512 / 512 timesteps (100 %)"
    )
    expect(page.get_by_label("Run log")).to_contain_text(": eval return ")
    versions = page.get_by_test_id("run-versions")
    expect(versions).to_contain_text(f"pcail {pcail.__version__}")
    expect(versions).to_contain_text(f"torch {importlib.metadata.version('torch')}")
    page.get_by_role("img", name="Histogram of confidence").wait_for()
    shot(page, "dashboard-run")

    rollouts = page.get_by_role("table", name="Rollouts").locator("tbody tr")
    assert rollouts.count() >= 1
    rollouts.first.get_by_role("button", name="Replay").click()
    frame = page.frame_locator("iframe[title^='Replay of rollout']")
    frame.locator("#viewer[data-state='ready']").wait_for(timeout=90_000)
    shot(page, "dashboard-replay")


def test_runs_table_filters_sorts_and_compares(stack, browser_page) -> None:
    made = [
        stack.add_finished_run(
            "gail", "Hopper-v5", s, [100.0 * s + r for r in (0, 50, 90)]
        )
        for s in (0, 1)
    ] + [
        stack.add_finished_run("pcail", "Hopper-v5", s, [300.0 + 10 * s, 900.0, 1500.0])
        for s in (0, 1)
    ]
    page = browser_page
    stack.open_as(page, "researcher", "/runs")
    table = page.get_by_role("table", name="Runs")
    table.locator(f"tr[data-run-id='{made[-1]}']").wait_for()

    page.get_by_label("Algorithm", exact=True).select_option("gail")
    page.wait_for_function(
        "() => [...document.querySelectorAll('tr[data-run-id]')]"
        ".every(r => r.children[4].textContent === 'gail')"
    )
    shown = {
        int(r.get_attribute("data-run-id"))
        for r in table.locator("tbody tr[data-run-id]").all()
    }  # other tests on the shared stack add gail runs of their own
    assert set(made[:2]) <= shown and not set(made[2:]) & shown
    page.get_by_label("Algorithm", exact=True).select_option(label="any")
    page.get_by_role("button", name="Sort by score").click()  # highest first
    page.wait_for_url("**sort=score**")
    table.locator(f"tbody tr[data-run-id='{made[3]}']").wait_for()
    assert table.locator("tbody tr").first.get_attribute("data-run-id") == str(made[3])
    shot(page, "dashboard-runs")

    doomed = stack.add_finished_run("bc", "Pendulum-v1", 9, [-900.0], name="doomed")
    page.get_by_label("Name contains").fill("doomed")
    page.get_by_role("button", name=f"Delete run {doomed}").click()
    page.get_by_role("button", name=f"Confirm delete run {doomed}").click()
    page.get_by_role("status").filter(has_text=f"Deleted run {doomed}").wait_for()
    with stack.http() as client:
        assert client.get(f"/runs/{doomed}").status_code == 404
    page.get_by_label("Name contains").fill("")

    page.get_by_role("button", name=f"Clone run {made[0]}").click()
    page.get_by_role("heading", name=f"Launch a clone of run {made[0]}").wait_for()
    expect(_field(page, "Algorithm")).to_have_value("gail")  # once the run is read
    expect(_field(page, "Environment")).to_have_value("Hopper-v5")
    page.go_back()

    for run_id in made:
        page.get_by_role("checkbox", name=f"Select run {run_id}").check()
    page.get_by_role("button", name="Compare selected (4)").click()
    page.wait_for_url("**/compare?ids=*")
    chart = page.get_by_role("img", name="Evaluation return on Hopper-v5")
    chart.wait_for()
    assert int(chart.get_attribute("data-points")) > 0
    scores = page.get_by_role("table", name="Final scores")
    rows = {
        r.locator("th").inner_text(): r.locator("td").first.inner_text()
        for r in scores.locator("tbody tr").all()
    }
    assert rows["pcail"] == "901.7 ± 1.7 (2)"  # scores 900 and 903.3
    assert rows["gail"] == "96.7 ± 50.0 (2)"  # scores 46.7 and 146.7
    shot(page, "dashboard-compare")


def test_a_labeler_sees_no_launch_form_and_no_run_actions(stack, browser_page) -> None:
    page = browser_page
    stack.open_as(page, "labeler", "/runs")
    page.get_by_role("heading", name="Runs").wait_for()
    nav = page.get_by_role("navigation", name="Main")
    assert nav.get_by_role("link", name="Runs").is_visible()
    assert nav.get_by_role("link", name="Launch").count() == 0
    assert page.get_by_role("link", name="Launch a run").count() == 0
    page.get_by_role("table", name="Runs").locator("tbody tr").first.wait_for()
    assert (
        page.get_by_role("button", name=re.compile(r"^(Cancel|Delete|Clone)")).count()
        == 0
    )
    page.goto("/launch")
    assert "not available to the labeler role" in page.get_by_role("alert").inner_text()
    assert page.get_by_role("button", name="Launch", exact=True).count() == 0
    shot(page, "dashboard-labeler")
