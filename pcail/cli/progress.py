"""The CLI's reporter: a progress bar with timesteps/s and the latest eval return."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from tqdm import tqdm

from pcail.reporting import NullReporter


class ProgressBarReporter(NullReporter):
    """Draws nothing until the run reports its first progress."""

    def __init__(self, description: str) -> None:
        self.description = description
        self.bar: tqdm | None = None
        self.postfix: dict[str, str] = {}

    def on_progress(self, done: int, total: int) -> None:
        if self.bar is None:
            self.bar = tqdm(
                total=total, desc=self.description, unit="step", dynamic_ncols=True
            )
        self.bar.total = total
        self.bar.n = done
        self.bar.refresh()

    def on_metrics(self, step: int, metrics: Mapping[str, Any]) -> None:
        if "perf/steps_per_s" in metrics:
            self.postfix["steps/s"] = f"{metrics['perf/steps_per_s']:.0f}"
        if "eval/return_mean" in metrics:
            self.postfix["eval"] = f"{metrics['eval/return_mean']:.1f}"
        if "schedule/alpha" in metrics:
            self.postfix["alpha"] = f"{metrics['schedule/alpha']:.2f}"
        if self.bar is not None:
            self.bar.set_postfix(self.postfix, refresh=False)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
