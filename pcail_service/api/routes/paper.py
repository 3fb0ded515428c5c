"""The paper-core suite's cells: launch one, see its stored result."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter
from pydantic import BaseModel

from pcail_service import crud
from pcail_service.deps import Researcher, SessionDep
from pcail_service.paper_cells import paper_cells

router = APIRouter(prefix="/paper", tags=["runs"])


class StoredResult(BaseModel):
    """One finished seed of a cell in the committed paper-core store
    (``earlier_results``: made under earlier settings, not in the mean)."""

    seed: int
    score: float
    timesteps: int
    wall_s: float


class PaperCell(BaseModel):
    """A paper-core cell: its task, dataset, budget and settings, and results."""

    cell: str
    method: str
    env_id: str
    dataset_key: str
    dataset_title: str
    dataset_name: str
    dataset_id: int | None
    label_fraction: float | None
    total_timesteps: int
    iterations: int
    config: dict[str, Any]
    results: list[StoredResult]
    earlier_results: list[StoredResult]
    score_mean: float | None
    score_std: float | None


@router.get("/cells", response_model=list[PaperCell])
def list_cells(session: SessionDep, _: Researcher) -> list[dict[str, Any]]:
    """Every paper-core cell (seed 0's config; ``dataset_id`` null when its
    dataset is not registered here: run `pcail data fetch` and restart)."""
    return paper_cells(crud.dataset_ids(session))
