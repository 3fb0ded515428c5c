"""``pcail data``: import, export, generate, inspect, label and fetch datasets.

Subcommands::

    pcail data import SRC --out OUT.npz [--env-id ID] [--format auto|minari]
    pcail data export SRC --format minari --id NAME [--minari-path DIR]
    pcail data generate NAME --out OUT.npz [--seed N] [--param KEY=VALUE ...]
    pcail data generate --list
    pcail data info PATH [--labels LABELS.json] [--env-id ID] [--json]
    pcail data label PATH --out LABELS.json [--fraction F] [--seed N]
                          [--segment-length L] [--threshold T | --soft]
                          [--no-stratified] [--env-id ID]
    pcail data fetch [--only GROUP ...] [--dest DIR] [--mirror URL] [--force]
    pcail data fetch --list

The main CLI calls :func:`register`; ``python -m pcail.cli.data`` runs
:func:`main` alone. Input errors print one line naming the file or flag and
exit with status 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from pcail.cli import labels_io
from pcail.data.dataset import DatasetError
from pcail.data.generators import GENERATORS, GeneratorEntry


def _fraction(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"must lie in [0, 1], got {value}")
    return value


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def _param(text: str) -> tuple[str, Any]:
    key, sep, raw = text.partition("=")
    if not sep or not key:
        raise argparse.ArgumentTypeError(f"expected KEY=VALUE, got {text!r}")
    try:
        return key, json.loads(raw)
    except json.JSONDecodeError:
        return key, raw


def _import(args: argparse.Namespace) -> int:
    if args.format == "minari":
        from pcail.data.minari_io import import_minari

        dataset = import_minari(
            args.src, datasets_path=args.minari_path, env_id=args.env_id
        )
    else:
        from pcail.data.loading import load_dataset

        dataset = load_dataset(args.src, env_id=args.env_id)
    path = dataset.save(args.out)
    print(
        f"{path}: {dataset.env_id}, {dataset.n_trajectories} trajectories, "
        f"{len(dataset)} transitions, hash {dataset.content_hash()[:16]}"
    )
    return 0


def _export(args: argparse.Namespace) -> int:
    from pcail.data.loading import load_dataset
    from pcail.data.minari_io import export_minari

    dataset = load_dataset(args.src, env_id=args.env_id)
    path = export_minari(
        dataset, args.id, datasets_path=args.minari_path, author=args.author
    )
    print(f"Minari dataset {args.id}: {dataset.n_trajectories} episodes in {path}")
    return 0


def _generate(args: argparse.Namespace) -> int:
    from pcail.data.generators import generate

    table: Mapping[str, GeneratorEntry] = args.generators
    if args.list:
        print("\n".join(sorted(table)))
        return 0
    if args.name is None or args.out is None:
        raise DatasetError("give a generator NAME and --out, or --list")
    dataset = generate(args.name, args.seed, table, **dict(args.param))
    path = dataset.save(args.out)
    print(
        f"{path}: {args.name} seed {args.seed}, {dataset.n_trajectories} "
        f"trajectories, {len(dataset)} transitions, "
        f"hash {dataset.content_hash()[:16]}"
    )
    return 0


def _info(args: argparse.Namespace) -> int:
    from pcail.data.label_sets import LabelSet
    from pcail.data.loading import load_dataset
    from pcail.data.stats import format_summary, summarize

    dataset = load_dataset(args.path, env_id=args.env_id)
    labels = LabelSet.load(args.labels) if args.labels else None
    summary = summarize(dataset, labels)
    if args.json:
        print(json.dumps(summary.to_dict(), indent=1))
    else:
        print(f"{args.path}\n{format_summary(summary)}")
    return 0


def _label(args: argparse.Namespace) -> int:
    import numpy as np

    from pcail.data.label_sets import LabelError, simulate_labels
    from pcail.data.loading import load_dataset

    dataset = load_dataset(args.path, env_id=args.env_id)
    try:
        labels = simulate_labels(
            dataset,
            args.fraction,
            rng=np.random.default_rng(args.seed),
            segment_length=args.segment_length,
            threshold=None if args.soft else args.threshold,
            stratified=args.stratified,
        )
    except LabelError as exc:
        raise LabelError(f"{args.path}: {exc}") from exc
    labels = dataclasses.replace(
        labels, meta={**labels.meta, "seed": args.seed, "dataset": str(args.path)}
    )
    path = labels.save(args.out)
    print(
        f"{path}: {len(labels)} segments, coverage {labels.coverage(dataset):.3f}, "
        f"hash {labels.content_hash()[:16]}"
    )
    return 0


def _fetch(args: argparse.Namespace) -> int:
    from pcail.data import fetch

    files = fetch.public_files(args.only)
    dest = args.dest or fetch.fetch_dir()
    if args.list:
        missing = set(fetch.missing_files(dest, files))
        for item in files:
            state = "missing" if item.path in missing else "present"
            print(f"{state:8s} {item.size:>9d}  {item.path}  {item.url}")
        return 0
    print(f"fetching {len(files)} public files into {dest}")
    fetch.fetch(
        files,
        dest,
        mirror=args.mirror,
        force=args.force,
        on_file=lambda done: print(f"{done.status:10s} {done.path}"),
    )
    print(f"all {len(files)} files present with their recorded SHA-256 in {dest}")
    if os.environ.get("PCAIL_PEER_DEMOS"):
        print(f"note: PCAIL_PEER_DEMOS is set; tests read {fetch.peer_demos_root()}")
    return 0


def register(
    subparsers: argparse._SubParsersAction,
    generators: Mapping[str, GeneratorEntry] | None = None,
) -> argparse.ArgumentParser:
    """Add the ``data`` command to a CLI's subparsers.

    Args:
        subparsers: The parent parser's ``add_subparsers()`` result.
        generators: Extra generators for ``data generate``, by name; they join
            (and may replace) the default registry.

    Returns:
        The ``data`` parser. Every subcommand sets ``func(args) -> int``.
    """
    data = subparsers.add_parser(
        "data", help="import, export, generate, inspect, label and fetch datasets"
    )
    sub = data.add_subparsers(dest="data_command", required=True)

    imp = sub.add_parser("import", help="convert a public file to a pcail .npz")
    imp.add_argument("src", help="a supported file, or a Minari id with --format")
    imp.add_argument("--out", required=True, help="the .npz dataset to write")
    imp.add_argument("--env-id", help="the task (checked against the file's)")
    imp.add_argument("--format", choices=("auto", "minari"), default="auto")
    imp.add_argument("--minari-path", help="Minari datasets root (minari format)")
    imp.set_defaults(func=_import)

    exp = sub.add_parser("export", help="write a dataset in another format")
    exp.add_argument("src", help="any file that pcail data import reads")
    exp.add_argument("--format", choices=("minari",), required=True)
    exp.add_argument("--id", required=True, help="Minari dataset id, name-v0")
    exp.add_argument("--minari-path", help="root (default $MINARI_DATASETS_PATH)")
    exp.add_argument("--env-id", help="the task (checked against the file's)")
    exp.add_argument("--author", help="recorded as the dataset's author")
    exp.set_defaults(func=_export)

    gen = sub.add_parser("generate", help="make a dataset with a generator")
    gen.add_argument("name", nargs="?", help="generator name (see --list)")
    gen.add_argument("--out", help="the .npz dataset to write")
    gen.add_argument("--seed", type=int, default=0)
    gen.add_argument(
        "--param",
        type=_param,
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="generator option (VALUE read as JSON where it parses)",
    )
    gen.add_argument("--list", action="store_true", help="list the generators")
    gen.set_defaults(func=_generate, generators={**GENERATORS, **(generators or {})})

    info = sub.add_parser("info", help="print a dataset's summary statistics")
    info.add_argument("path", help="any file that pcail data import reads")
    info.add_argument("--labels", help="a label-set JSON for coverage figures")
    info.add_argument("--env-id", help="the task (checked against the file's)")
    info.add_argument("--json", action="store_true", help="print JSON")
    info.set_defaults(func=_info)

    label = sub.add_parser("label", help="simulate labels from ground truth")
    label.add_argument("path", help="a dataset with ground-truth confidence")
    label.add_argument("--out", required=True, help="the label-set JSON to write")
    label.add_argument("--fraction", type=_fraction, default=0.2)
    label.add_argument("--seed", type=int, default=0)
    label.add_argument("--segment-length", type=_positive_int, default=20)
    label.add_argument(
        "--threshold",
        type=_fraction,
        default=0.9,
        help="share of the highest confidence from which a segment is optimal (1), "
        "else 0",
    )
    label.add_argument(
        "--soft", action="store_true", help="keep each segment's mean confidence"
    )
    label.add_argument(
        "--stratified",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="draw optimal and sub-optimal segments apart, each to --fraction "
        "(default; --no-stratified: one draw over all segments)",
    )
    label.add_argument("--env-id", help="the task (checked against the file's)")
    label.set_defaults(func=_label)

    fetch = sub.add_parser(
        "fetch",
        help="download the public datasets (2IWIL, PN-GAIL, UID, WGAIL), "
        "SHA-256 checked",
    )
    fetch.add_argument(
        "--only",
        nargs="+",
        default=[],
        metavar="GROUP",
        help="only these publishers' files (2iwil, pn-gail, uid, wgail)",
    )
    fetch.add_argument(
        "--dest",
        type=Path,
        help="folder to fill (default $PCAIL_DATA_HOME/peer-demos, "
        "PCAIL_DATA_HOME defaulting to ~/.cache/pcail)",
    )
    fetch.add_argument(
        "--mirror",
        help="base URL of a copy of the same tree (file:///... or http://...), "
        "read instead of the original URLs",
    )
    fetch.add_argument(
        "--force", action="store_true", help="download even intact files"
    )
    fetch.add_argument(
        "--list", action="store_true", help="list the files, present or missing"
    )
    fetch.set_defaults(func=_fetch)
    labels_io.register(sub)
    return data


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``pcail data`` alone; returns the exit status."""
    parser = argparse.ArgumentParser(prog="pcail")
    register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["data", *(sys.argv[1:] if argv is None else argv)])
    try:
        return int(args.func(args))
    except DatasetError as exc:
        print(f"pcail data {args.data_command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
