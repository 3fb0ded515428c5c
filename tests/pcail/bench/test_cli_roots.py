"""Where ``pcail bench`` keeps a suite: the cpu suite in its committed store."""

from __future__ import annotations

import argparse
import subprocess
from pathlib import Path

from pcail.bench.cli import SPEED_ROOT, _root, register

REPO = Path(__file__).resolve().parents[3]


def test_cpu_suite_defaults_to_its_committed_store() -> None:
    assert _root("cpu", None) == Path("benchmarks/results/bench/cpu")
    assert _root("smoke", None) == Path("runs/bench/smoke")
    assert _root("cpu", "elsewhere") == Path("elsewhere")


def test_the_store_keeps_results_and_drops_heavy_artifacts() -> None:
    ignore = (REPO / "benchmarks/results/bench/cpu/.gitignore").read_text().split()
    for pattern in ("checkpoints/", "rollouts/", "*.zip", "*.pt", "/datasets/"):
        assert pattern in ignore
    assert not any(p.endswith((".json", ".jsonl", ".log")) for p in ignore)


def test_speed_results_default_to_the_committed_folder() -> None:
    parser = argparse.ArgumentParser()
    register(parser.add_subparsers())
    assert parser.parse_args(["bench", "speed"]).out == str(SPEED_ROOT)
    assert parser.parse_args(["bench", "report"]).speed == str(
        SPEED_ROOT / "speed.json"
    )
    folder = REPO / SPEED_ROOT
    ignored = subprocess.run(
        [
            "git",
            "check-ignore",
            "--no-index",
            "speed.json",
            "imitation-venv/x",
            "speed.md",
        ],
        cwd=folder,
        capture_output=True,
        text=True,
    ).stdout.split()
    assert ignored == ["imitation-venv/x", "speed.md"]
