"""Sweeps: one request launches a grid of runs."""

from __future__ import annotations

import itertools
from typing import Any

from fastapi import APIRouter, HTTPException, status

from pcail.config import ConfigError
from pcail.config_files import complete_ppo
from pcail_service import blind, crud
from pcail_service import runs as run_service
from pcail_service.deps import (
    Id,
    Labeler,
    Limit,
    Offset,
    QueueDep,
    Researcher,
    SessionDep,
    SettingsDep,
)
from pcail_service.models import Sweep
from pcail_service.schemas.common import Page
from pcail_service.schemas.sweeps import SweepCreate, SweepPublic

router = APIRouter(prefix="/sweeps", tags=["sweeps"])


def _public(session: SessionDep, sweep: Sweep, hide_paths: bool = False) -> SweepPublic:
    """The sweep with its runs' statuses; ``hide_paths`` (labelers) drops server
    paths from its base config and grid."""
    rows = crud.sweep_run_statuses(session, sweep.id)
    counts: dict[str, int] = {}
    for _, state in rows:
        counts[state] = counts.get(state, 0) + 1
    return SweepPublic(
        id=sweep.id,
        name=sweep.name,
        base_config=blind.without_paths(sweep.base_config)
        if hide_paths
        else sweep.base_config,
        grid=blind.without_paths(sweep.grid) if hide_paths else sweep.grid,
        created_at=sweep.created_at,
        run_ids=[r[0] for r in rows],
        status_counts=counts,
    )


def _with_fields(base: dict[str, Any], swept: dict[str, Any]) -> dict[str, Any]:
    """``base`` with each dotted field of ``swept`` (``params.disc_lr``) set."""
    config = run_service.deep_merge(base, {})
    for name, value in swept.items():
        group, _, field = name.rpartition(".")
        target = config.setdefault(group, {}) if group else config
        if not isinstance(target, dict):
            raise ConfigError(group, "must be an object to sweep its fields")
        target[field] = value
    return config


@router.post("", response_model=SweepPublic, status_code=status.HTTP_202_ACCEPTED)
def create_sweep(
    body: SweepCreate,
    session: SessionDep,
    settings: SettingsDep,
    queue: QueueDep,
    user: Researcher,
) -> SweepPublic:
    """Validate every run of the grid, commit them all, then queue them.

    The grid is ``algos x envs x seeds`` times every combination of the
    values of ``fields``. One bad combination rejects the whole sweep;
    nothing is stored then.
    """
    grid = {"algos": body.algos, "envs": body.envs, "seeds": body.seeds}
    combos = list(itertools.product(*body.fields.values()))
    size = len(body.algos) * len(body.envs) * len(body.seeds) * len(combos)
    run_service.check_active_cap(session, user.id, settings, size)
    sweep = Sweep(
        name=body.name,
        base_config=body.base,
        grid={**grid, "datasets": body.datasets, "fields": body.fields},
        created_by_id=user.id,
    )
    session.add(sweep)
    session.flush()
    runs = []
    where = ""
    try:
        for algo, env_id, seed, values in itertools.product(
            body.algos, body.envs, body.seeds, combos
        ):
            swept = dict(zip(body.fields, values, strict=True))
            where = f"{algo} on {env_id}, seed {seed}" + "".join(
                f", {k}={v}" for k, v in swept.items()
            )
            config = _with_fields(body.base, swept)
            config.update(algo=algo, env_id=env_id, seed=seed)
            if env_id in body.datasets:
                config["dataset"] = body.datasets[env_id]
            label = "".join(f" {k}={v}" for k, v in swept.items())
            runs.append(
                run_service.new_run(
                    session,
                    complete_ppo(config),
                    user_id=user.id,
                    name=f"{body.name} {algo} {env_id} s{seed}{label}",
                    sweep_id=sweep.id,
                    roots=settings.allowed_dataset_roots,
                    allowed_envs=settings.allowed_envs,
                )
            )
    except ConfigError as exc:
        session.rollback()
        reason = str(exc).removeprefix(f"{exc.field}: ")
        raise ConfigError(exc.field, f"{reason} ({where})") from exc
    run_service.submit(session, queue, runs)
    return _public(session, sweep)


@router.get("", response_model=Page[SweepPublic])
def list_sweeps(
    session: SessionDep, user: Labeler, offset: Offset = 0, limit: Limit = 50
) -> Page[SweepPublic]:
    """Sweeps, newest first."""
    rows, count = crud.sweeps(session, offset, limit)
    hide = blind.is_blind(user)
    return Page(data=[_public(session, s, hide) for s in rows], count=count)


@router.get("/{sweep_id}", response_model=SweepPublic)
def get_sweep(sweep_id: Id, session: SessionDep, user: Labeler) -> SweepPublic:
    """One sweep with its runs' statuses."""
    sweep = session.get(Sweep, sweep_id)
    if sweep is None:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no sweep {sweep_id}")
    return _public(session, sweep, blind.is_blind(user))
