"""A run's downloads (final policy, latest checkpoint, config, metrics as CSV,
the versions of the code that made it) and its note.

Downloads are reads: whoever may read the run may download its files (the
same ``Labeler`` rule as ``GET /runs/{id}``). The note is a change: only the
run's owner or an admin may write it.
"""

from __future__ import annotations

import csv
import io
import json
import zipfile
from typing import Annotated, Any, Literal

from fastapi import APIRouter, HTTPException, Path, status
from fastapi.responses import Response
from sqlalchemy.orm import Session

from pcail_service import crud
from pcail_service.artifacts import ArtifactStore
from pcail_service.deps import (
    ArtifactsDep,
    Labeler,
    Researcher,
    SessionDep,
    run_or_404,
)
from pcail_service.models import TERMINAL, Dataset, Role, Run, RunStatus
from pcail_service.schemas.runs import RunNotes, RunPublic

router = APIRouter(prefix="/runs", tags=["runs"])

POLICY_FILES = (
    "policy.zip",
    "vecnormalize.pkl",
    "discriminator.pt",
    "policy.pt",
    "obs_norm.npz",
    "config.json",
)
"""The final policy and what is needed to run it (normalisation, the config)."""
CHECKPOINT_FILES = (
    "ppo.zip",
    "vecnormalize.pkl",
    "state.pt",
    "method.pt",
    "policy.pt",
    "state.json",
    "meta.json",
)
"""Files of ``checkpoints/latest`` looked for (whichever the method wrote)."""

FileName = Literal[
    "policy",
    "checkpoint",
    "config",
    "config.yaml",
    "config.toml",
    "metrics.csv",
    "versions",
]
CONFIG_MEDIA = {"yaml": "application/yaml", "toml": "application/toml"}


def _attachment(body: bytes, media: str, filename: str) -> Response:
    return Response(
        body,
        media_type=media,
        headers={"Content-Disposition": f'attachment; filename="{filename}"'},
    )


def _zip_of(
    store: ArtifactStore, prefix: str, names: tuple[str, ...], folder: str
) -> bytes | None:
    out = io.BytesIO()
    found = 0
    local = store.local_dir(f"{prefix}/{folder}".rstrip("/"))
    if local is not None and local.is_dir() and folder:
        names = tuple(sorted(p.name for p in local.iterdir() if p.is_file()))
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zf:
        for name in names:
            try:
                data = store.get_bytes(f"{prefix}/{folder}{name}")
            except FileNotFoundError:
                continue
            zf.writestr(name, data)
            found += 1
    return out.getvalue() if found else None


def metrics_csv(session: SessionDep, run_id: int) -> str:
    """Every metric point of the run, one row per step, one column per key."""
    rows = crud.run_metric_points(session, run_id)
    table: dict[int, dict[str, float]] = {}
    keys: set[str] = set()
    for step, key, value in rows:
        table.setdefault(step, {})[key] = value
        keys.add(key)
    columns = sorted(keys)
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(["step", *columns])
    for step in sorted(table):
        values = table[step]
        writer.writerow(
            [step, *(repr(values[k]) if k in values else "" for k in columns)]
        )
    return text.getvalue()


def portable_config(session: Session, run: Run) -> dict[str, Any]:
    """The run's config with its dataset named so that it reruns elsewhere: a
    bundled or suite dataset by its registry name (``suite/hopper-2iwil``),
    any other by its content hash (``sha256:<hex>``); never a server path."""
    config = dict(run.config)
    row = session.get(Dataset, run.dataset_id) if run.dataset_id else None
    if row is not None:
        portable = row.source in ("bundled", "suite")
        config["dataset"] = row.name if portable else f"sha256:{row.content_hash}"
    return config


def config_file(session: Session, run: Run, fmt: str) -> str:
    """The portable config as a YAML or TOML file for ``pcail train --config``,
    headed by comments saying which run it is and what its dataset names."""
    from pcail.config_files import dump_config

    config = portable_config(session, run)
    dataset = str(config.get("dataset", ""))
    if dataset.startswith("bundled/"):
        where = f"{dataset} is the dataset shipped with pcail: it trains as is"
    else:
        where = (
            f"{dataset} is dataset {run.dataset_id} of the service, named by "
            "its content: give the path of your copy here (or --dataset PATH)"
        )
    header = [
        f"# Run {run.id} ({run.algo} on {run.env_id}), every field resolved.",
        f"# Train it again: pcail train --config run-{run.id}-config.{fmt}",
        f"# dataset: {where}.",
    ]
    return "\n".join(header) + "\n" + dump_config(config, fmt)


@router.get(
    "/{run_id}/files/{name}",
    responses={
        200: {"content": {"application/octet-stream": {}}, "description": "The file."}
    },
)
def download(
    run_id: int,
    name: Annotated[FileName, Path(description="Which file.")],
    store: ArtifactsDep,
    session: SessionDep,
    _: Labeler,
) -> Response:
    """A file of the run, as an attachment.

    ``policy``: the final policy as a zip (``policy.zip`` or ``policy.pt`` with
    its normalisation and config); ``checkpoint``: the latest checkpoint as a
    zip (what ``resume`` reads); ``config``: the run's config as JSON, and
    ``config.yaml`` / ``config.toml`` as a file ``pcail train --config`` reads
    (the dataset named as in the JSON: a bundled one by its name, any other by
    its content hash);
    ``metrics.csv``: every metric point, a row per step and a column per key;
    ``versions``: the run's ``versions.json`` (the project's version and git
    commit, the torch, stable-baselines3, gymnasium and mujoco versions).
    """
    run = run_or_404(session, run_id)
    if name == "config":
        body = json.dumps(portable_config(session, run), indent=2).encode()
        return _attachment(body, "application/json", f"run-{run.id}-config.json")
    if name in ("config.yaml", "config.toml"):
        fmt = name.removeprefix("config.")
        body = config_file(session, run, fmt).encode()
        return _attachment(body, CONFIG_MEDIA[fmt], f"run-{run.id}-{name}")
    if name == "metrics.csv":
        body = metrics_csv(session, run.id).encode()
        return _attachment(body, "text/csv", f"run-{run.id}-metrics.csv")
    prefix = run.out_prefix or f"runs/{run.id}"
    if name == "versions":
        try:
            body = store.get_bytes(f"{prefix}/versions.json")
        except FileNotFoundError:
            raise HTTPException(
                status.HTTP_404_NOT_FOUND,
                f"Run {run.id} has no recorded versions yet: the worker stores "
                "them with the run's outputs when it ends.",
            ) from None
        return _attachment(body, "application/json", f"run-{run.id}-versions.json")
    if name == "policy":
        body_or_none = _zip_of(store, prefix, POLICY_FILES, "")
        missing = (
            f"Run {run.id} ended {run.status} before writing a final policy, so it "
            "has none."
            if run.status in TERMINAL and run.status != RunStatus.succeeded
            else f"Run {run.id} has no final policy yet: it is written when the "
            "run finishes."
        )
        if body_or_none is not None and not any(
            zipfile.ZipFile(io.BytesIO(body_or_none)).namelist().count(p)
            for p in ("policy.zip", "policy.pt")
        ):
            body_or_none = None
    else:
        body_or_none = _zip_of(store, prefix, CHECKPOINT_FILES, "checkpoints/latest/")
        missing = (
            f"Run {run.id} has no checkpoint yet: one is written every "
            "checkpoint_every iterations and at the end."
        )
    if body_or_none is None:
        raise HTTPException(status.HTTP_404_NOT_FOUND, missing)
    return _attachment(body_or_none, "application/zip", f"run-{run.id}-{name}.zip")


@router.put("/{run_id}/notes", response_model=RunPublic)
def set_notes(
    run_id: int, body: RunNotes, session: SessionDep, user: Researcher
) -> Run:
    """Replace the run's note (its owner or an admin)."""
    run = run_or_404(session, run_id)
    if user.role != Role.admin and run.created_by_id != user.id:
        raise HTTPException(
            status.HTTP_403_FORBIDDEN,
            f"Only the researcher who launched run {run.id} or an admin may "
            "change its note.",
        )
    run.notes = body.notes
    session.commit()
    return run
