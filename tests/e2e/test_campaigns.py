"""A labeling campaign as a team runs it, in headless Chromium on the real stack.

Two labelers and a reviewer (a researcher), each in their own browser
context: the reviewer opens a campaign on the bundled Pendulum set with
full overlap, both labelers answer their queues (neither sees the other's
answer before giving their own), the agreement appears, the reviewer
resolves the disagreements in the item view, freezes the campaign into a
label set, exports it from the page as Label Studio tasks and imports the
file back, and a tiny run trains on the frozen set. Screenshots:
``test-artifacts/campaign-*.png``.
"""

from __future__ import annotations

import re

from playwright.sync_api import expect

from tests.e2e.stack import PASSWORD, shot

TINY_RUN = {
    "algo": "2iwil",
    "env_id": "Pendulum-v1",
    "total_timesteps": 512,
    "eval_every": 1,
    "eval_episodes": 1,
    "device": "cpu",
    "ppo": {"n_steps": 64},
}
"""Two PPO iterations of 4 x 64 steps, one evaluation episode each."""


def _labeler(stack, name: str) -> None:
    stack.emails[name] = f"{name}@example.org"
    with stack.http("admin") as client:
        made = client.post(
            "/users",
            json={
                "email": stack.emails[name],
                "password": PASSWORD,
                "role": "labeler",
                "must_change_password": False,
            },
        )
        assert made.status_code == 201, made.text
    stack.tokens[name] = stack._login(name)


def _context(stack, chromium, role: str, path: str):
    context = chromium.new_context(
        base_url=stack.url, viewport={"width": 1280, "height": 900}
    )
    context.set_default_timeout(60000)
    page = context.new_page()
    stack.open_as(page, role, path)
    return context, page


def _answer_queue(page, label_of) -> list[str]:
    """Answer every item of the queue; the other answers seen after each."""
    seen = []
    queue = page.get_by_role("region", name="Your queue")
    while True:
        done = queue.get_by_label("Queue done")
        item = queue.get_by_role("region", name=re.compile(r"^Item \d+"))
        expect(done.or_(item)).to_be_visible()
        if done.is_visible():
            return seen
        text = item.inner_text()
        trajectory = int(re.search(r"Trajectory (\d+)", text)[1])
        assert item.get_by_role("list", name="Other answers").count() == 0, (
            "the other answers stay hidden until one answers"
        )
        verb = "optimal (1)" if label_of(trajectory) else "sub-optimal (0)"
        item.get_by_role("button", name=f"Answer: {verb}").click()
        others = queue.get_by_role("list", name="Other answers")
        others.wait_for()
        seen.append(others.inner_text())
        queue.get_by_role("button", name="Next item").click()
        # the answered item leaves at once and never comes back while the
        # next one loads (it used to, offering a second answer)
        expect(others).to_have_count(0)


def test_two_labelers_and_a_reviewer_freeze_a_campaign_a_run_trains_on(
    stack, chromium, tmp_path
) -> None:
    for name in ("ann", "ben"):
        _labeler(stack, name)
    with stack.http() as client:
        rows = client.get("/datasets").json()["data"]
    dataset = next(d for d in rows if d["name"] == "bundled/pendulum_mixture")

    reviewer_ctx, reviewer = _context(
        stack, chromium, "researcher", f"/campaigns?dataset={dataset['id']}"
    )
    form = reviewer.get_by_role("form", name="New campaign")
    form.get_by_label("Campaign name").fill("e2e team")
    form.get_by_label("Share to label").fill("0.06")
    form.get_by_label("Overlap", exact=True).fill("1")
    form.get_by_label("ann@example.org").check()
    form.get_by_label("ben@example.org").check()
    shot(reviewer, "campaign-new")
    form.get_by_role("button", name="Open campaign").click()
    reviewer.wait_for_url(re.compile(r".*campaign=\d+"))
    campaign_id = int(re.search(r"campaign=(\d+)", reviewer.url)[1])
    progress = reviewer.get_by_role("region", name="Labelers' progress")
    expect(progress).to_contain_text("ann@example.org: 0 of 3 answered")
    expect(progress).to_contain_text("ben@example.org: 0 of 3 answered")

    path = f"/campaigns?dataset={dataset['id']}&campaign={campaign_id}"
    ann_ctx, ann = _context(stack, chromium, "ann", path)
    ben_ctx, ben = _context(stack, chromium, "ben", path)
    try:
        expect(ann.get_by_label("Your progress")).to_contain_text("0 of 3 answered")
        ann.get_by_role("figure").first.locator("canvas").wait_for()
        shot(ann, "campaign-labeler-queue")
        ann_saw = _answer_queue(ann, lambda traj: int(traj % 2 == 0))
        assert all("ben@example.org: not yet" in s for s in ann_saw), ann_saw
        expect(ann.get_by_label("Your progress")).to_contain_text("3 of 3 answered")
        # ann calls even trajectories optimal; ben agrees but on his first item
        firsts: list[int] = []

        def bens(traj: int) -> int:
            firsts.append(traj)
            return int(traj % 2 == 0) if len(firsts) > 1 else int(traj % 2 == 1)

        ben_saw = _answer_queue(ben, bens)
        assert all("ann@example.org: " in s for s in ben_saw), ben_saw
        shot(ben, "campaign-labeler-answered")
    finally:
        ann_ctx.close()
        ben_ctx.close()

    with stack.http() as client:
        items = client.get(f"/campaigns/{campaign_id}/items").json()
    disagreements = [i for i in items if i["status"] == "review"]
    assert len(disagreements) == 1 and disagreements[0]["trajectory"] == firsts[0]

    reviewer.reload()
    agreement = reviewer.get_by_role("region", name="Agreement")
    expect(
        agreement.get_by_role("table", name="Cohen's kappa per pair")
    ).to_be_visible()
    expect(agreement.get_by_label("Krippendorff's alpha")).to_contain_text(
        f"{len(disagreements)} review"
    )
    consensus_bars = agreement.get_by_role(
        "img", name="Agreement with the consensus (overlapped items)"
    )
    expect(consensus_bars).to_contain_text("ann@example.org")
    shot(reviewer, "campaign-agreement")

    review = reviewer.get_by_role("region", name="Review")
    buttons = review.get_by_role("button", name="Review", exact=True)
    for left in range(len(disagreements), 0, -1):
        expect(buttons).to_have_count(left)
        buttons.first.click()
        item = review.get_by_role("region", name=re.compile(r"^Item \d+"))
        item.locator("canvas").wait_for()
        if left == len(disagreements):
            shot(reviewer, "campaign-review")
        item.get_by_role("button", name="Resolve: sub-optimal (0)").click()
    expect(review).to_contain_text("Nothing to review.")
    expect(agreement.get_by_label("Krippendorff's alpha")).to_contain_text(
        f"{len(disagreements)} resolved"
    )
    reviewer.get_by_role("button", name="Freeze into a label set").click()
    frozen = reviewer.get_by_label("Frozen", exact=True)
    expect(frozen).to_contain_text("Frozen into label set")
    label_set_id = int(re.search(r"#(\d+)", frozen.inner_text())[1])
    shot(reviewer, "campaign-frozen")

    # the page's files panel: the frozen set out as Label Studio tasks, and back in
    files = reviewer.get_by_role("region", name="Files")
    files.get_by_label(re.compile(r"^Format")).select_option("labelstudio")
    files.get_by_label(re.compile(r"^Label set")).select_option(str(label_set_id))
    with reviewer.expect_download() as download:
        files.get_by_role("link", name="Export label set").click()
    exported = tmp_path / "tasks.json"
    download.value.save_as(exported)
    form = files.get_by_role("form", name="Import")
    form.get_by_label(re.compile(r"^Name")).fill("from label studio")
    form.get_by_label(re.compile(r"^File")).set_input_files(str(exported))
    form.get_by_role("button", name="Import").click()
    imported = form.get_by_role("status")
    expect(imported).to_contain_text("Imported label set #")
    imported_id = int(re.search(r"#(\d+)", imported.inner_text())[1])
    reviewer_ctx.close()

    with stack.http() as client:
        label_set = client.get(f"/labels/sets/{label_set_id}").json()
        assert label_set["provenance"]["rule"] == "majority"
        assert label_set["provenance"]["labelers"] == [
            "ann@example.org",
            "ben@example.org",
        ]
        segments = client.get(f"/labels/sets/{label_set_id}/segments").json()
        back = client.get(f"/labels/sets/{imported_id}/segments").json()
        assert [(s["trajectory"], s["t0"], s["t1"], s["label"]) for s in back] == [
            (s["trajectory"], s["t0"], s["t1"], s["label"]) for s in segments
        ]
        decided = {
            (i["trajectory"], i["t0"]): float(i["trajectory"] % 2 == 0) for i in items
        }
        decided[(firsts[0], disagreements[0]["t0"])] = 0.0  # the reviewer's call
        assert {(s["trajectory"], s["t0"]): s["label"] for s in segments} == decided
        run = client.post(
            "/runs",
            json={
                "config": TINY_RUN,
                "dataset_id": dataset["id"],
                "label_set_id": label_set_id,
            },
        )
        assert run.status_code == 202, run.text
    done = stack.wait_run(
        run.json()["id"],
        lambda r: r["status"] in ("succeeded", "failed", "errored"),
        timeout=300,
    )
    assert done["status"] == "succeeded", done.get("traceback") or done
    assert done["label_set_id"] == label_set_id
