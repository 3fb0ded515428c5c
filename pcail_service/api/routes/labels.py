"""Label sets and segments: create, edit and delete with history, versions, coverage.

Several labelers share a label set: live segments never overlap, whoever made
them, and every row names its author. A labeler may edit or delete only the
segments they made; researchers and admins may change any.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import (
    APIRouter,
    Form,
    HTTPException,
    Query,
    UploadFile,
    status,
)
from fastapi.responses import Response
from pydantic import ValidationError

from pcail.data.label_formats import Format, read_label_set, write_label_set
from pcail.data.label_sets import LabelError
from pcail.data.label_sets import LabelSet as LabelFile
from pcail_service import crud, suggest
from pcail_service import label_store as service
from pcail_service.api.routes.campaigns import check_spans
from pcail_service.api.routes.datasets import read_dataset_file
from pcail_service.deps import (
    ArtifactsDep,
    Id,
    Labeler,
    QueryId,
    Researcher,
    SessionDep,
    SettingsDep,
)
from pcail_service.label_files import MEDIA, read_upload
from pcail_service.models import Dataset, LabelSegment, LabelSet, Role, User
from pcail_service.schemas.labels import (
    Coverage,
    LabelSetCreate,
    LabelSetPublic,
    SegmentCreate,
    SegmentPublic,
    SegmentUpdate,
    Suggestion,
    TrajectoryUncertainty,
)

router = APIRouter(prefix="/labels", tags=["labels"])


def _set(session: SessionDep, label_set_id: Id, *, editable: bool = False) -> LabelSet:
    row = session.get(LabelSet, label_set_id)
    if row is None:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no label set {label_set_id}")
    if editable and row.frozen:
        raise HTTPException(
            status.HTTP_409_CONFLICT,
            f"label set {label_set_id} is frozen (a run used it); make a new version",
        )
    return row


def _check_span(
    session: SessionDep,
    label_set: LabelSet,
    seg: SegmentCreate,
    ignore: int | None = None,
) -> None:
    traj = crud.trajectory(session, label_set.dataset_id, seg.trajectory)
    if traj is None:
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT,
            f"trajectory: dataset {label_set.dataset_id} has no trajectory "
            f"{seg.trajectory}",
        )
    if seg.t1 > traj.length:
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT,
            f"t1: trajectory {seg.trajectory} has {traj.length} steps, got t1={seg.t1}",
        )
    other = service.overlapping(session, label_set.id, seg, ignore)
    if other is not None:
        raise HTTPException(
            status.HTTP_409_CONFLICT,
            f"overlaps segment {other.id} [{other.t0}, {other.t1}) of trajectory "
            f"{seg.trajectory}; edit that one instead",
        )


@router.post(
    "/sets", response_model=LabelSetPublic, status_code=status.HTTP_201_CREATED
)
def create_set(body: LabelSetCreate, session: SessionDep, user: Labeler) -> LabelSet:
    """A new, empty label set (version 1) of a dataset."""
    if session.get(Dataset, body.dataset_id) is None:
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT,
            f"dataset_id: no dataset {body.dataset_id}",
        )
    if crud.label_set_named(session, body.dataset_id, body.name) is not None:
        raise HTTPException(
            status.HTTP_409_CONFLICT,
            f"label set {body.name!r} exists; add a version to it instead",
        )
    row = LabelSet(**body.model_dump(), created_by_id=user.id)
    session.add(row)
    session.commit()
    return row


@router.post(
    "/sets/import", response_model=LabelSetPublic, status_code=status.HTTP_201_CREATED
)
async def import_set(
    session: SessionDep,
    user: Researcher,
    file: UploadFile,
    dataset_id: Annotated[int, Form(ge=1, le=2**31 - 1)],
    name: Annotated[str, Form(min_length=1, max_length=200)],
    format: Annotated[Format, Form()] = "json",
) -> LabelSet:
    """A new label set (version 1) from a file in the project's JSON, CSV or
    Label Studio's JSON export (``pcail.data.label_formats``)."""
    text = await read_upload(file)
    dataset = session.get(Dataset, dataset_id)
    if dataset is None:
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT,
            f"dataset_id: no dataset {dataset_id}",
        )
    where = file.filename or "file"
    try:
        labels = read_label_set(text, format)
    except LabelError as exc:
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT, f"{where}: {exc}"
        ) from exc
    if labels.dataset_hash not in (None, dataset.content_hash):
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT,
            f"{where}: dataset_hash: the file labels dataset "
            f"{labels.dataset_hash[:12]}, not {dataset.name!r} "
            f"({dataset.content_hash[:12]})",
        )
    check_spans(session, dataset_id, [(s.traj, s.t0, s.t1) for s in labels.segments])
    row = create_set(LabelSetCreate(dataset_id=dataset_id, name=name), session, user)
    row.provenance = {
        "imported": format,
        "file": where[:200],
        "labelers": sorted({s.labeler for s in labels.segments}),
    }
    for seg in labels.segments:
        session.add(
            LabelSegment(
                label_set_id=row.id,
                trajectory=seg.traj,
                t0=seg.t0,
                t1=seg.t1,
                label=seg.value,
                created_by_id=user.id,
            )
        )
    session.commit()
    return row


@router.get("/sets/{label_set_id}/export")
def export_set(
    label_set_id: Id,
    session: SessionDep,
    _: Labeler,
    format: Annotated[Format, Query(description="json, csv or labelstudio")] = "json",
) -> Response:
    """The live segments as a file (each segment names its labeler)."""
    row = _set(session, label_set_id)
    text = write_label_set(LabelFile.from_dict(service.export(session, row)), format)
    suffix = "csv" if format == "csv" else "json"
    return Response(
        text,
        media_type=MEDIA[format],
        headers={
            "Content-Disposition": (
                f'attachment; filename="labels-{row.id}-v{row.version}.{suffix}"'
            )
        },
    )


@router.get("/sets", response_model=list[LabelSetPublic])
def list_sets(
    session: SessionDep, _: Labeler, dataset_id: QueryId = None
) -> list[LabelSet]:
    """Label-set versions, optionally of one dataset."""
    return crud.label_sets(session, dataset_id)


@router.get("/sets/{label_set_id}", response_model=LabelSetPublic)
def get_set(label_set_id: Id, session: SessionDep, _: Labeler) -> LabelSet:
    """One label-set version."""
    return _set(session, label_set_id)


@router.post(
    "/sets/{label_set_id}/versions",
    response_model=LabelSetPublic,
    status_code=status.HTTP_201_CREATED,
)
def new_version(label_set_id: Id, session: SessionDep, user: Labeler) -> LabelSet:
    """A new editable version holding a copy of this version's segments."""
    row = service.new_version(session, _set(session, label_set_id), user.id)
    session.commit()
    return row


@router.get("/sets/{label_set_id}/segments", response_model=list[SegmentPublic])
def list_segments(
    label_set_id: Id, session: SessionDep, _: Labeler, history: bool = False
) -> list[LabelSegment]:
    """Live segments; with ``history`` also the superseded ones."""
    _set(session, label_set_id)
    if not history:
        return service.current_segments(session, label_set_id)
    return crud.segment_history(session, label_set_id)


@router.post(
    "/sets/{label_set_id}/segments",
    response_model=SegmentPublic,
    status_code=status.HTTP_201_CREATED,
)
def add_segment(
    label_set_id: Id, body: SegmentCreate, session: SessionDep, user: Labeler
) -> LabelSegment:
    """Label steps ``[t0, t1)`` of a trajectory."""
    label_set = _set(session, label_set_id, editable=True)
    _check_span(session, label_set, body)
    row = LabelSegment(
        label_set_id=label_set.id, created_by_id=user.id, **body.model_dump()
    )
    session.add(row)
    session.commit()
    return row


def _live_segment(session: SessionDep, segment_id: Id, user: User) -> LabelSegment:
    row = session.get(LabelSegment, segment_id)
    if row is None or row.superseded_at is not None:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no live segment {segment_id}")
    _set(session, row.label_set_id, editable=True)
    if user.role == Role.labeler and row.created_by_id != user.id:
        raise HTTPException(
            status.HTTP_403_FORBIDDEN,
            f"segment {segment_id} was made by {row.author or 'a deleted user'}; "
            "a labeler may change only their own segments",
        )
    return row


@router.patch("/segments/{segment_id}", response_model=SegmentPublic)
def edit_segment(
    segment_id: Id, body: SegmentUpdate, session: SessionDep, user: Labeler
) -> LabelSegment:
    """Change a segment: the old row becomes history, the answer is the new one."""
    old = _live_segment(session, segment_id, user)
    try:
        changed = SegmentCreate(
            trajectory=old.trajectory,
            t0=old.t0 if body.t0 is None else body.t0,
            t1=old.t1 if body.t1 is None else body.t1,
            label=old.label if body.label is None else body.label,
        )
    except ValidationError as exc:
        reason = "; ".join(e["msg"] for e in exc.errors())
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT, f"the edited segment: {reason}"
        ) from exc
    _check_span(session, _set(session, old.label_set_id), changed, old.id)
    service.supersede(old, user.id)
    row = LabelSegment(
        label_set_id=old.label_set_id,
        replaces_id=old.id,
        created_by_id=user.id,
        **changed.model_dump(),
    )
    session.add(row)
    session.commit()
    return row


@router.delete("/segments/{segment_id}", status_code=status.HTTP_204_NO_CONTENT)
def delete_segment(segment_id: Id, session: SessionDep, user: Labeler) -> None:
    """Remove a segment from the live set (it stays as history)."""
    service.supersede(_live_segment(session, segment_id, user), user.id)
    session.commit()


@router.get("/sets/{label_set_id}/coverage", response_model=Coverage)
def get_coverage(label_set_id: Id, session: SessionDep, _: Labeler) -> Coverage:
    """Labeled transitions against the dataset's size and the target fraction."""
    label_set = _set(session, label_set_id)
    dataset = session.get(Dataset, label_set.dataset_id)
    return service.coverage(session, label_set, dataset.n_transitions if dataset else 0)


@router.get("/sets/{label_set_id}/suggestion", response_model=Suggestion)
def get_suggestion(
    label_set_id: Id,
    store: ArtifactsDep,
    session: SessionDep,
    settings: SettingsDep,
    _: Labeler,
    limit: Annotated[int, Query(ge=1, le=500, description="Ranking rows.")] = 10,
) -> Suggestion:
    """The trajectory whose confidence estimate is least certain (``suggest``).

    A kernel-weighted vote of the live labels estimates every unlabeled
    step's confidence; the trajectory with the highest mean binary entropy
    of that estimate (labeled steps count 0) is suggested, the rest follow.
    """
    label_set = _set(session, label_set_id)
    dataset = session.get_one(Dataset, label_set.dataset_id)
    data = read_dataset_file(dataset, store, settings)
    segments = service.current_segments(session, label_set.id)
    key = (
        dataset.content_hash,
        tuple((s.trajectory, s.t0, s.t1, s.label) for s in segments),
    )
    ranking = suggest.cached_rank(key, data, service.step_labels(data, segments))
    return Suggestion(
        trajectory=ranking[0].trajectory if ranking else None,
        rule="most uncertain kernel-vote confidence estimate (pcail_service.suggest)",
        ranking=[TrajectoryUncertainty.model_validate(r) for r in ranking[:limit]],
    )
