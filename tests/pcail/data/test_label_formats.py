"""Label sets and campaigns as JSON, CSV and Label Studio files, both ways."""

from __future__ import annotations

import json

import pytest

from pcail.data.label_formats import (
    FORMATS,
    Item,
    read_campaign,
    read_label_set,
    write_campaign,
    write_label_set,
)
from pcail.data.label_sets import LabelError, LabelSet, Segment

LABELS = LabelSet(
    segments=(
        Segment(0, 0, 20, 1.0, "alice@example.org", "2026-01-01T00:00:00Z"),
        Segment(0, 40, 60, 0.0, "bob@example.org", "2026-01-02T00:00:00Z"),
        Segment(3, 5, 25, 1.0, "alice@example.org", "2026-01-03T00:00:00Z"),
    ),
    dataset_hash="ab" * 32,
)
ITEMS = [
    Item(0, 0, 20, {"a": 1.0, "b": 0.0}, gold=None, resolution=1.0),
    Item(1, 20, 40, {"a": 0.0, "b": 0.0, "c": 0.0}, gold=0.0),
    Item(2, 0, 20, {"c": 1.0}),
    Item(2, 20, 40, {}),
]


@pytest.mark.parametrize("fmt", FORMATS)
def test_label_set_round_trip(fmt):
    back = read_label_set(write_label_set(LABELS, fmt), fmt)
    assert [(s.traj, s.t0, s.t1, s.value, s.labeler) for s in back.segments] == [
        (s.traj, s.t0, s.t1, s.value, s.labeler) for s in LABELS.segments
    ]
    assert [s.labeled_at for s in back.segments] == [
        s.labeled_at for s in LABELS.segments
    ]
    if fmt == "json":
        assert back.content_hash() == LABELS.content_hash()


@pytest.mark.parametrize("fmt", FORMATS)
def test_campaign_round_trip(fmt):
    items, _ = read_campaign(write_campaign(ITEMS, fmt, {"rule": "majority"}), fmt)
    assert items == ITEMS


def test_label_studio_export_is_a_list_of_choice_tasks():
    tasks = json.loads(write_campaign(ITEMS, "labelstudio", {}))
    assert len(tasks) == 4
    first = tasks[0]
    assert first["data"] == {"trajectory": 0, "t0": 0, "t1": 20}
    result = first["annotations"][0]["result"][0]
    assert result["type"] == "choices"
    assert result["value"]["choices"] == ["optimal"]
    assert first["annotations"][0]["completed_by"] == {"email": "a"}


def test_label_studio_numeric_users_and_cancelled_annotations():
    tasks = [
        {
            "id": 7,
            "data": {"trajectory": 1, "t0": 0, "t1": 10},
            "annotations": [
                {
                    "completed_by": 12,
                    "result": [{"type": "choices", "value": {"choices": ["optimal"]}}],
                },
                {"completed_by": 13, "was_cancelled": True, "result": []},
            ],
        }
    ]
    items, _ = read_campaign(json.dumps(tasks), "labelstudio")
    assert items == [Item(1, 0, 10, {"labelstudio-user-12": 1.0})]


@pytest.mark.parametrize(
    ("fmt", "text", "message"),
    [
        ("json", "{not json", "not a JSON label-set file"),
        ("json", '{"format": "other"}', "format: expected 'pcail-labels'"),
        ("csv", "a,b\n1,2\n", "CSV header: missing column"),
        ("csv", "traj,t0,t1,value\n0,5,x,1\n", "CSV line 2: t1: expected an integer"),
        ("csv", "traj,t0,t1,value\n0,5,9,0.5\n", "CSV line 2: value: expected 0 or 1"),
        ("csv", "traj,t0,t1,value\n0,9,5,1\n", "CSV line 2: segment traj=0"),
        ("labelstudio", '{"id": 1}', "a Label Studio JSON export is a list"),
        ("labelstudio", '[{"id": 1}]', "task 0: expected an object with data"),
        (
            "labelstudio",
            '[{"data": {"trajectory": 0, "t0": 0, "t1": 5}, "annotations": '
            '[{"completed_by": 1, "result": [{"type": "choices", "value": '
            '{"choices": ["great"]}}]}]}]',
            "choice 'great' is not one of optimal, sub-optimal",
        ),
        (
            "labelstudio",
            '[{"data": {"trajectory": 0, "t0": 0, "t1": 5}, "annotations": ['
            '{"completed_by": 1, "result": [{"type": "choices", "value": '
            '{"choices": ["optimal"]}}]}, {"completed_by": 2, "result": '
            '[{"type": "choices", "value": {"choices": ["optimal"]}}]}]}]',
            "task 0: 2 annotations; a label set has one per task",
        ),
        ("xml", "<a/>", "format: expected one of json, csv, labelstudio"),
    ],
)
def test_malformed_label_files_name_what_is_wrong(fmt, text, message):
    with pytest.raises(LabelError, match=message):
        read_label_set(text, fmt)


@pytest.mark.parametrize(
    ("fmt", "text", "message"),
    [
        ("json", "[]", "format: expected 'pcail-campaign', got 'list'"),
        (
            "json",
            '{"format": "pcail-campaign", "format_version": 1, "items": '
            '[{"traj": 0, "t0": 0, "t1": 5, "answers": {"a": 2}}]}',
            r"items\[0\]: answers\['a'\]: expected 0 or 1",
        ),
        ("csv", "traj,t0,t1,labeler,value\n0,0,5,a,yes\n", "CSV line 2: value"),
        (
            "labelstudio",
            '[{"data": {"trajectory": -1, "t0": 0, "t1": 5}}]',
            "task 0: segment traj=-1",
        ),
    ],
)
def test_malformed_campaign_files_name_what_is_wrong(fmt, text, message):
    with pytest.raises(LabelError, match=message):
        read_campaign(text, fmt)
