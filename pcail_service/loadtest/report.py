"""``report.md`` of the service benchmark from its JSON results (one per label)."""

from __future__ import annotations

import json
from pathlib import Path

ORDER = ("before", "after")
"""Labels shown first, in this order; any others follow by name."""


def _labels(folder: Path) -> list[dict]:
    found = {p.stem: json.loads(p.read_text()) for p in folder.glob("*.json")}
    names = [n for n in ORDER if n in found] + sorted(set(found) - set(ORDER))
    return [found[n] for n in names]


def _table(result: dict) -> list[str]:
    lines = [
        "| scenario | request | n | errors | req/s | p50 ms | p95 ms | p99 ms "
        "| server CPU % | server MB | load avg |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, sc in result["scenarios"].items():
        cpu = sc.get("cpu_percent")
        mb = sc.get("peak_mb")
        server = (
            f"{cpu:.0f} | {mb:.0f}" if cpu is not None and mb is not None else " | "
        )
        for request, r in sc["rows"].items():
            if request.startswith("_"):
                continue
            lines.append(
                f"| {name} | {request} | {r['requests']} | {r['failures']} "
                f"| {r['rps']:.1f} | {r['p50']:.0f} | {r['p95']:.0f} | {r['p99']:.0f} "
                f"| {server} | {sc['load']:.1f} |"
            )
        for failure in sc["rows"].get("_failures", []):
            if failure.startswith("locust recorded nothing"):
                failure = "no request completed within the run time (+10 s)"
            failure = failure.replace("|", "/").replace("\n", " ")
            lines.append(f"| {name} | error: {failure} | | | | | | | | | |")
    return lines


def _beside(result: dict) -> list[str]:
    lines = []
    for name, sc in result["scenarios"].items():
        b = sc.get("beside")
        if not b:
            continue
        if "iterations" in b:
            lines.append(
                f"- {name}: {b['runs']} runs wrote {b['iterations']} iterations "
                f"({b['points']:,} points) in {b['seconds']:.0f} s, one "
                f"transaction each, p99 {b['write_p99_ms']:.0f} ms."
            )
        else:
            refused = "; ".join(b.get("refused", [])[:1])
            lines.append(
                f"- {name}: {b['open']} of {b['asked']} streams open "
                f"({b['refused_count']} refused{': ' + refused if refused else ''}), "
                f"{b['events']} events received."
            )
    return lines


def write(folder: Path) -> Path:
    """Rewrite ``folder/report.md`` from the JSON results in ``folder``."""
    labels = _labels(folder)
    lines = [
        "# The run service under a lab's load (`pcail bench service`)",
        "",
        "Written by `pcail bench service` (pcail_service/loadtest/) from the JSON "
        "files beside it. Lab: 10 researchers, 1,000 runs (20 running), 200 with 500 "
        "iterations of 12 metric keys, two label sets per dataset, five recorded "
        "episodes per run with series. Load: locust headless on 127.0.0.1, each "
        "client pausing 0.5-1.5 x the wait between its tasks; a task is one "
        "page's requests (`PAGE` rows time them together). Server CPU is the API "
        "processes' CPU time over the scenario's wall time (100 % = one core), "
        "memory the peak of their summed resident sets.",
        "",
    ]
    for run in labels:
        lines += [
            f"## {run['label']} ({run['when']})",
            "",
            f"{run['users']} clients, {run['seconds']} s per scenario, at most "
            f"{run['max_tasks']} tasks per client, wait {run['wait_s']} s, "
            + _start(run)
            + "; "
            f"{run['cpus']} cores shared with other work: load average "
            f"{run['load_start']:.1f} at the start, {run['load_end']:.1f} at the end.",
            "",
        ]
        for result in run["results"]:
            procs = {sc.get("processes") for sc in result["scenarios"].values()} - {
                None
            }
            lines += [
                f"### {result['database']}"
                + (
                    f" (API processes: {', '.join(map(str, sorted(procs)))})"
                    if procs
                    else ""
                ),
                "",
                *_table(result),
                "",
                *_beside(result),
            ]
            if result.get("ingest"):
                lines += [
                    "",
                    "Metric ingestion (one writer, "
                    "`pcail_service.metrics.write_points`, 40 keys a step, one "
                    "transaction per batch, "
                    + _links(result["ingest"])
                    + ", into the lab's database while the API idles):",
                    "",
                    *_ingest_table(result["ingest"]),
                ]
            lines.append("")
    path = folder / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def _ingest_table(ingest: list[dict]) -> list[str]:
    """Points/s per batch size: one pass, or the median of several with
    the slowest and fastest pass."""
    if not any("passes" in row for row in ingest):
        return [
            "| points per transaction | points | points/s |",
            "|---|---|---|",
            *(
                f"| {i['batch']:,} | {i['points']:,} | {i['points_per_s']:,.0f} |"
                for i in ingest
            ),
        ]
    lines = [
        "| points per transaction | points a pass | passes | points/s (median) "
        "| slowest - fastest pass |",
        "|---|---|---|---|---|",
    ]
    for i in ingest:
        passes = i.get("passes", [i["points_per_s"]])
        lines.append(
            f"| {i['batch']:,} | {i['points']:,} | {len(passes)} "
            f"| {i['points_per_s']:,.0f} | {min(passes):,.0f} - {max(passes):,.0f} |"
        )
    return lines


def _links(ingest: list[dict]) -> str:
    """How the measured writer linked the keys to the run."""
    if all(row.get("links") == "first batch" for row in ingest):
        return "the keys linked with the first batch, as the worker's reporter does"
    return "the keys linked with every batch"


def _start(run: dict) -> str:
    """How the clients started, and whether the start was counted."""
    rate = run.get("spawn_rate")
    if rate is None:
        return "every client started at once and counted from its first request"
    return f"clients started {rate:g} a second, counted once all had started"
