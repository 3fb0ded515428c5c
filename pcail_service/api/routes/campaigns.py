"""Labeling campaigns: assignments with overlap, queues, agreement, review, freezing.

Researchers open, review, freeze, export and import campaigns and read
their agreement (gold accuracy included). Labelers see only the campaigns
they are assigned to, their own progress and queue, an item's other answers
only after answering it, and never a gold label (``pcail_service.campaigns``).
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Form, HTTPException, Query, UploadFile, status
from fastapi.responses import Response

from pcail.data import Dataset as PcailDataset
from pcail.data.label_formats import Format, read_campaign, write_campaign
from pcail.data.label_sets import LabelError, LabelSet, Segment
from pcail_service import campaigns as service
from pcail_service import crud, crud_campaigns
from pcail_service.api.routes.datasets import read_dataset_file
from pcail_service.artifacts import ArtifactStore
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
from pcail_service.models import (
    Campaign,
    CampaignAnswer,
    CampaignItem,
    CampaignRule,
    Dataset,
    Role,
    User,
    utcnow,
)
from pcail_service.schemas.campaigns import (
    AgreementPublic,
    AnswerCreate,
    CampaignCreate,
    CampaignPublic,
    ItemPublic,
    LabelerOption,
    Progress,
    Resolution,
)
from pcail_service.schemas.labels import LabelSetPublic
from pcail_service.settings import Settings

router = APIRouter(prefix="/campaigns", tags=["campaigns"])

AGREEMENT_METHOD = (
    "Cohen's kappa per pair (scikit-learn cohen_kappa_score), Krippendorff's "
    "alpha, nominal (krippendorff), agreement and confusion against the decided "
    "labels on overlapped items (scikit-learn confusion_matrix)"
)


def _researcher(user: User) -> bool:
    return user.role in (Role.admin, Role.researcher)


def _campaign(session: SessionDep, campaign_id: int, user: User) -> Campaign:
    row = session.get(Campaign, campaign_id)
    if row is None:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no campaign {campaign_id}")
    if not _researcher(user) and not crud_campaigns.is_assigned(
        session, row.id, user.id
    ):
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no campaign {campaign_id}")
    return row


def _open(row: Campaign) -> Campaign:
    if row.frozen_at is not None:
        raise HTTPException(
            status.HTTP_409_CONFLICT,
            f"campaign {row.id} is frozen into label set {row.label_set_id}",
        )
    return row


def _public(session: SessionDep, row: Campaign, user: User) -> CampaignPublic:
    items = service.items_of(session, row.id)
    answers = service.answers_of(session, row.id)
    counts = service.progress(answers)
    shown = (
        counts
        if _researcher(user)
        else {k: v for k, v in counts.items() if k == user.email}
    )
    return CampaignPublic.model_validate(
        {
            **{
                k: getattr(row, k)
                for k in CampaignPublic.model_fields
                if hasattr(row, k)
            },
            "items": len(items),
            "labelers": service.labelers_of(answers),
            "progress": [
                Progress(labeler=k, assigned=a, answered=n)
                for k, (a, n) in shown.items()
            ],
            "status": service.status_counts(items, answers, row.rule)
            if _researcher(user)
            else {},
        }
    )


def _item(
    item: CampaignItem, answers: list[CampaignAnswer], rule: str, user: User
) -> ItemPublic:
    mine = next((a for a in answers if a.labeler == user.email), None)
    blind = mine is not None and mine.label is None
    researcher = _researcher(user) and not blind
    state, value = service.decide(item, answers, rule)
    sees_others = not blind and (researcher or mine is not None)
    return ItemPublic(
        id=item.id,
        trajectory=item.trajectory,
        t0=item.t0,
        t1=item.t1,
        your_label=mine.label if mine else None,
        others=[
            {"labeler": a.labeler, "label": a.label, "answered_at": a.answered_at}
            for a in answers
            if a is not mine
        ]
        if sees_others
        else None,
        status=state if researcher else None,
        consensus=value if sees_others else None,
        gold=item.gold if researcher else None,
        resolution=item.resolution,
    )


def _dataset_data(
    session: SessionDep, row: Campaign, store: ArtifactStore, settings: Settings
) -> tuple[Dataset, PcailDataset]:
    dataset = session.get_one(Dataset, row.dataset_id)
    return dataset, read_dataset_file(dataset, store, settings)


@router.get("/labelers", response_model=list[LabelerOption])
def list_labelers(session: SessionDep, _: Researcher) -> list[User]:
    """Active labelers and researchers a campaign can be assigned to."""
    return crud_campaigns.assignable_users(session)


@router.post("", response_model=CampaignPublic, status_code=status.HTTP_201_CREATED)
def create_campaign(
    body: CampaignCreate,
    store: ArtifactsDep,
    session: SessionDep,
    settings: SettingsDep,
    user: Researcher,
) -> CampaignPublic:
    """Open a campaign: plan its items and assign them with overlap."""
    dataset = session.get(Dataset, body.dataset_id)
    if dataset is None:
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT,
            f"dataset_id: no dataset {body.dataset_id}",
        )
    _name_free(session, body.dataset_id, body.name)
    people = crud_campaigns.users_with_ids(session, body.labelers)
    missing = [i for i in body.labelers if i not in people or not people[i].is_active]
    if missing:
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT,
            f"labelers: no active user {', '.join(map(str, missing))}",
        )
    names = list(dict.fromkeys(people[i].email for i in body.labelers))
    data = read_dataset_file(dataset, store, settings)
    try:
        planned = service.plan(
            data,
            fraction=body.fraction,
            segment_length=body.segment_length,
            overlap=body.overlap,
            raters=body.raters,
            labelers=names,
            gold_items=body.gold_items,
            seed=body.seed,
        )
    except ValueError as exc:
        raise HTTPException(status.HTTP_422_UNPROCESSABLE_CONTENT, str(exc)) from exc
    row = Campaign(
        **body.model_dump(exclude={"labelers", "gold_items"}), created_by_id=user.id
    )
    session.add(row)
    session.flush()
    service.add_items(session, row, planned, {u.email: u.id for u in people.values()})
    session.commit()
    return _public(session, row, user)


def _name_free(session: SessionDep, dataset_id: int, name: str) -> None:
    if crud_campaigns.campaign_named(session, dataset_id, name) is not None:
        raise HTTPException(
            status.HTTP_409_CONFLICT, f"name: campaign {name!r} exists on this dataset"
        )


@router.get("", response_model=list[CampaignPublic])
def list_campaigns(
    session: SessionDep, user: Labeler, dataset_id: QueryId = None
) -> list[CampaignPublic]:
    """Campaigns (a labeler: those they are assigned to), newest first."""
    assigned_to = None if _researcher(user) else user.id
    rows = crud_campaigns.campaigns(session, dataset_id, assigned_to)
    return [_public(session, row, user) for row in rows]


@router.get("/{campaign_id}", response_model=CampaignPublic)
def get_campaign(campaign_id: Id, session: SessionDep, user: Labeler) -> CampaignPublic:
    """One campaign and progress (a labeler: their own)."""
    return _public(session, _campaign(session, campaign_id, user), user)


@router.get("/{campaign_id}/next", response_model=ItemPublic | None)
def next_item(
    campaign_id: Id,
    store: ArtifactsDep,
    session: SessionDep,
    settings: SettingsDep,
    user: Labeler,
) -> ItemPublic | None:
    """Your next unanswered item (None: your queue is done), ordered by the
    uncertainty suggestion when the campaign uses it."""
    row = _open(_campaign(session, campaign_id, user))
    items = service.items_of(session, row.id)
    answers = service.answers_of(session, row.id)
    ranks = {}
    if row.use_suggestion:
        dataset, data = _dataset_data(session, row, store, settings)
        ranks = service.queue_order(data, items, answers, dataset.content_hash)
    item = service.next_for(user.email, items, answers, ranks)
    return (
        None if item is None else _item(item, answers.get(item.id, []), row.rule, user)
    )


def _campaign_item(
    session: SessionDep, campaign_id: int, item_id: int, user: User
) -> tuple[Campaign, CampaignItem, list[CampaignAnswer]]:
    row = _campaign(session, campaign_id, user)
    item = session.get(CampaignItem, item_id)
    if item is None or item.campaign_id != row.id:
        raise HTTPException(
            status.HTTP_404_NOT_FOUND, f"no item {item_id} in campaign {campaign_id}"
        )
    answers = service.answers_of(session, row.id).get(item.id, [])
    if not _researcher(user) and all(a.labeler != user.email for a in answers):
        raise HTTPException(
            status.HTTP_404_NOT_FOUND, f"no item {item_id} in your queue"
        )
    return row, item, answers


@router.get("/{campaign_id}/items", response_model=list[ItemPublic])
def list_items(
    campaign_id: Id,
    session: SessionDep,
    user: Labeler,
    item_status: Annotated[
        str | None,
        Query(alias="status", pattern="^(pending|agreed|review|resolved)$"),
    ] = None,
) -> list[ItemPublic]:
    """Items (a labeler: their own), optionally of one status (researchers)."""
    row = _campaign(session, campaign_id, user)
    answers = service.answers_of(session, row.id)
    out = []
    for item in service.items_of(session, row.id):
        view = _item(item, answers.get(item.id, []), row.rule, user)
        mine = any(a.labeler == user.email for a in answers.get(item.id, []))
        if not _researcher(user) and not mine:
            continue
        if item_status is not None and view.status != item_status:
            continue
        out.append(view)
    return out


@router.get("/{campaign_id}/items/{item_id}", response_model=ItemPublic)
def get_item(
    campaign_id: Id, item_id: Id, session: SessionDep, user: Labeler
) -> ItemPublic:
    """One item (others' answers once you answered it)."""
    row, item, answers = _campaign_item(session, campaign_id, item_id, user)
    return _item(item, answers, row.rule, user)


@router.post("/{campaign_id}/items/{item_id}/answer", response_model=ItemPublic)
def answer_item(
    campaign_id: Id, item_id: Id, body: AnswerCreate, session: SessionDep, user: Labeler
) -> ItemPublic:
    """Answer an item assigned to you (again: change your answer)."""
    row, item, answers = _campaign_item(session, campaign_id, item_id, user)
    _open(row)
    mine = next((a for a in answers if a.labeler == user.email), None)
    if mine is None:
        raise HTTPException(
            status.HTTP_403_FORBIDDEN, f"item {item_id} is not assigned to you"
        )
    mine.label = float(body.label)
    mine.answered_at = utcnow()
    mine.user_id = user.id
    session.commit()
    return _item(item, answers, row.rule, user)


@router.post("/{campaign_id}/items/{item_id}/resolve", response_model=ItemPublic)
def resolve_item(
    campaign_id: Id,
    item_id: Id,
    body: Resolution,
    session: SessionDep,
    user: Researcher,
) -> ItemPublic:
    """A reviewer's decision on an item (overrides the rule)."""
    row, item, answers = _campaign_item(session, campaign_id, item_id, user)
    _open(row)
    item.resolution = float(body.label)
    item.resolved_by_id = user.id
    item.resolved_at = utcnow()
    session.commit()
    return _item(item, answers, row.rule, user)


@router.get("/{campaign_id}/agreement", response_model=AgreementPublic)
def get_agreement(
    campaign_id: Id, session: SessionDep, user: Researcher
) -> AgreementPublic:
    """Cohen's kappa per pair, Krippendorff's alpha, agreement with the
    consensus, confusion matrices and accuracy on gold items."""
    row = _campaign(session, campaign_id, user)
    result = service.campaign_agreement(session, row)
    counts = service.status_counts(
        service.items_of(session, row.id), service.answers_of(session, row.id), row.rule
    )
    return AgreementPublic.model_validate(
        {**result.to_dict(), "status": counts, "method": AGREEMENT_METHOD}
    )


@router.post(
    "/{campaign_id}/freeze",
    response_model=LabelSetPublic,
    status_code=status.HTTP_201_CREATED,
)
def freeze_campaign(campaign_id: Id, session: SessionDep, user: Researcher) -> object:
    """Write the consensus into a new frozen label-set version (runs train on it)."""
    row = _open(_campaign(session, campaign_id, user))
    try:
        label_set = service.freeze(session, row, user.id)
    except ValueError as exc:
        raise HTTPException(status.HTTP_409_CONFLICT, str(exc)) from exc
    session.commit()
    return label_set


@router.get("/{campaign_id}/export")
def export_campaign(
    campaign_id: Id,
    session: SessionDep,
    user: Researcher,
    format: Annotated[Format, Query(description="json, csv or labelstudio")] = "json",
) -> Response:
    """Every item with every answer, gold label and decision, as a file."""
    row = _campaign(session, campaign_id, user)
    meta = {
        "name": row.name,
        "rule": row.rule,
        "fraction": row.fraction,
        "segment_length": row.segment_length,
        "overlap": row.overlap,
        "raters": row.raters,
    }
    text = write_campaign(service.export_items(session, row), format, meta)
    suffix = "csv" if format == "csv" else "json"
    return Response(
        text,
        media_type=MEDIA[format],
        headers={
            "Content-Disposition": f'attachment; filename="campaign-{row.id}.{suffix}"'
        },
    )


@router.post(
    "/import", response_model=CampaignPublic, status_code=status.HTTP_201_CREATED
)
async def import_campaign(
    session: SessionDep,
    settings: SettingsDep,
    user: Researcher,
    file: UploadFile,
    dataset_id: Annotated[int, Form(ge=1, le=2**31 - 1)],
    name: Annotated[str, Form(min_length=1, max_length=200)],
    format: Annotated[Format, Form()] = "json",
    rule: Annotated[CampaignRule, Form()] = CampaignRule.majority,
) -> CampaignPublic:
    """A campaign from a file (its answers kept; labelers matched to users by
    e-mail, so they can go on labeling)."""
    text = await read_upload(file)
    if session.get(Dataset, dataset_id) is None:
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT,
            f"dataset_id: no dataset {dataset_id}",
        )
    _name_free(session, dataset_id, name)
    try:
        items, _ = read_campaign(text, format)
        if not items or len(items) > service.MAX_ITEMS:
            raise LabelError(
                f"a campaign holds 1 to {service.MAX_ITEMS} items, got {len(items)}"
            )
        LabelSet(segments=tuple(Segment(i.traj, i.t0, i.t1, 0.0) for i in items))
    except LabelError as exc:
        raise HTTPException(
            status.HTTP_422_UNPROCESSABLE_CONTENT, f"{file.filename or 'file'}: {exc}"
        ) from exc
    check_spans(session, dataset_id, [(i.traj, i.t0, i.t1) for i in items])
    names = list(dict.fromkeys(n for i in items for n in i.answers))
    users = crud_campaigns.user_ids_by_email(session, names)
    covered = sum(i.t1 - i.t0 for i in items)
    total = session.get_one(Dataset, dataset_id).n_transitions or 1
    row = Campaign(
        dataset_id=dataset_id,
        name=name,
        fraction=min(1.0, covered / total),
        segment_length=max(i.t1 - i.t0 for i in items),
        overlap=sum(len(i.answers) >= 2 for i in items) / len(items),
        raters=max(2, *(len(i.answers) for i in items)),
        rule=rule,
        use_suggestion=False,
        seed=0,
        created_by_id=user.id,
    )
    session.add(row)
    session.flush()
    service.add_items(
        session,
        row,
        [((i.traj, i.t0, i.t1), list(i.answers), i.gold) for i in items],
        users,
        given=[i.answers for i in items],
        resolutions=[i.resolution for i in items],
    )
    session.commit()
    return _public(session, row, user)


def check_spans(
    session: SessionDep, dataset_id: int, spans: list[tuple[int, int, int]]
) -> None:
    """422 naming the first span that does not fit the dataset's trajectories."""
    lengths = crud.trajectory_lengths(session, dataset_id)
    for traj, t0, t1 in spans:
        if traj not in lengths:
            raise HTTPException(
                status.HTTP_422_UNPROCESSABLE_CONTENT,
                f"segment traj={traj} [{t0}, {t1}): the dataset has "
                f"{len(lengths)} trajectories",
            )
        if t1 > lengths[traj]:
            raise HTTPException(
                status.HTTP_422_UNPROCESSABLE_CONTENT,
                f"segment traj={traj} [{t0}, {t1}): ends past the trajectory's "
                f"{lengths[traj]} steps",
            )
