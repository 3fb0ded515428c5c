"""The Drive page in headless Chromium: keyboard-driven episodes become trajectories.

A Python operator reads the boat's position from the heads-up display and
holds W/A/D like a person would (throttle, port, starboard). On layout seed
27 aiming straight at the target runs into a rock; following the planned
route reaches the target. Closing the tab mid-episode leaves a truncated
trajectory. The simulation runs 4 times faster than the task's 2 Hz.
"""

from __future__ import annotations

import time
import uuid

import numpy as np
from playwright.sync_api import expect

from pcail.envs.usv.env import USVReconEnv
from pcail.envs.usv.layout import Layout
from pcail.envs.usv.planner import plan_route
from tests.e2e.stack import shot

SEED = 27
SPEED = 4
READ_HUD = """() => {
  const value = (name) =>
    document.querySelector(`output[aria-label="${name}"]`)?.dataset.value ?? null;
  const outcome = document.querySelector('[role="status"][aria-label="Outcome"]');
  return { pose: value("Position"), step: value("Step"),
           outcome: outcome ? outcome.textContent : null };
}"""


class Keys:
    """The keys held down, changed only when the wanted set changes."""

    def __init__(self, page) -> None:
        self.page = page
        self.held: set[str] = set()

    def hold(self, wanted: set[str]) -> None:
        for key in self.held - wanted:
            self.page.keyboard.up(key)
        for key in wanted - self.held:
            self.page.keyboard.down(key)
        self.held = wanted


def wanted_keys(pose: np.ndarray, point: np.ndarray) -> set[str]:
    dx, dy = point - pose[:2]
    error = np.arctan2(dy, dx) - pose[2]
    bearing = -np.degrees(np.arctan2(np.sin(error), np.cos(error)))  # + starboard
    keys = {"KeyW"} if abs(bearing) < 50 else set()
    if bearing > 8:
        keys.add("KeyD")
    elif bearing < -8:
        keys.add("KeyA")
    return keys


def drive_episode(page, waypoints: list[np.ndarray], timeout: float = 40.0) -> str:
    """Steer along ``waypoints`` from the HUD until the outcome banner shows."""
    keys = Keys(page)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        hud = page.evaluate(READ_HUD)
        if hud["outcome"]:
            keys.hold(set())
            return str(hud["outcome"])
        if hud["pose"]:
            pose = np.array([float(v) for v in hud["pose"].split(",")])
            while len(waypoints) > 1 and np.hypot(*(waypoints[0] - pose[:2])) < 6:
                waypoints.pop(0)
            keys.hold(wanted_keys(pose, waypoints[0]))
    raise AssertionError("the episode did not end in time")


def test_drive_to_a_collision_and_to_the_target_then_close_mid_episode(
    stack, browser_page
) -> None:
    page = browser_page
    layout = Layout.from_dict(USVReconEnv().reset(seed=SEED)[1]["layout"])
    name = f"e2e-drives-{uuid.uuid4().hex[:6]}"
    stack.open_as(page, "researcher", "/drive")
    page.get_by_label("New recording dataset").fill(name)
    page.get_by_role("button", name="Create dataset").click()
    record_into = page.get_by_label("Record into")
    page.wait_for_function(
        "n => [...document.querySelectorAll('option')]"
        ".some(o => o.selected && o.textContent.startsWith(n))",
        arg=name,
    )
    assert record_into.evaluate("s => s.selectedOptions[0].textContent").startswith(
        name
    )
    page.get_by_label("Layout seed").fill(str(SEED))
    page.get_by_label("Simulation speed").fill(str(SPEED))
    page.get_by_role("button", name="Connect").click()

    page.get_by_role("button", name="Start episode").click()
    # the banner reads "Collision", then "Collision · stored as trajectory 0"
    # once the recording is saved: a loaded machine may show either first
    assert drive_episode(page, [layout.target.copy()]).startswith("Collision")
    page.get_by_role("button", name="Start next episode").click()
    page.wait_for_function(
        "() => !document.querySelector('[aria-label=\"Outcome\"]')", timeout=5000
    )
    outcome = drive_episode(page, list(plan_route(layout, inflation=6.0)))
    assert outcome.startswith("Target reached")
    page.get_by_role("img", name="Practice curve").wait_for()
    shot(page, "drive")

    with stack.http("researcher") as api:
        dataset = next(
            d
            for d in api.get("/datasets", params={"limit": 500}).json()["data"]
            if d["name"] == name
        )
        rows = api.get(f"/datasets/{dataset['id']}/trajectories").json()["data"]
        assert [r["meta"]["outcome"] for r in rows] == ["collision", "success"]
        crash, arrival = (r["meta"] for r in rows)
        assert crash["collision"] and crash["min_clearance"] < 0
        assert crash["path_efficiency"] is None
        assert arrival["success"] and 0.9 < arrival["path_efficiency"] < 1.5
        assert arrival["path_efficiency"] == (
            arrival["path_length"] / arrival["straight_line_distance"]
        )
        assert arrival["operator"] == stack.emails["researcher"]
        assert arrival["devices"] == ["keyboard"] and arrival["layout_seed"] == SEED
        assert crash["session"] == arrival["session"] and arrival["episode"] == 1
        practice = api.get(
            "/drive/practice", params={"env_id": "pcail/USVRecon-v0"}
        ).json()
        assert [e["outcome"] for e in practice["episodes"]][-2:] == [
            "collision",
            "success",
        ]

        page.get_by_role("button", name="Start next episode").click()
        # until the server's new episode arrives the HUD still shows the last
        # one (step 109, "Target reached"): closing then would race the start
        page.wait_for_function(
            "() => !document.querySelector('[aria-label=\"Outcome\"]')", timeout=5000
        )
        page.keyboard.down("KeyW")
        page.wait_for_function(
            "() => Number(document.querySelector('output[aria-label=\"Step\"]')"
            "?.dataset.value) >= 4"
        )
        page.close()
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:
            rows = api.get(f"/datasets/{dataset['id']}/trajectories").json()["data"]
            if len(rows) == 3:
                break
            time.sleep(0.1)
        assert len(rows) == 3, rows
        last = rows[2]
        assert last["meta"]["outcome"] == "truncated"
        assert last["meta"]["end_reason"] == "disconnect"
        assert last["length"] >= 4 and last["meta"]["episode"] == 2

    # The episode recorded by mistake (the disconnect) is deleted by its driver.
    again = page.context.new_page()
    stack.open_as(again, "researcher", f"/datasets?dataset={dataset['id']}")
    again.get_by_role("button", name="Delete trajectory 2").click()
    again.get_by_role("status").filter(has_text="Deleted trajectory 2").wait_for()
    expect(again.get_by_role("button", name="Delete trajectory 1")).to_be_visible()
    stats = again.locator("dt", has_text="Trajectories").locator(
        "xpath=following-sibling::dd[1]"
    )
    expect(stats).to_have_text("2")  # the statistics follow
    shot(again, "drive-dataset-deleted-episode")
    with stack.http("researcher") as api:
        rows = api.get(f"/datasets/{dataset['id']}/trajectories").json()["data"]
    assert [r["meta"]["outcome"] for r in rows] == ["collision", "success"]
    again.close()
