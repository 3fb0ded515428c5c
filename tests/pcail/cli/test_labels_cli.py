"""``pcail data labels-convert``: every format to every other and back, and
clear errors for malformed files."""

from __future__ import annotations

import pytest

from pcail.cli.data import main
from pcail.data.label_sets import LabelSet, Segment

LABELS = LabelSet(
    segments=(
        Segment(0, 0, 20, 1.0, "ann", "2026-01-01T00:00:00Z"),
        Segment(2, 20, 40, 0.0, "ben", "2026-01-02T00:00:00Z"),
    ),
    dataset_hash="cd" * 32,
)


def test_convert_through_every_format_and_back(tmp_path):
    src = LABELS.save(tmp_path / "a.json")
    steps = [("json", "csv"), ("csv", "labelstudio"), ("labelstudio", "json")]
    path = src
    for n, (a, b) in enumerate(steps):
        out = tmp_path / f"step{n}.{b}"
        assert (
            main(["labels-convert", str(path), str(out), "--from", a, "--to", b]) == 0
        )
        path = out
    back = LabelSet.load(path)
    assert [
        (s.traj, s.t0, s.t1, s.value, s.labeler, s.labeled_at) for s in back.segments
    ] == [
        (s.traj, s.t0, s.t1, s.value, s.labeler, s.labeled_at) for s in LABELS.segments
    ]


def test_campaign_files_convert_too(tmp_path):
    src = tmp_path / "c.csv"
    src.write_text(
        "traj,t0,t1,labeler,value,gold,resolution\n0,0,20,a,1,,\n0,0,20,b,0,,1\n"
    )
    out = tmp_path / "c.json"
    assert (
        main(
            [
                "labels-convert",
                str(src),
                str(out),
                "--from",
                "csv",
                "--to",
                "labelstudio",
                "--campaign",
            ]
        )
        == 0
    )
    assert '"completed_by": {\n     "email": "b"' in out.read_text()


@pytest.mark.parametrize(
    ("text", "fmt", "message"),
    [
        ("traj,t0\n1,2\n", "csv", "bad.txt: CSV header: missing column(s) t1, value"),
        (
            '[{"data": {"trajectory": 0, "t0": 0, "t1": "x"}}]',
            "labelstudio",
            "task 0: data.t1",
        ),
    ],
)
def test_malformed_files_name_the_field(tmp_path, capsys, text, fmt, message):
    bad = tmp_path / "bad.txt"
    bad.write_text(text)
    code = main(
        ["labels-convert", str(bad), str(tmp_path / "o"), "--from", fmt, "--to", "json"]
    )
    assert code == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
