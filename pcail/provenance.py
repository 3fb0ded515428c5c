"""Which code made a run: the project's version, its git commit, key packages.

Every run folder gets ``versions.json`` (written when the run starts) and the
same mapping under ``versions`` in ``result.json``, so that two stored results
can be told apart by the code that made them; ``config.json`` stays the
config alone. Package versions come from the installed distributions'
metadata (nothing heavy is imported); the commit is read with ``git`` where
the package's own files are tracked by a git checkout, and is None in an
installed wheel (even one installed into a virtualenv inside a checkout).
"""

from __future__ import annotations

import functools
import importlib.metadata
import json
import platform
import subprocess
from pathlib import Path
from typing import Any

import pcail

VERSIONS_FILE = "versions.json"
PACKAGES = ("torch", "stable-baselines3", "gymnasium", "mujoco", "numpy")
"""Distributions whose versions a run records, beside the project's own."""


def _distribution_version(name: str) -> str | None:
    try:
        return importlib.metadata.version(name)
    except importlib.metadata.PackageNotFoundError:
        return None


def _git(*args: str) -> str | None:
    try:
        done = subprocess.run(
            ["git", *args],
            cwd=Path(pcail.__file__).resolve().parent,
            capture_output=True,
            text=True,
            timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


@functools.lru_cache(maxsize=1)
def versions() -> dict[str, Any]:
    """The versions of this process's code, computed once per process.

    Returns:
        ``pcail`` (the project's version), ``git_commit`` (the checkout's
        commit, or None where the package is not a tracked checkout),
        ``git_dirty`` (whether tracked files differ from that commit; None
        without git), ``python``, and one entry per name of :data:`PACKAGES`
        (None when not installed).
    """
    tracked = _git("ls-files", "--error-unmatch", "__init__.py") is not None
    commit = _git("rev-parse", "HEAD") if tracked else None
    dirty = None
    if commit is not None:
        dirty = _git("status", "--porcelain", "--untracked-files=no") not in ("", None)
    return {
        "pcail": pcail.__version__,
        "git_commit": commit,
        "git_dirty": dirty,
        "python": platform.python_version(),
        **{name: _distribution_version(name) for name in PACKAGES},
    }


def write_versions(out_dir: Path) -> dict[str, Any]:
    """Write :func:`versions` to ``out_dir/versions.json``; returns them."""
    found = versions()
    (out_dir / VERSIONS_FILE).write_text(json.dumps(found, indent=2) + "\n")
    return found


def read_versions(run_dir: Path) -> dict[str, Any] | None:
    """A run folder's recorded versions (``versions.json``, else ``result.json``'s
    ``versions``), or None for a run made before they were recorded."""
    path = run_dir / VERSIONS_FILE
    if path.is_file():
        return json.loads(path.read_text())
    result = run_dir / "result.json"
    if result.is_file():
        return json.loads(result.read_text()).get("versions")
    return None


def describe(found: dict[str, Any]) -> str:
    """One line: ``pcail 0.2.0 (git 1a2b3c4d, modified), torch 2.13.0, ...``."""
    commit = found.get("git_commit")
    where = ""
    if commit:
        where = f" (git {commit[:8]}{', modified' if found.get('git_dirty') else ''})"
    parts = [f"pcail {found.get('pcail')}{where}"]
    parts += [f"{name} {found.get(name)}" for name in PACKAGES if found.get(name)]
    return ", ".join(parts)
