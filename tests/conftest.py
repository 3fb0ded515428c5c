"""Shared test fixtures: where the public peer datasets live, tiny budgets."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from pcail.data.fetch import FETCH_COMMAND, missing_files, peer_demos_root

ROOT = Path(__file__).resolve().parents[1]
PEER_DEMOS = peer_demos_root()

os.environ.setdefault("MUJOCO_GL", "egl")


def peer_demos_skip_reason() -> str | None:
    """Why tests of the public files cannot run here, or None when they can."""
    missing = missing_files(PEER_DEMOS)
    if not missing:
        return None
    return (
        f"public datasets not found in {PEER_DEMOS} ({len(missing)} files missing, "
        f"e.g. {missing[0]}): run `{FETCH_COMMAND}` to download them, or set "
        "PCAIL_PEER_DEMOS to a copy"
    )


@pytest.fixture(scope="session")
def peer_demos() -> Path:
    """The public peer-demos folder; skips the test when its files are absent."""
    reason = peer_demos_skip_reason()
    if reason:
        pytest.skip(reason)
    return PEER_DEMOS
