"""WGAIL's ``<Env>-v2_stage{1,2}.npy`` files (yunke-wang/WGAIL, mujoco/demonstrations/).

Rows ``[obs | act]`` in order: two demonstrators, the first half of the rows
from one and the second half from the other. The files carry no episode
boundaries; they are recovered here. An episode starts at each demonstrator's
first row, after each full time limit (1000 steps), and at each row that lies
within the reset noise of the demonstrator's first observation (Hopper and
Walker2d reset to a nominal pose plus at most 0.005 noise per entry, while no
visited state comes within 0.7 of it). An episode that ends at such a reset
before the time limit ended by termination. The last episode of each
demonstrator is cut by the file, not terminated. A ``*_conf.npy`` beside the
file gives per-row confidence where present.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from pcail.data.dataset import Dataset, DatasetError, next_obs_from_order
from pcail.data.env_ids import max_episode_steps, modern_env_id
from pcail.data.importers._common import (
    load_npy,
    provenance,
    read_confidence,
    resolve_env_id,
    split_rows,
)

SOURCE = "wgail"
N_DEMONSTRATORS = 2
NAME_PATTERN = re.compile(r"_stage\d+$")
RESET_TOLERANCE: dict[str, float] = {"Hopper-v5": 0.05, "Walker2d-v5": 0.05}
"""Largest entry-wise distance from a demonstrator's first observation at which
a row counts as a reset. Tasks not listed never terminate (HalfCheetah,
Swimmer) and are split at the time limit only."""


def _block_episodes(
    obs: np.ndarray, begin: int, end: int, horizon: int, tolerance: float | None
) -> tuple[list[int], list[int]]:
    """Episode starts in ``obs[begin:end]`` and the rows that terminated one."""
    starts, terminal_rows = [begin], []
    if tolerance is not None:
        near = np.abs(obs[begin:end] - obs[begin]).max(axis=1) <= tolerance
        resets = set((np.flatnonzero(near) + begin).tolist())
    else:
        resets = set()
    for t in range(begin + 1, end):
        if t in resets:
            if t - starts[-1] < horizon:
                terminal_rows.append(t - 1)
            starts.append(t)
        elif t - starts[-1] == horizon:
            starts.append(t)
    return starts, terminal_rows


def load(path: Path, env_id: str | None = None) -> Dataset:
    """Import a WGAIL stage file (and its confidence file, where present).

    Args:
        path: A ``*_stage1.npy`` or ``*_stage2.npy`` file.
        env_id: The task; defaults to the file name's id at v5.

    Returns:
        In-order trajectories, each tagged with its demonstrator (0 or 1).
    """
    env_id, original = resolve_env_id(path, env_id)
    raw = load_npy(path)
    obs, acts = split_rows(raw, env_id, path)
    if len(obs) == 0 or len(obs) % N_DEMONSTRATORS:
        raise DatasetError(
            f"{path}: {len(obs)} rows, expected two equal demonstrator halves"
        )
    block = len(obs) // N_DEMONSTRATORS
    horizon = max_episode_steps(env_id)
    starts: list[int] = []
    terminal_rows: list[int] = []
    meta: list[dict[str, int]] = []
    for demonstrator in range(N_DEMONSTRATORS):
        begin = demonstrator * block
        block_starts, block_terminals = _block_episodes(
            obs,
            begin,
            begin + block,
            horizon,
            RESET_TOLERANCE.get(modern_env_id(env_id)),
        )
        starts += block_starts
        terminal_rows += block_terminals
        meta += [
            {"demonstrator": demonstrator, "episode": k}
            for k in range(len(block_starts))
        ]
    episode_starts = np.asarray(starts, dtype=np.int64)
    terminals = np.zeros(len(obs), dtype=bool)
    terminals[terminal_rows] = True
    return Dataset(
        obs=obs,
        acts=acts,
        episode_starts=episode_starts,
        env_id=env_id,
        next_obs=next_obs_from_order(obs, episode_starts),
        terminals=terminals,
        confidence=read_confidence(path, len(obs)),
        traj_meta=tuple(meta),
        provenance=provenance(
            path, SOURCE, env_id, original, rows_per_demonstrator=block
        ),
    )
