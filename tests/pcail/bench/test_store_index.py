"""The suite index keeps every cell's outcome when two invocations share a
store (for example a suite and a variant suite run side by side)."""

from __future__ import annotations

import multiprocessing

from pcail.bench.store import SuiteStore


def _record_many(root: str, prefix: str) -> None:
    store = SuiteStore(root, "paper-core")
    for i in range(40):
        store.record(f"{prefix}/s{i}", "done", score=float(i))


def test_two_writers_on_one_index_lose_no_entry(tmp_path):
    ctx = multiprocessing.get_context("spawn")
    writers = [
        ctx.Process(target=_record_many, args=(str(tmp_path), p)) for p in ("a", "b")
    ]
    for w in writers:
        w.start()
    for w in writers:
        w.join(60)
        assert w.exitcode == 0
    runs = SuiteStore(tmp_path, "paper-core").index()
    assert len(runs) == 80
    assert runs["b/s39"] == {**runs["b/s39"], "status": "done", "score": 39.0}
