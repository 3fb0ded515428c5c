"""Task metrics on hand-made episode infos."""

from __future__ import annotations

import math

import pytest

from pcail.envs.usv import usv_metrics


def episode(success: bool, collision: bool, path: float, straight: float) -> dict:
    return {
        "success": success,
        "collision": collision,
        "path_length": path,
        "straight_line_distance": straight,
    }


def test_metrics_of_mixed_episodes() -> None:
    infos = [
        episode(True, False, 150.0, 100.0),
        episode(True, False, 96.0, 80.0),
        episode(False, True, 40.0, 120.0),
        episode(False, False, 300.0, 90.0),
        episode(False, True, 10.0, 100.0),
    ]
    metrics = usv_metrics(infos)
    assert metrics["success_rate"] == pytest.approx(2 / 5)
    assert metrics["path_efficiency"] == pytest.approx((1.5 + 1.2) / 2)
    assert metrics["safety_rate"] == pytest.approx(3 / 5)
    assert metrics["collision_rate"] == pytest.approx(2 / 5)
    assert metrics["timeout_rate"] == pytest.approx(1 / 5)  # neither: the limit
    assert set(metrics) == {
        "success_rate",
        "path_efficiency",
        "safety_rate",
        "collision_rate",
        "timeout_rate",
    }


def test_path_efficiency_is_nan_without_success() -> None:
    metrics = usv_metrics([episode(False, True, 50.0, 100.0)] * 3)
    assert metrics["success_rate"] == 0.0 and metrics["safety_rate"] == 0.0
    assert math.isnan(metrics["path_efficiency"])


def test_no_episodes_is_an_error() -> None:
    with pytest.raises(ValueError, match="at least one"):
        usv_metrics([])
