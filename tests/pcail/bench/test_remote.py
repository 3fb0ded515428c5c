"""--remote: submit once, wait, store results locally; clear error without a client."""

from __future__ import annotations

import dataclasses
import sys

import pytest

from pcail.bench import remote
from pcail.bench.records import load_records
from pcail.bench.store import SuiteStore
from pcail.bench.suites import SMOKE, Suite
from pcail.config import ConfigError

ONE_TASK = dataclasses.replace(SMOKE, name="remote-test", tasks=SMOKE.tasks[1:])


@dataclasses.dataclass
class FakeRun:
    id: int
    status: str = "succeeded"
    score: float = 12.5
    iterations: int = 2
    timesteps: int = 256
    error: str | None = None


class FakeClient:
    def __init__(self) -> None:
        self.submitted: list[dict] = []

    def submit(self, config, *, name=""):
        self.submitted.append(config)
        return FakeRun(len(self.submitted))

    def wait(self, run_id, *, poll_s=2.0):
        return FakeRun(run_id, status="failed" if run_id == 1 else "succeeded")

    def versions(self, run_id):
        return {"pcail": "0.2.0", "git_commit": "abc", "torch": "2.13.0"}

    def metrics(self, run_id, keys):
        return {
            "time/timesteps": [(0, 128.0), (1, 256.0)],
            "eval/return_mean": [(0, 10.0), (1, 15.0)],
            "time/wall_s": [(0, 1.0), (1, 2.0)],
        }


def test_submits_waits_and_stores(tmp_path, peer_demos):
    suite: Suite = ONE_TASK
    client = FakeClient()
    outcome = remote.submit_suite(suite, tmp_path, "http://x", None, client=client)
    n = len(suite.runs())
    assert (outcome.ran, outcome.failed) == (n, 1)
    assert len(client.submitted) == n
    assert {c["tags"][1] for c in client.submitted} == {"suite:remote-test"}
    records = load_records(suite, tmp_path)
    assert len(records) == n - 1
    assert records[0].curve == ((128.0, 10.0), (256.0, 15.0))
    store = SuiteStore(tmp_path, suite.name)
    done = [k for k, e in store.index().items() if e["status"] == "done"]
    assert store.result(done[0])["versions"] == client.versions(0)
    index = store.index()
    assert sorted(e["status"] for e in index.values()).count("failed") == 1
    again = remote.submit_suite(suite, tmp_path, "http://x", None, client=client)
    assert (again.done_before, again.ran) == (n - 1, 1)
    assert len(client.submitted) == n + 1  # only the failed run goes again


def test_without_the_service_client_the_error_says_so(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "pcail.remote.client", None)
    with pytest.raises(ConfigError, match="not installed"):
        remote.submit_suite(ONE_TASK, tmp_path, "http://x", None)
