"""The run log's line per evaluation."""

from pcail.reporting import LogReporter


def test_log_reporter_writes_one_line_per_evaluation():
    lines: list[str] = []
    log = LogReporter(lines.append)
    log.on_metrics(
        0, {"time/timesteps": 2048.0, "perf/steps_per_s": 1850.2, "schedule/alpha": 1}
    )
    log.on_progress(2048, 8192)
    assert lines == []  # no evaluation yet
    log.on_metrics(
        1,
        {
            "time/timesteps": 4096.0,
            "eval/return_mean": -1234.56,
            "eval/return_std": 40.04,
            "schedule/alpha": 0.75,
        },
    )
    assert lines == [
        "iteration 1, 4,096 / 8,192 timesteps (1,850 steps/s): "
        "eval return -1234.6 ± 40.0, alpha 0.75"
    ]
