"""`pcail bench speed`: raw stepping and the whole-process verdict lines."""

from __future__ import annotations

from pcail.bench.speed import raw_env_rate, whole_process_lines


def test_raw_stepping_rate_is_positive_and_resets_episodes():
    # Hopper falls within a few dozen random steps: 2000 steps cross many resets
    assert raw_env_rate("Hopper-v5", 2000) > 100


def test_whole_process_lines_state_both_targets():
    whole = {
        "env_id": "Hopper-v5",
        "timesteps": 61440,
        "raw_env": 5000.0,
        "runs": {"gail": [2100.0, 1900.0], "pcail": [1800.0, 1700.0]},
        "gail": 2000.0,
        "pcail": 1750.0,
        "gail_vs_raw": 0.4,
        "pcail_vs_gail": 0.875,
    }
    text = "\n".join(whole_process_lines(whole))
    assert "gail 2000 timesteps/s (2100, 1900)" in text
    assert "0.40 of raw stepping (target 0.40: met)" in text
    assert "0.88 of gail's rate (target 0.85: met)" in text
    slow = {**whole, "gail_vs_raw": 0.14, "pcail_vs_gail": 0.8}
    text = "\n".join(whole_process_lines(slow))
    assert text.count("NOT met") == 2
