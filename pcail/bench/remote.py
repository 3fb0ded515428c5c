"""``pcail bench run --remote URL``: a suite's missing runs on the run service.

Each missing cell (:func:`pcail.bench.runner.plan`) is submitted once with
its config (the service id is kept in the suite index, so a second
invocation waits for the same runs instead of submitting them again); then
every run is waited for, and a succeeded one is written into its local run
folder as ``config.json``, ``metrics.jsonl`` (the service's ``time/*`` and
``eval/*`` series) and ``result.json`` (with the versions of the code the
worker ran), so that ``pcail bench report`` reads
remote and local results alike. The dataset paths in the configs must be
readable by the service's workers (a shared folder, or ``PCAIL_PEER_DEMOS``
pointing at the same place there). The service client is
:mod:`pcail.remote`; without it this fails with a clear error.
"""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path
from typing import Any

from pcail.bench.runner import Job, Outcome, plan
from pcail.bench.store import SuiteStore, compact_run, comparable
from pcail.bench.suites import Suite
from pcail.config import METHOD_VERSIONS, ConfigError, TrainConfig


def _client(url: str, token: str | None) -> Any:
    try:
        from pcail.remote.client import Client
    except ImportError as exc:
        raise ConfigError(
            "remote",
            "the run service client (pcail.remote) is not installed; "
            "run the suite here without --remote",
        ) from exc
    return Client(url, token)


def _write_local(
    store: SuiteStore,
    job: Job,
    run: Any,
    series: dict,
    versions: dict[str, Any] | None,
) -> None:
    """A finished remote run as a local run folder (with the code's versions)."""
    folder = store.run_dir(job.run_id)
    folder.mkdir(parents=True, exist_ok=True)
    config = TrainConfig.from_dict(job.config)
    (folder / "config.json").write_text(config.to_json())
    steps: dict[int, dict[str, float]] = defaultdict(dict)
    for key, points in series.items():
        for step, value in points:
            steps[int(step)][key] = value
    (folder / "metrics.jsonl").write_text(
        "".join(json.dumps({"step": s, **m}) + "\n" for s, m in sorted(steps.items()))
    )
    wall = series.get("time/wall_s", [(0, 0.0)])[-1][1]
    result = {
        "score": run.score,
        "iterations": run.iterations,
        "timesteps": run.timesteps,
        "stopped": False,
        "wall_s": wall,
        "algo": config.algo,
        "env_id": config.env_id,
        "seed": config.seed,
        "remote_id": run.id,
        # the service runs a release of this code: ``versions`` names its commit
        "method_version": METHOD_VERSIONS.get(config.algo, 1),
        "versions": versions,
    }
    (folder / "result.json").write_text(json.dumps(result, indent=2))
    compact_run(folder)


def submit_suite(
    suite: Suite,
    root: str | Path,
    url: str,
    token: str | None,
    *,
    client: Any = None,
    poll_s: float = 10.0,
) -> Outcome:
    """Submit the missing cells, wait for them, store the results locally."""
    from tqdm import tqdm

    client = client if client is not None else _client(url, token)
    from pcail.remote.client import RemoteError

    store = SuiteStore(root, suite.name)
    todo = plan(suite, store)
    index = store.index()
    waiting: list[tuple[int, Job]] = []
    failed = 0
    try:
        for job in todo.jobs:
            entry = index.get(job.run_id, {})
            remote_id = entry.get("remote_id")
            same = entry.get("config") == comparable(job.config)
            if entry.get("status") != "submitted" or not same or remote_id is None:
                run = client.submit(job.config, name=f"bench/{suite.name}/{job.run_id}")
                remote_id = run.id
                store.record(
                    job.run_id,
                    "submitted",
                    remote_id=remote_id,
                    config=comparable(job.config),
                )
            waiting.append((int(remote_id), job))
        for remote_id, job in tqdm(waiting, desc=f"bench {suite.name} (remote)"):
            run = client.wait(remote_id, poll_s=poll_s)
            if run.status == "succeeded":
                series = client.metrics(remote_id, ["time/*", "eval/*"])
                versions = client.versions(remote_id)
                _write_local(store, job, run, series, versions)
                store.record(job.run_id, "done", remote_id=remote_id)
            else:
                failed += 1
                store.record(
                    job.run_id,
                    "failed",
                    remote_id=remote_id,
                    error=f"remote {run.status}: {run.error or ''}",
                )
    except RemoteError as exc:
        raise ConfigError("remote", str(exc)) from exc
    return Outcome(
        todo.total, len(todo.done), len(waiting), failed, len(todo.unavailable)
    )
