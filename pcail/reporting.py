"""How a training run talks to the outside: the reporter protocol.

:func:`pcail.training.run` calls ``on_metrics`` once per iteration (and per
evaluation) with metric keys from docs/algorithms.md, ``on_progress`` with
timesteps done, ``on_rollout`` with each recorded evaluation episode, and asks
``should_stop`` once per iteration; a True answer ends the run cleanly, with
everything reported so far kept. The CLI's reporter draws a progress bar,
the worker's writes to the database in batches.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Protocol, runtime_checkable


@runtime_checkable
class Reporter(Protocol):
    def on_metrics(self, step: int, metrics: Mapping[str, float]) -> None: ...

    def on_progress(self, done: int, total: int) -> None: ...

    def on_rollout(self, recording: Mapping[str, Any]) -> None: ...

    def should_stop(self) -> bool: ...


class NullReporter:
    """Reports nothing and never stops; a base for partial reporters."""

    def on_metrics(self, step: int, metrics: Mapping[str, float]) -> None:
        pass

    def on_progress(self, done: int, total: int) -> None:
        pass

    def on_rollout(self, recording: Mapping[str, Any]) -> None:
        pass

    def should_stop(self) -> bool:
        return False


class JsonlReporter(NullReporter):
    """Appends ``{"step": .., **metrics}`` lines to ``metrics.jsonl``."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)

    def on_metrics(self, step: int, metrics: Mapping[str, float]) -> None:
        with self.path.open("a") as fh:
            fh.write(json.dumps({"step": step, **metrics}) + "\n")

    def truncate_after(self, step: int) -> None:
        """Drop lines past ``step`` (a resumed run rewrites them)."""
        if not self.path.exists():
            return
        kept = [
            line
            for line in self.path.read_text().splitlines()
            if line and json.loads(line)["step"] <= step
        ]
        self.path.write_text("".join(line + "\n" for line in kept))


class RunDirReporter(JsonlReporter):
    """The default reporter: ``metrics.jsonl`` plus ``rollouts/iter_<k>.npz``."""

    def __init__(self, out_dir: str | Path) -> None:
        super().__init__(Path(out_dir) / "metrics.jsonl")
        self.rollout_dir = Path(out_dir) / "rollouts"

    def on_rollout(self, recording: Mapping[str, Any]) -> None:
        from pcail.recording_files import save_recording

        episode = int(recording.get("episode", 0))
        name = f"iter_{recording['iteration']:06d}"
        save_recording(
            self.rollout_dir / f"{name}{f'_ep{episode}' if episode else ''}.npz",
            recording,
        )


class LogReporter(NullReporter):
    """Writes one line per evaluation to a log (the run's ``run.log``).

    ``iteration 12, 24,576 / 100,000 timesteps (1,850 steps/s): eval return
    -812.4 ± 40.1, alpha 0.75``: the run's progress readable in its log.
    """

    def __init__(self, write: Any) -> None:
        self.write = write
        self._latest: dict[str, float] = {}
        self._total = 0

    def on_progress(self, done: int, total: int) -> None:
        self._total = int(total)

    def on_metrics(self, step: int, metrics: Mapping[str, float]) -> None:
        self._latest.update({k: float(v) for k, v in metrics.items()})
        if "eval/return_mean" not in metrics:
            return
        latest = self._latest
        parts = [f"iteration {step}"]
        if "time/timesteps" in latest:
            done = f"{latest['time/timesteps']:,.0f}"
            parts.append(f"{done} / {self._total:,} timesteps" if self._total else done)
        line = ", ".join(parts)
        if "perf/steps_per_s" in latest:
            line += f" ({latest['perf/steps_per_s']:,.0f} steps/s)"
        line += f": eval return {float(metrics['eval/return_mean']):.1f}"
        if "eval/return_std" in metrics:
            line += f" ± {float(metrics['eval/return_std']):.1f}"
        if "schedule/alpha" in latest:
            line += f", alpha {latest['schedule/alpha']:.3g}"
        self.write(line)


class MultiReporter(NullReporter):
    """Fans out to several reporters; stops when any of them asks to."""

    def __init__(self, reporters: Sequence[Reporter]) -> None:
        self.reporters = list(reporters)

    def on_metrics(self, step: int, metrics: Mapping[str, float]) -> None:
        for r in self.reporters:
            r.on_metrics(step, metrics)

    def on_progress(self, done: int, total: int) -> None:
        for r in self.reporters:
            r.on_progress(done, total)

    def on_rollout(self, recording: Mapping[str, Any]) -> None:
        for r in self.reporters:
            r.on_rollout(recording)

    def should_stop(self) -> bool:
        return any(r.should_stop() for r in self.reporters)


def read_metrics(path: str | Path) -> list[dict[str, Any]]:
    """The lines of a ``metrics.jsonl`` as dicts."""
    return [json.loads(line) for line in Path(path).read_text().splitlines() if line]
