"""Label sets and labeling campaigns as files: the project's JSON, CSV, Label Studio.

A campaign is a list of :class:`Item` (a segment ``[t0, t1)`` of a trajectory
and every labeler's answer to it); a label set is the same with one answer
per item. Three formats, both ways:

- ``json``: a label set as :meth:`pcail.data.label_sets.LabelSet.to_dict`; a
  campaign as ``{"format": "pcail-campaign", "format_version": 1, "meta":
  {...}, "items": [{"traj", "t0", "t1", "answers": {labeler: 0|1}, "gold",
  "resolution"}]}``;
- ``csv``: a label set with the columns ``traj,t0,t1,value,labeler,
  labeled_at``; a campaign with ``traj,t0,t1,labeler,value,gold,resolution``,
  one row per answer (an unanswered item has one row with empty labeler and
  value);
- ``labelstudio``: Label Studio's JSON export, a list of tasks, one per item,
  ``{"id", "data": {"trajectory", "t0", "t1"}, "meta": {"gold",
  "resolution"}, "annotations": [{"completed_by": {"email": labeler},
  "result": [{"from_name": "label", "to_name": "segment", "type": "choices",
  "value": {"choices": ["optimal" | "sub-optimal"]}}]}]}``. This is what a
  Label Studio project with the labeling config :data:`LABEL_STUDIO_CONFIG`
  exports; ``completed_by`` may also be Label Studio's numeric user id
  (read as ``labelstudio-user-<id>``), cancelled annotations are skipped.

Every reader raises :class:`pcail.data.label_sets.LabelError` naming the row,
task or field that is wrong.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import math
from collections.abc import Sequence
from typing import Any, Literal

from pcail.data.label_sets import LabelError, LabelSet, Segment, utc_now

Format = Literal["json", "csv", "labelstudio"]
FORMATS: tuple[Format, ...] = ("json", "csv", "labelstudio")
CAMPAIGN_FORMAT = "pcail-campaign"
CAMPAIGN_FORMAT_VERSION = 1
CHOICES = {"optimal": 1.0, "sub-optimal": 0.0}
LABEL_STUDIO_CONFIG = """<View>
  <Header value="Trajectory $trajectory, steps $t0 to $t1"/>
  <Text name="segment" value="$trajectory"/>
  <Choices name="label" toName="segment" choice="single" required="true">
    <Choice value="optimal"/>
    <Choice value="sub-optimal"/>
  </Choices>
</View>"""
"""The Label Studio labeling config whose export :func:`read_campaign` reads."""
SET_COLUMNS = ("traj", "t0", "t1", "value", "labeler", "labeled_at")
CAMPAIGN_COLUMNS = ("traj", "t0", "t1", "labeler", "value", "gold", "resolution")


@dataclasses.dataclass(frozen=True)
class Item:
    """One segment of a campaign and the answers it got."""

    traj: int
    t0: int
    t1: int
    answers: dict[str, float] = dataclasses.field(default_factory=dict)
    """Labeler name -> 0 or 1."""
    gold: float | None = None
    """Ground-truth label of a gold item (None: not gold)."""
    resolution: float | None = None
    """A reviewer's decision (None: none)."""

    def __post_init__(self) -> None:
        Segment(self.traj, self.t0, self.t1, 0.0)  # checks the span
        for name, value in (
            *((f"answers[{k!r}]", v) for k, v in self.answers.items()),
            ("gold", self.gold),
            ("resolution", self.resolution),
        ):
            if value is not None and value not in (0.0, 1.0):
                raise LabelError(f"{name}: expected 0 or 1, got {value!r}")


def _check_format(fmt: str) -> Format:
    if fmt not in FORMATS:
        raise LabelError(f"format: expected one of {', '.join(FORMATS)}, got {fmt!r}")
    return fmt


def _int(value: Any, where: str) -> int:
    if isinstance(value, bool):
        raise LabelError(f"{where}: expected an integer, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise LabelError(f"{where}: expected an integer, got {value!r}") from None
    if not math.isfinite(number) or number != int(number):
        raise LabelError(f"{where}: expected an integer, got {value!r}")
    return int(number)


def _label(value: Any, where: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise LabelError(f"{where}: expected 0 or 1, got {value!r}") from None
    if number not in (0.0, 1.0):
        raise LabelError(f"{where}: expected 0 or 1, got {value!r}")
    return number


def _optional_label(value: Any, where: str) -> float | None:
    return None if value in (None, "") else _label(value, where)


def _json(text: str | bytes, what: str) -> Any:
    try:
        return json.loads(text)
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise LabelError(f"not a JSON {what} file: {exc}") from exc


def _csv_rows(text: str | bytes, columns: Sequence[str]) -> list[dict[str, str]]:
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            raise LabelError(f"not a UTF-8 CSV file: {exc}") from exc
    reader = csv.DictReader(io.StringIO(text))
    header = reader.fieldnames or []
    missing = [c for c in columns[:4] if c not in header]
    if missing:
        raise LabelError(
            f"CSV header: missing column(s) {', '.join(missing)}; expected "
            f"{','.join(columns)}, got {','.join(header) or 'no header'}"
        )
    try:
        return list(reader)
    except csv.Error as exc:
        raise LabelError(f"CSV line {reader.line_num}: {exc}") from exc


def _at(where: str, build: Any, *args: Any) -> Any:
    try:
        return build(*args)
    except LabelError as exc:
        raise LabelError(f"{where}: {exc}") from exc


# -- Label Studio --------------------------------------------------------------


def _ls_tasks(items: Sequence[Item], labeled_at: dict[tuple[int, str], str]) -> str:
    tasks = []
    for n, item in enumerate(items):
        annotations = []
        for k, (name, value) in enumerate(item.answers.items()):
            choice = "optimal" if value >= 0.5 else "sub-optimal"
            annotation: dict[str, Any] = {
                "id": n * 1000 + k + 1,
                "completed_by": {"email": name},
                "result": [
                    {
                        "id": f"r{n}-{k}",
                        "from_name": "label",
                        "to_name": "segment",
                        "type": "choices",
                        "value": {"choices": [choice]},
                    }
                ],
                "was_cancelled": False,
                "ground_truth": False,
                "task": n + 1,
            }
            if (n, name) in labeled_at:
                annotation["created_at"] = labeled_at[(n, name)]
            annotations.append(annotation)
        tasks.append(
            {
                "id": n + 1,
                "data": {"trajectory": item.traj, "t0": item.t0, "t1": item.t1},
                "meta": {"gold": item.gold, "resolution": item.resolution},
                "annotations": annotations,
                "predictions": [],
            }
        )
    return json.dumps(tasks, indent=1) + "\n"


def _ls_labeler(raw: Any, where: str) -> str:
    if isinstance(raw, dict):
        name = raw.get("email") or raw.get("username")
        if name:
            return str(name)
        raw = raw.get("id")
    if isinstance(raw, str) and raw:
        return raw
    return f"labelstudio-user-{_int(raw, where)}"


def _ls_choice(annotation: Any, where: str) -> float:
    results = annotation.get("result") if isinstance(annotation, dict) else None
    if not isinstance(results, list):
        raise LabelError(f"{where}.result: expected a list of results")
    choices = [
        c
        for r in results
        if isinstance(r, dict) and r.get("type") == "choices"
        for c in (r.get("value") or {}).get("choices", [])
    ]
    if len(choices) != 1:
        raise LabelError(
            f"{where}.result: expected one choice of {' or '.join(CHOICES)}, "
            f"got {choices!r}"
        )
    if choices[0] not in CHOICES:
        raise LabelError(
            f"{where}.result: choice {choices[0]!r} is not one of {', '.join(CHOICES)}"
        )
    return CHOICES[choices[0]]


def _ls_read(text: str | bytes) -> tuple[list[Item], dict[tuple[int, str], str]]:
    tasks = _json(text, "Label Studio export")
    if not isinstance(tasks, list):
        raise LabelError("a Label Studio JSON export is a list of tasks")
    items, times = [], {}
    for n, task in enumerate(tasks):
        where = f"task {n}"
        if not isinstance(task, dict) or not isinstance(task.get("data"), dict):
            raise LabelError(f"{where}: expected an object with data")
        data = task["data"]
        answers: dict[str, float] = {}
        for k, ann in enumerate(task.get("annotations") or []):
            at = f"{where}.annotations[{k}]"
            if not isinstance(ann, dict):
                raise LabelError(f"{at}: expected an object")
            if ann.get("was_cancelled"):
                continue
            name = _ls_labeler(ann.get("completed_by"), f"{at}.completed_by")
            answers[name] = _ls_choice(ann, at)
            if isinstance(ann.get("created_at"), str):
                times[(n, name)] = ann["created_at"]
        meta: dict[str, Any] = (
            task["meta"] if isinstance(task.get("meta"), dict) else {}
        )
        try:
            items.append(
                Item(
                    _int(data.get("trajectory"), "data.trajectory"),
                    _int(data.get("t0"), "data.t0"),
                    _int(data.get("t1"), "data.t1"),
                    answers,
                    _optional_label(meta.get("gold"), "meta.gold"),
                    _optional_label(meta.get("resolution"), "meta.resolution"),
                )
            )
        except LabelError as exc:
            raise LabelError(f"{where}: {exc}") from exc
    return items, times


# -- label sets ----------------------------------------------------------------


def write_label_set(labels: LabelSet, fmt: str) -> str:
    """``labels`` as a file of format ``fmt``."""
    fmt = _check_format(fmt)
    if fmt == "json":
        return json.dumps(labels.to_dict(), indent=1) + "\n"
    if fmt == "csv":
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(SET_COLUMNS)
        for s in labels.segments:
            writer.writerow([s.traj, s.t0, s.t1, s.value, s.labeler, s.labeled_at])
        return out.getvalue()
    items = [Item(s.traj, s.t0, s.t1, {s.labeler: s.value}) for s in labels.segments]
    times = {(n, s.labeler): s.labeled_at for n, s in enumerate(labels.segments)}
    return _ls_tasks(items, times)


def read_label_set(text: str | bytes, fmt: str) -> LabelSet:
    """A label set from a file of format ``fmt`` (CSV and Label Studio files
    carry no dataset hash: the caller binds the result to its dataset).

    Raises:
        LabelError: Naming what is malformed.
    """
    fmt = _check_format(fmt)
    if fmt == "json":
        data = _json(text, "label-set")
        if not isinstance(data, dict):
            raise LabelError("a JSON label set is an object")
        return LabelSet.from_dict(data)
    segments = []
    if fmt == "csv":
        for n, row in enumerate(_csv_rows(text, SET_COLUMNS), start=2):
            segments.append(
                _at(
                    f"CSV line {n}",
                    lambda row=row: Segment(
                        _int(row["traj"], "traj"),
                        _int(row["t0"], "t0"),
                        _int(row["t1"], "t1"),
                        _label(row["value"], "value"),
                        row.get("labeler") or "unknown",
                        row.get("labeled_at") or utc_now(),
                    ),
                )
            )
    else:
        items, times = _ls_read(text)
        for n, item in enumerate(items):
            decided = (
                {"reviewer": item.resolution}
                if item.resolution is not None
                else item.answers
            )
            if len(decided) != 1:
                raise LabelError(
                    f"task {n}: {len(decided)} annotations; a label set has one "
                    "per task (import several as a campaign)"
                )
            (name, value), *_ = decided.items()
            segments.append(
                Segment(
                    item.traj,
                    item.t0,
                    item.t1,
                    value,
                    name,
                    times.get((n, name), utc_now()),
                )
            )
    return LabelSet(segments=tuple(segments))


# -- campaigns -----------------------------------------------------------------


def write_campaign(items: Sequence[Item], fmt: str, meta: dict[str, Any]) -> str:
    """A campaign's items (with their answers) as a file of format ``fmt``."""
    fmt = _check_format(fmt)
    if fmt == "json":
        body = {
            "format": CAMPAIGN_FORMAT,
            "format_version": CAMPAIGN_FORMAT_VERSION,
            "meta": meta,
            "items": [dataclasses.asdict(i) for i in items],
        }
        return json.dumps(body, indent=1) + "\n"
    if fmt == "labelstudio":
        return _ls_tasks(items, {})
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(CAMPAIGN_COLUMNS)

    def text(x: float | None) -> str:
        return "" if x is None else f"{x:g}"

    for i in items:
        rows: list[tuple[str, float | None]] = list(i.answers.items()) or [("", None)]
        for name, value in rows:
            writer.writerow(
                [
                    i.traj,
                    i.t0,
                    i.t1,
                    name,
                    text(value),
                    text(i.gold),
                    text(i.resolution),
                ]
            )
    return out.getvalue()


def read_campaign(text: str | bytes, fmt: str) -> tuple[list[Item], dict[str, Any]]:
    """A campaign's items and meta from a file of format ``fmt``.

    Raises:
        LabelError: Naming what is malformed.
    """
    fmt = _check_format(fmt)
    if fmt == "labelstudio":
        return _ls_read(text)[0], {}
    if fmt == "json":
        data = _json(text, "campaign")
        if not isinstance(data, dict) or data.get("format") != CAMPAIGN_FORMAT:
            got = data.get("format") if isinstance(data, dict) else type(data).__name__
            raise LabelError(f"format: expected {CAMPAIGN_FORMAT!r}, got {got!r}")
        if data.get("format_version") != CAMPAIGN_FORMAT_VERSION:
            raise LabelError(
                f"format_version: expected {CAMPAIGN_FORMAT_VERSION}, "
                f"got {data.get('format_version')!r}"
            )
        raw_items = data.get("items")
        if not isinstance(raw_items, list):
            raise LabelError("items: expected a list")
        items = []
        for n, raw in enumerate(raw_items):
            if not isinstance(raw, dict) or not isinstance(
                raw.get("answers", {}), dict
            ):
                raise LabelError(f"items[{n}]: expected an object with answers")
            items.append(
                _at(
                    f"items[{n}]",
                    lambda raw=raw: Item(
                        _int(raw.get("traj"), "traj"),
                        _int(raw.get("t0"), "t0"),
                        _int(raw.get("t1"), "t1"),
                        {
                            str(k): _label(v, f"answers[{k!r}]")
                            for k, v in raw.get("answers", {}).items()
                        },
                        _optional_label(raw.get("gold"), "gold"),
                        _optional_label(raw.get("resolution"), "resolution"),
                    ),
                )
            )
        meta = data.get("meta")
        return items, dict(meta) if isinstance(meta, dict) else {}
    by_span: dict[tuple[int, int, int], dict[str, Any]] = {}
    for n, row in enumerate(_csv_rows(text, CAMPAIGN_COLUMNS), start=2):
        where = f"CSV line {n}"
        span = (
            _at(where, _int, row["traj"], "traj"),
            _at(where, _int, row["t0"], "t0"),
            _at(where, _int, row["t1"], "t1"),
        )
        entry = by_span.setdefault(span, {"answers": {}, "gold": None, "res": None})
        if row.get("labeler"):
            entry["answers"][row["labeler"]] = _at(where, _label, row["value"], "value")
        entry["gold"] = _at(where, _optional_label, row.get("gold"), "gold")
        entry["res"] = _at(where, _optional_label, row.get("resolution"), "resolution")
    items = [
        _at(f"segment {span}", Item, *span, e["answers"], e["gold"], e["res"])
        for span, e in by_span.items()
    ]
    return items, {}
