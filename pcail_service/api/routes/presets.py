"""Launch presets per task, with expected durations (``pcail_service.presets``)."""

from __future__ import annotations

from fastapi import APIRouter
from pydantic import BaseModel
from sqlalchemy.orm import Session

from pcail.config import ENV_IDS, AlgoParams
from pcail_service import crud, presets
from pcail_service.deps import Labeler, SessionDep

router = APIRouter(prefix="/presets", tags=["envs"])


class TaskPresets(BaseModel):
    """A task's presets, its speed and PCAIL's schedule window."""

    env_id: str
    steps_per_s: float
    speed_source: str
    steps_per_iteration: int
    schedule_window: int
    presets: list[presets.Preset]


FINISHED_RUNS = 50
"""The newest finished runs of a task that its speed is measured on."""


def _finished(session: Session) -> dict[str, list[tuple[int, float]]]:
    """(timesteps, wall seconds) of the newest succeeded PCAIL runs of every task
    of at least ``presets.MIN_MEASURED_STEPS`` timesteps."""
    rows = crud.finished_run_timings(
        session,
        presets.MEASURED_METHOD,
        presets.MIN_MEASURED_STEPS,
        limit=20 * FINISHED_RUNS,
    )
    out: dict[str, list[tuple[int, float]]] = {}
    for env_id, steps, started, finished in rows:
        runs = out.setdefault(env_id, [])
        if len(runs) < FINISHED_RUNS:
            runs.append((int(steps), (finished - started).total_seconds()))
    return out


@router.get("", response_model=list[TaskPresets])
def list_presets(session: SessionDep, _: Labeler) -> list[TaskPresets]:
    """Every task's launch presets (quick, standard, paper), ordered, at its PPO
    defaults.

    Expected times come from the task's own measured speed (``steps_per_s``;
    ``speed_source`` says from what: this service's finished runs of the task,
    paper-core's stored runs or the speed benchmark); "Paper budget" is the
    task's paper-core budget.
    """
    finished = _finished(session)
    out = []
    for env_id in ENV_IDS:
        speed = presets.speed_of(env_id, finished.get(env_id, ()))
        out.append(
            TaskPresets(
                env_id=env_id,
                steps_per_s=round(speed.steps_per_s, 1),
                speed_source=speed.source,
                steps_per_iteration=presets.steps_per_iteration(env_id),
                schedule_window=AlgoParams().window,
                presets=presets.presets_for(env_id, speed),
            )
        )
    return out
