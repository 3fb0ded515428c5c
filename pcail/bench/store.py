"""The bench stores: a suite's folder (:class:`SuiteStore`: run folders, the
suite index, what is left to run) and ``pcail bench peer``'s cell records
(:class:`CellRecords`: one JSON file per cell), both written atomically.

Layout of ``<suite folder>`` (default ``runs/bench/<suite>``)::

    index.json                 {"suite": name, "runs": {run_id: entry}}
    runs/<run_id>/             one pcail.training.run folder per cell
                               (config.json, metrics.jsonl, result.json, ...);
                               once done, compacted: config.json, result.json,
                               run.log and metrics.jsonl.gz (REPORT_KEYS only,
                               6 significant digits, gzip)
    datasets/                  generated datasets, cached
    report.md, figures/        pcail bench report

A cell is *done* when its folder holds ``result.json`` of a run that was not
stopped and its ``config.json`` equals the cell's config (the dataset path
aside, so that moving the peer-demos folder does not void results, and the
tags aside, so that suites sharing a store share their common cells, and
the hyper-parameters the method does not read aside: ``comparable``) and,
where the result records it and the dataset is at hand (the runner's
plan; reports pass no dataset), its ``inputs_hash`` equals the hash of the
data and labels the cell would train on now (so a changed label rule or
regenerated dataset stales the cells it touches), and its ``method_version``
is the method's current one (``METHOD_VERSIONS``: a method whose code changed
without a config change stales its own cells). A cell
whose folder holds the same config but no final result was interrupted and
*resumes* from its checkpoint; anything else starts *fresh*. The index
records every cell's last outcome (``done``, ``failed`` with the error,
``unavailable`` with the reason); only the runner's main process writes it,
atomically.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import fcntl
import json
import os
from pathlib import Path
from typing import Any, Literal

from pcail.bench.suites import uses_labels
from pcail.config import METHOD_VERSIONS, NEVER_TERMINATES, PARAMS_USED, TrainConfig
from pcail.methods import METHOD_SPECS
from pcail.run_inputs import current_inputs_hash

State = Literal["done", "resume", "fresh"]

REPORT_KEYS = (
    "step",
    "time/timesteps",
    "time/wall_s",
    "rollout/return_mean",
    "gen/approx_kl",
    "gen/std",
    "disc/policy_median",
    "disc/labeled_optimal_median",
    "disc/labeled_suboptimal_median",
    "disc/accuracy",
    "disc/absorbing",
    "disc/absorbing_demo",
    "rollout/terminations",
    "schedule/alpha",
    "schedule/rho",
    "schedule/rbar",
    "schedule/return",
    "assess/promise_r2",
    "assess/promise_mean",
    "assess/conf_mean",
    "assess/target_mean",
    "assess/weight_ess",
)
"""Per-iteration keys a compacted run keeps (with every ``eval/*`` key and the
per-label-group ``assess/target_mean_*`` and ``assess/conf_mean_*``)."""
COMPACT = "metrics.jsonl.gz"
KEEP_FILES = ("config.json", "result.json", "run.log", COMPACT)


def _kept(key: str) -> bool:
    return (
        key in REPORT_KEYS
        or key.startswith("eval/")
        or key.startswith(("assess/target_mean_", "assess/conf_mean_"))
    )


def _round(value: Any) -> Any:
    return float(f"{value:.6g}") if isinstance(value, float) else value


def compact_run(folder: Path) -> None:
    """Shrink a finished run folder to what reports and resumes need (above)."""
    import gzip
    import shutil

    rows = read_run_metrics(folder)
    lines = "".join(
        json.dumps({k: _round(v) for k, v in row.items() if _kept(k)}) + "\n"
        for row in rows
    )
    tmp = folder / f"{COMPACT}.tmp"
    with gzip.open(tmp, "wt", compresslevel=9) as f:
        f.write(lines)
    tmp.replace(folder / COMPACT)
    for path in folder.iterdir():
        if path.name not in KEEP_FILES:
            shutil.rmtree(path) if path.is_dir() else path.unlink()


def read_run_metrics(folder: Path) -> list[dict[str, Any]]:
    """A run folder's metrics rows, from ``metrics.jsonl`` or its compacted copy."""
    import gzip

    plain, packed = folder / "metrics.jsonl", folder / COMPACT
    if plain.is_file():
        text = plain.read_text()
    elif packed.is_file():
        with gzip.open(packed, "rt") as f:
            text = f.read()
    else:
        return []
    return [json.loads(line) for line in text.splitlines() if line]


ADDED_FIELDS: dict[str, dict[str, Any]] = {
    "config": {"stratified_labels": False, "episode_ends": "zero"},
    "params": {"disc_grad_penalty": 0.0, "disc_entropy_bonus": 0.0},
    "ppo": {"norm_reward": True},
}
"""Fields added to a config group (``config``: the top level) after cells were
stored, with the value that gives the behaviour of the runs made before them
(a stored config without the field ran with it)."""


LABEL_FIELDS = (
    "label_fraction",
    "label_file",
    "label_threshold",
    "soft_labels",
    "stratified_labels",
)
"""Config fields that only a method reading labels depends on."""


def comparable(config: dict[str, Any]) -> dict[str, Any]:
    """A config as plain JSON data without its dataset path and tags (the suite's
    name is a tag: a cell that two suites share is done for both); for a method
    that reads no labels, without :data:`LABEL_FIELDS`; its ``params`` cut to
    the fields the method reads (``PARAMS_USED``), so that a new default of
    one method's hyper-parameter stales that method's cells only; on a task
    that never terminates, or for a method that never sees episode ends
    (BC), without ``episode_ends`` (both treatments are the same there);
    with the fields of :data:`ADDED_FIELDS` filled in where a stored one
    lacks them."""
    algo = str(config.get("algo"))
    dropped = {"dataset", "tags"}
    if not uses_labels(algo):
        dropped.update(LABEL_FIELDS)
    if config.get("env_id") in NEVER_TERMINATES or not _reads_episode_ends(algo):
        dropped.add("episode_ends")
    out = {k: v for k, v in json.loads(json.dumps(config)).items() if k not in dropped}
    for group, added in ADDED_FIELDS.items():
        if group == "config":
            out = {**{k: v for k, v in added.items() if k not in dropped}, **out}
        elif isinstance(out.get(group), dict):
            out[group] = {**added, **out[group]}
    if algo in PARAMS_USED and isinstance(out.get("params"), dict):
        used = PARAMS_USED[algo]
        out["params"] = {k: v for k, v in out["params"].items() if k in used}
    return out


def write_json(path: Path, data: Any, **dump: Any) -> None:
    """Write ``data`` as JSON to ``path`` atomically (a reader sees the old
    file or the new one, never half of it); ``dump`` goes to ``json.dumps``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".tmp{os.getpid()}")
    tmp.write_text(json.dumps(data, **dump))
    tmp.replace(path)


def read_json(path: Path) -> Any | None:
    """The JSON in ``path``, or None when it is missing or unreadable."""
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


class CellRecords:
    """One JSON record per cell, ``<root>/<cell id>.json``, where a cell id is
    a relative path (``pcail bench peer``: ``<task>/<side>/s<seed>``)."""

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)

    def path(self, cell_id: str) -> Path:
        """The file of one cell's record."""
        return self.root / f"{cell_id}.json"

    def read(self, cell_id: str) -> dict[str, Any] | None:
        """A cell's record, or None."""
        return read_json(self.path(cell_id))

    def write(self, cell_id: str, record: dict[str, Any]) -> None:
        """Store a cell's record (it gains ``"cell": cell_id`` first)."""
        write_json(self.path(cell_id), {"cell": cell_id, **record})

    def cell_ids(self, pattern: str) -> list[str]:
        """The ids of the stored records matching ``pattern`` (a glob of ids)."""
        found = sorted(self.root.glob(f"{pattern}.json"))
        return [p.relative_to(self.root).with_suffix("").as_posix() for p in found]


def _reads_episode_ends(algo: str) -> bool:
    """Whether ``algo``'s runs depend on ``episode_ends`` (unknown: they do)."""
    spec = METHOD_SPECS.get(algo)
    return spec is None or spec.reads_episode_ends


class SuiteStore:
    """Reads and writes one suite folder (see the module docstring)."""

    def __init__(self, root: str | Path, suite: str) -> None:
        self.root = Path(root)
        self.suite = suite
        self.index_path = self.root / "index.json"

    def run_dir(self, run_id: str) -> Path:
        """The folder of one cell."""
        return self.root / "runs" / run_id

    def state(self, run_id: str, config: TrainConfig) -> State:
        """Whether a cell is done, resumes from a checkpoint, or starts fresh."""
        folder = self.run_dir(run_id)
        try:
            stored = json.loads((folder / "config.json").read_text())
        except (OSError, ValueError):
            return "fresh"
        if comparable(stored) != comparable(config.to_dict()):
            return "fresh"
        result = self.result(run_id)
        if result is None or result.get("stopped", False):
            return "resume"
        if result.get("method_version", 1) != METHOD_VERSIONS.get(config.algo, 1):
            return "fresh"  # made by an earlier implementation of the method
        recorded = result.get("inputs_hash")  # cells stored before it: trusted
        at_hand = Path(config.dataset).is_file()  # reports pass no dataset
        if recorded is not None and at_hand and recorded != current_inputs_hash(config):
            return "fresh"
        return "done"

    def result(self, run_id: str) -> dict[str, Any] | None:
        """A cell's ``result.json``, or None."""
        return read_json(self.run_dir(run_id) / "result.json")

    def index(self) -> dict[str, dict[str, Any]]:
        """Every cell's last recorded outcome, by run id."""
        data = read_json(self.index_path)
        return dict(data.get("runs", {})) if isinstance(data, dict) else {}

    def record(self, run_id: str, status: str, **fields: Any) -> None:
        """Set a cell's outcome in the index (atomic rewrite, under a lock
        file so that two invocations on one store keep each other's entries)."""
        with self._index_lock():
            runs = self.index()
            runs[run_id] = {
                "status": status,
                "updated": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
                **fields,
            }
            write_json(
                self.index_path,
                {"suite": self.suite, "runs": runs},
                indent=1,
                sort_keys=True,
            )

    @contextlib.contextmanager
    def _index_lock(self):
        self.root.mkdir(parents=True, exist_ok=True)
        with (self.root / ".index.lock").open("a") as handle:
            fcntl.flock(handle, fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)
