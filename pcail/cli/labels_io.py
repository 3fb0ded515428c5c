"""``pcail data labels-export | labels-import | labels-convert``: label sets and
campaigns as files, on the service or between formats.

The service URL and token come from ``--url``/``--token`` or ``PCAIL_URL``/
``PCAIL_TOKEN``; formats are the project's ``json``, ``csv`` and Label
Studio's JSON export ``labelstudio`` (``pcail.data.label_formats``).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

import httpx

from pcail.data.label_formats import (
    FORMATS,
    read_campaign,
    read_label_set,
    write_campaign,
    write_label_set,
)
from pcail.data.label_sets import LabelError


class ServiceError(RuntimeError):
    """The service refused a request; the message is its answer."""


def _client(args: argparse.Namespace) -> httpx.Client:
    headers = {"Authorization": f"Bearer {args.token}"} if args.token else {}
    return httpx.Client(
        base_url=args.url.rstrip("/") + "/api/v1", headers=headers, timeout=120
    )


def _checked(response: httpx.Response) -> httpx.Response:
    if response.is_error:
        try:
            detail = response.json().get("detail", response.text)
        except ValueError:
            detail = response.text
        raise ServiceError(f"the service answered {response.status_code}: {detail}")
    return response


def export_labels(
    http: httpx.Client,
    *,
    fmt: str,
    set_id: int | None = None,
    campaign_id: int | None = None,
) -> str:
    """A label set's (or a campaign's) file text from the service."""
    path = (
        f"/labels/sets/{set_id}/export"
        if campaign_id is None
        else f"/campaigns/{campaign_id}/export"
    )
    return _checked(http.get(path, params={"format": fmt})).text


def import_labels(
    http: httpx.Client,
    path: Path,
    *,
    dataset_id: int,
    name: str,
    fmt: str,
    campaign: bool = False,
) -> dict[str, Any]:
    """Upload a file as a new label set (or campaign); the made row."""
    route = "/campaigns/import" if campaign else "/labels/sets/import"
    with path.open("rb") as handle:
        answer = http.post(
            route,
            files={"file": (path.name, handle)},
            data={"dataset_id": str(dataset_id), "name": name, "format": fmt},
        )
    return dict(_checked(answer).json())


def convert(text: str, source: str, target: str, *, campaign: bool = False) -> str:
    """A file in format ``source`` rewritten in format ``target``.

    Raises:
        LabelError: Naming what is malformed in ``text``.
    """
    if campaign:
        items, meta = read_campaign(text, source)
        return write_campaign(items, target, meta)
    return write_label_set(read_label_set(text, source), target)


def _refused(command: str, exc: Exception) -> int:
    print(f"pcail data {command}: error: {exc}", file=sys.stderr)
    return 2


def _export(args: argparse.Namespace) -> int:
    try:
        with _client(args) as http:
            text = export_labels(
                http, fmt=args.format, set_id=args.set, campaign_id=args.campaign
            )
    except (ServiceError, httpx.HTTPError) as exc:
        return _refused("labels-export", exc)
    Path(args.out).write_text(text)
    print(f"{args.out}: {len(text)} characters ({args.format})")
    return 0


def _import(args: argparse.Namespace) -> int:
    try:
        with _client(args) as http:
            made = import_labels(
                http,
                Path(args.file),
                dataset_id=args.dataset_id,
                name=args.name,
                fmt=args.format,
                campaign=args.campaign,
            )
    except (ServiceError, httpx.HTTPError, OSError) as exc:
        return _refused("labels-import", exc)
    kind = "campaign" if args.campaign else "label set"
    print(json.dumps({"made": kind, "id": made["id"], "name": made["name"]}))
    return 0


def _convert(args: argparse.Namespace) -> int:
    try:
        text = Path(args.src).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise LabelError(f"{args.src}: cannot read it ({exc})") from exc
    try:
        out = convert(text, args.source, args.to, campaign=args.campaign)
    except LabelError as exc:
        raise LabelError(f"{args.src}: {exc}") from exc
    Path(args.out).write_text(out)
    print(f"{args.out}: {args.source} -> {args.to}")
    return 0


def _service(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--url", default=os.environ.get("PCAIL_URL", "http://127.0.0.1:8000")
    )
    parser.add_argument("--token", default=os.environ.get("PCAIL_TOKEN"))


def register(sub: argparse._SubParsersAction) -> None:
    """Add the three commands to ``pcail data``'s subparsers."""
    exp = sub.add_parser(
        "labels-export", help="download a label set or campaign from the service"
    )
    which = exp.add_mutually_exclusive_group(required=True)
    which.add_argument("--set", type=int, help="label-set id")
    which.add_argument("--campaign", type=int, help="campaign id")
    exp.add_argument("--format", choices=FORMATS, default="json")
    exp.add_argument("--out", required=True, help="the file to write")
    _service(exp)
    exp.set_defaults(func=_export)

    imp = sub.add_parser(
        "labels-import", help="upload a label-set or campaign file to the service"
    )
    imp.add_argument("file")
    imp.add_argument("--dataset-id", type=int, required=True)
    imp.add_argument("--name", required=True, help="the new label set's name")
    imp.add_argument("--format", choices=FORMATS, default="json")
    imp.add_argument("--campaign", action="store_true", help="import a campaign")
    _service(imp)
    imp.set_defaults(func=_import)

    conv = sub.add_parser(
        "labels-convert", help="rewrite a label-set or campaign file in another format"
    )
    conv.add_argument("src")
    conv.add_argument("out")
    conv.add_argument("--from", dest="source", choices=FORMATS, required=True)
    conv.add_argument("--to", choices=FORMATS, required=True)
    conv.add_argument("--campaign", action="store_true", help="a campaign file")
    conv.set_defaults(func=_convert)
