"""Shared test fixtures: where the public peer datasets live, tiny budgets."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PEER_DEMOS = Path(
    os.environ.get("PCAIL_PEER_DEMOS", ROOT.parent / "shared/data/peer-demos")
)

os.environ.setdefault("MUJOCO_GL", "egl")


@pytest.fixture(scope="session")
def peer_demos() -> Path:
    if not PEER_DEMOS.is_dir():
        pytest.fail(f"public datasets not found at {PEER_DEMOS}; set PCAIL_PEER_DEMOS")
    return PEER_DEMOS
