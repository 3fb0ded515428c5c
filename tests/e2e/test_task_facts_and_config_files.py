"""The launch form and the run page say what a task is, and the run page saves
the run's config as a file ``pcail train --config`` reads (issue 42).
Screenshot: ``test-artifacts/task-facts-run.png``."""

from __future__ import annotations

from pathlib import Path

from playwright.sync_api import expect

from pcail.config import TrainConfig
from pcail.config_files import read_config_file
from tests.e2e.stack import shot


def test_task_facts_and_the_config_as_yaml(stack, browser_page, tmp_path) -> None:
    from sqlalchemy import select

    from pcail_service.models import Dataset, Run

    config = TrainConfig(
        algo="gail",
        env_id="Pendulum-v1",
        dataset="bundled/pendulum_mixture",
        total_timesteps=4096,
    )
    run_id = stack.add_finished_run("gail", "Pendulum-v1", 0, [-900.0, -700.0])
    with stack.factory() as session:
        run = session.get(Run, run_id)
        run.config = {**config.to_dict(), "dataset": "/srv/somewhere.npz"}
        run.dataset_id = session.scalar(
            select(Dataset.id).where(Dataset.name == "bundled/pendulum_mixture")
        )
        session.commit()

    page = browser_page
    stack.open_as(page, "researcher", f"/runs/{run_id}")
    expect(page.get_by_label("About Pendulum-v1")).to_have_text(
        "observation size 3, action size 1 · episodes of at most 200 steps · "
        "never terminates, only the limit ends an episode · tuned PPO defaults",
        timeout=30_000,  # the API's first GET /envs builds every task once
    )
    with page.expect_download() as got:
        page.get_by_role("button", name="Download as YAML").click()
    assert got.value.suggested_filename == f"run-{run_id}-config.yaml"
    saved = tmp_path / got.value.suggested_filename
    got.value.save_as(saved)
    assert TrainConfig.from_dict(read_config_file(saved)) == config
    assert "/srv/" not in Path(saved).read_text()
    shot(page, "task-facts-run")

    page.goto("/launch")
    page.get_by_label("Environment", exact=True).select_option("Hopper-v5")
    expect(page.get_by_label("About Hopper-v5")).to_contain_text(
        "observation size 11, action size 3 · episodes of at most 1000 steps · "
        "can terminate early"
    )
