"""Label sets: segments of trajectories marked optimal (1) or sub-optimal (0).

A :class:`LabelSet` is a versioned list of non-overlapping :class:`Segment`
objects ``[t0, t1)`` of a dataset's trajectories. Human labels are 0 or 1;
simulated labels (:func:`simulate_labels`) may be soft, the mean ground-truth
confidence over the segment. Every change makes a new version, and a training
run records the label set it used by :meth:`LabelSet.content_hash`.

JSON layout (``LabelSet.save``)::

    {"format": "pcail-labels", "format_version": 1, "version": 3,
     "dataset_hash": "<Dataset.content_hash()>", "created_at": "...",
     "meta": {...},
     "segments": [{"traj": 0, "t0": 20, "t1": 40, "value": 1.0,
                   "labeler": "alice", "labeled_at": "2025-...Z"}, ...]}
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import hashlib
import itertools
import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from pcail.data.dataset import Dataset, DatasetError

FORMAT = "pcail-labels"
FORMAT_VERSION = 1
DEFAULT_SEGMENT_LENGTH = 20
"""Steps per simulated segment (rows of unstructured data are 1-step segments)."""
BINARY_THRESHOLD = 0.9
"""Share of the dataset's best ground-truth confidence from which a simulated
segment is optimal: ``mean c >= 0.9 max c``. The public files' optimal
demonstrators sit at 1.0 and their sub-optimal ones at 0.51 or below (PN-GAIL
Pendulum) or about 0 (2IWIL), so 0.9 separates them; a generated
progression's middle checkpoints fall on the sub-optimal side. The simulated
USV operators' skill tops out at 0.82, so an absolute 0.9 would label none of
them optimal; relative to the best it labels the best operators' episodes
(skill >= 0.74, 9 % of the transitions), as a labeler marking the best
driving would."""


class LabelError(DatasetError):
    """A label set that is malformed or does not fit its dataset."""


def utc_now() -> str:
    """The current time as an ISO 8601 UTC string."""
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds").replace("+00:00", "Z")


@dataclasses.dataclass(frozen=True)
class Segment:
    """Steps ``[t0, t1)`` of trajectory ``traj`` labeled with ``value``."""

    traj: int
    """Trajectory index in the dataset."""
    t0: int
    """First labeled step, counted from the trajectory's start."""
    t1: int
    """One past the last labeled step."""
    value: float
    """1 optimal, 0 sub-optimal; in between for soft (simulated) labels."""
    labeler: str = "unknown"
    """Who gave the label (a user name, or ``simulated``)."""
    labeled_at: str = dataclasses.field(default_factory=utc_now)
    """When the label was given (ISO 8601, UTC)."""

    def __post_init__(self) -> None:
        if self.traj < 0 or self.t0 < 0 or self.t1 <= self.t0:
            raise LabelError(
                f"segment traj={self.traj} [{self.t0}, {self.t1}): need traj >= 0 "
                "and 0 <= t0 < t1"
            )
        if not 0.0 <= self.value <= 1.0:
            raise LabelError(
                f"segment traj={self.traj} [{self.t0}, {self.t1}): value "
                f"{self.value} outside [0, 1]"
            )

    @property
    def length(self) -> int:
        return self.t1 - self.t0

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclasses.dataclass(frozen=True)
class LabelSet:
    """Versioned, non-overlapping segments labeling one dataset."""

    segments: tuple[Segment, ...] = ()
    """The labeled segments, sorted by trajectory and start."""
    dataset_hash: str | None = None
    """``content_hash()`` of the labeled dataset (None: not bound to one)."""
    version: int = 1
    """Incremented by every change (:meth:`add`, :meth:`remove`)."""
    created_at: str = dataclasses.field(default_factory=utc_now)
    """When version 1 was made."""
    meta: dict[str, Any] = dataclasses.field(default_factory=dict)
    """Free-form description (simulation parameters, labeling session...)."""

    def __post_init__(self) -> None:
        ordered = tuple(sorted(self.segments, key=lambda s: (s.traj, s.t0)))
        for before, after in itertools.pairwise(ordered):
            if before.traj == after.traj and after.t0 < before.t1:
                raise LabelError(
                    f"overlapping segments in trajectory {before.traj}: "
                    f"[{before.t0}, {before.t1}) and [{after.t0}, {after.t1})"
                )
        if self.version < 1:
            raise LabelError(f"version must be >= 1, got {self.version}")
        object.__setattr__(self, "segments", ordered)

    def __len__(self) -> int:
        return len(self.segments)

    # -- editing (each returns a new version) --------------------------------
    def add(self, segments: Iterable[Segment]) -> LabelSet:
        """A new version with ``segments`` added (overlaps are an error)."""
        return dataclasses.replace(
            self, segments=(*self.segments, *segments), version=self.version + 1
        )

    def remove(self, segments: Iterable[Segment]) -> LabelSet:
        """A new version without the given segments (matched by position)."""
        drop = {(s.traj, s.t0, s.t1) for s in segments}
        kept = tuple(s for s in self.segments if (s.traj, s.t0, s.t1) not in drop)
        if len(kept) == len(self.segments):
            raise LabelError("none of the segments to remove is in the label set")
        return dataclasses.replace(self, segments=kept, version=self.version + 1)

    # -- reading against a dataset ------------------------------------------
    def check(self, dataset: Dataset) -> None:
        """Raise :class:`LabelError` unless every segment fits ``dataset``."""
        if self.dataset_hash is not None and self.dataset_hash != (
            actual := dataset.content_hash()
        ):
            raise LabelError(
                f"label set is for dataset {self.dataset_hash[:12]}, "
                f"not {actual[:12]} ({dataset.env_id})"
            )
        lengths = dataset.episode_ends - dataset.episode_starts
        for seg in self.segments:
            if seg.traj >= dataset.n_trajectories:
                raise LabelError(
                    f"segment traj={seg.traj}: the dataset has "
                    f"{dataset.n_trajectories} trajectories"
                )
            if seg.t1 > lengths[seg.traj]:
                raise LabelError(
                    f"segment traj={seg.traj} [{seg.t0}, {seg.t1}) ends past the "
                    f"trajectory's {lengths[seg.traj]} steps"
                )

    def rows(self, dataset: Dataset) -> np.ndarray:
        """Dataset row index of every labeled step, shape (n_labeled,)."""
        self.check(dataset)
        starts = dataset.episode_starts
        parts = [starts[s.traj] + np.arange(s.t0, s.t1) for s in self.segments]
        return np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)

    def to_step_labels(self, dataset: Dataset) -> np.ndarray:
        """Per-row labels, shape (N,) float64, NaN where unlabeled."""
        self.check(dataset)
        labels = np.full(len(dataset), np.nan)
        starts = dataset.episode_starts
        for seg in self.segments:
            begin = starts[seg.traj]
            labels[begin + seg.t0 : begin + seg.t1] = seg.value
        return labels

    def coverage(self, dataset: Dataset) -> float:
        """Fraction of the dataset's transitions that carry a label."""
        self.check(dataset)
        return sum(s.length for s in self.segments) / max(len(dataset), 1)

    # -- identity and persistence -------------------------------------------
    def content_hash(self) -> str:
        """SHA-256 over the dataset hash and the segments (not timestamps)."""
        payload = [
            self.dataset_hash,
            [[s.traj, s.t0, s.t1, s.value, s.labeler] for s in self.segments],
        ]
        return hashlib.sha256(json.dumps(payload).encode()).hexdigest()

    def to_dict(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "format_version": FORMAT_VERSION,
            "version": self.version,
            "dataset_hash": self.dataset_hash,
            "created_at": self.created_at,
            "meta": self.meta,
            "segments": [s.to_dict() for s in self.segments],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> LabelSet:
        """Build from :meth:`to_dict` output, naming the first bad field."""
        if data.get("format") != FORMAT:
            raise LabelError(f"format: expected {FORMAT!r}, got {data.get('format')!r}")
        if data.get("format_version") != FORMAT_VERSION:
            raise LabelError(
                f"format_version: expected {FORMAT_VERSION}, "
                f"got {data.get('format_version')!r}"
            )
        segments = []
        for k, raw in enumerate(data.get("segments", [])):
            try:
                segments.append(Segment(**raw))
            except TypeError as exc:
                raise LabelError(f"segments[{k}]: {exc}") from exc
        return cls(
            segments=tuple(segments),
            dataset_hash=data.get("dataset_hash"),
            version=int(data.get("version", 1)),
            created_at=str(data.get("created_at", utc_now())),
            meta=dict(data.get("meta", {})),
        )

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(self.to_dict(), indent=1) + "\n")
        return path

    @classmethod
    def load(cls, path: str | Path) -> LabelSet:
        path = Path(path)
        try:
            data = json.loads(path.read_text())
        except FileNotFoundError as exc:
            raise LabelError(f"{path}: no such label file") from exc
        except (OSError, json.JSONDecodeError) as exc:
            raise LabelError(f"{path}: not a JSON label file ({exc})") from exc
        if not isinstance(data, dict):
            raise LabelError(f"{path}: a label file holds a JSON object")
        try:
            return cls.from_dict(data)
        except LabelError as exc:
            raise LabelError(f"{path}: {exc}") from exc


def simulate_labels(
    dataset: Dataset,
    fraction: float = 0.2,
    *,
    rng: np.random.Generator,
    segment_length: int = DEFAULT_SEGMENT_LENGTH,
    threshold: float | None = BINARY_THRESHOLD,
    stratified: bool = True,
) -> LabelSet:
    """Label a seeded random choice of whole segments from ground truth.

    Every trajectory is cut into consecutive segments of ``segment_length``
    steps (the last one shorter); segments are drawn without replacement
    until ``fraction`` of the transitions is covered, the last drawn one
    trimmed to hit the target exactly. Rows of unstructured data are
    one-step trajectories, so their segments are single rows. A segment is
    optimal (1) when the mean ground-truth confidence over its steps is at
    least ``threshold`` times the dataset's highest confidence (the
    threshold itself where that is 0), else sub-optimal (0): the binary
    labels of Eq. 5, as a labeler gives them. With ``threshold=None`` it
    keeps that mean (soft labels).

    ``stratified`` (the default) draws the optimal and the sub-optimal
    segments apart,
    each class to ``fraction`` of its own transitions (the class by
    ``threshold``, or by :data:`BINARY_THRESHOLD` for soft labels), so the
    labeled subset holds both whenever the data do. On a file of five
    200-step trajectories, one optimal (the PN-GAIL Pendulum file), the
    plain draw of 10 of its 50 segments holds no optimal one on seeds 1, 3
    and 4 of 0-4; the stratified one draws 2 optimal and 8 sub-optimal.

    Args:
        dataset: Demonstrations with a ``confidence`` array.
        fraction: Share of transitions to label, in [0, 1].
        rng: The random generator (the only source of randomness).
        segment_length: Steps per segment, >= 1.
        threshold: Share of the highest confidence from which a segment's
            mean is optimal, in (0, 1]; None keeps the mean itself.
        stratified: Draw each class to ``fraction`` of its transitions
            (the covered share can then differ from ``fraction`` by a
            rounding step per class); False: one draw over all segments.

    Returns:
        Version 1 of a label set bound to ``dataset`` by its content hash.

    Raises:
        LabelError: When the dataset has no ground-truth confidence or an
            argument is out of range.
    """
    if dataset.confidence is None:
        raise LabelError(
            f"cannot simulate labels: dataset ({dataset.env_id}, "
            f"{dataset.provenance.get('source', 'unknown source')}) has no "
            "ground-truth confidence"
        )
    if not 0.0 <= fraction <= 1.0:
        raise LabelError(f"fraction must lie in [0, 1], got {fraction}")
    if threshold is not None and not 0.0 < threshold <= 1.0:
        raise LabelError(f"threshold must lie in (0, 1], got {threshold}")
    if segment_length < 1:
        raise LabelError(f"segment_length must be >= 1, got {segment_length}")
    lengths = dataset.episode_ends - dataset.episode_starts
    trajs, offsets = [], []
    for traj, length in enumerate(lengths.tolist()):
        cuts = np.arange(0, length, segment_length)
        trajs.append(np.full(len(cuts), traj))
        offsets.append(cuts)
    seg_traj, seg_t0 = np.concatenate(trajs), np.concatenate(offsets)
    seg_t1 = np.minimum(seg_t0 + segment_length, lengths[seg_traj])
    begins = dataset.episode_starts[seg_traj]
    best = float(dataset.confidence.max())
    cut = (BINARY_THRESHOLD if threshold is None else threshold) * (best or 1.0)
    if stratified:
        total = np.concatenate([[0.0], np.cumsum(dataset.confidence, dtype=float)])
        mean = (total[begins + seg_t1] - total[begins + seg_t0]) / (seg_t1 - seg_t0)
        optimal = mean >= cut
        classes = [np.flatnonzero(optimal), np.flatnonzero(~optimal)]
    else:
        classes = [np.arange(len(seg_traj))]
    drawn: list[tuple[int, int, int]] = []
    for members in classes:
        order = members[rng.permutation(len(members))]
        drawn += _draw(order, seg_t0, seg_t1, fraction)
    now = utc_now()
    segments = []
    for k, t0, t1 in drawn:
        begin = begins[k]
        value = float(np.mean(dataset.confidence[begin + t0 : begin + t1]))
        if threshold is not None:
            value = float(value >= cut)
        segments.append(
            Segment(
                int(seg_traj[k]), t0, t1, min(max(value, 0.0), 1.0), "simulated", now
            )
        )
    return LabelSet(
        segments=tuple(segments),
        dataset_hash=dataset.content_hash(),
        created_at=now,
        meta={
            "simulated": True,
            "fraction": fraction,
            "segment_length": segment_length,
            "threshold": threshold,
            "stratified": stratified,
        },
    )


def _draw(
    order: np.ndarray, seg_t0: np.ndarray, seg_t1: np.ndarray, fraction: float
) -> list[tuple[int, int, int]]:
    """``(segment, t0, t1)`` of the segments taken in ``order`` until
    ``fraction`` of their transitions is covered, the last one trimmed."""
    sizes = seg_t1[order] - seg_t0[order]
    target = round(fraction * int(sizes.sum()))
    if not target:
        return []
    covered = np.cumsum(sizes)
    n_take = int(np.searchsorted(covered, target, side="left")) + 1
    out = []
    for rank, k in enumerate(order[:n_take]):
        t0, t1 = int(seg_t0[k]), int(seg_t1[k])
        if rank == n_take - 1:
            t1 -= int(covered[rank] - target)
        out.append((int(k), t0, t1))
    return out


def label_set_for(
    dataset: Dataset,
    *,
    label_file: str | Path | None,
    fraction: float,
    rng: np.random.Generator,
) -> LabelSet:
    """The label set of a run: ``label_file`` if given, else simulated.

    Args:
        dataset: The run's demonstrations.
        label_file: A label-set JSON file (checked against ``dataset``), or None.
        fraction: Share of transitions to simulate labels for without a file.
        rng: Random generator for the simulation.

    Raises:
        LabelError: When the file is unusable or labels cannot be simulated.
    """
    if label_file is None:
        return simulate_labels(dataset, fraction, rng=rng)
    labels = LabelSet.load(label_file)
    try:
        labels.check(dataset)
    except LabelError as exc:
        raise LabelError(f"{label_file}: {exc}") from exc
    return labels
