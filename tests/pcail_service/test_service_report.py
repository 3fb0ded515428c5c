"""The service benchmark's report: ingestion as one pass (old measurements)
or as the median of several passes with their range."""

from __future__ import annotations

from pcail_service.loadtest.report import _ingest_table


def test_one_pass_measurements_keep_their_table() -> None:
    rows = _ingest_table([{"batch": 520, "points": 52_000, "points_per_s": 45_123.4}])
    assert rows[0] == "| points per transaction | points | points/s |"
    assert rows[2] == "| 520 | 52,000 | 45,123 |"


def test_several_passes_give_the_median_and_the_range() -> None:
    row = {
        "batch": 520,
        "points": 52_000,
        "points_per_s": 50_000.0,
        "passes": [39_000.0, 61_000.0, 50_000.0],
    }
    rows = _ingest_table([row])
    assert "median" in rows[0]
    assert rows[2] == "| 520 | 52,000 | 3 | 50,000 | 39,000 - 61,000 |"
