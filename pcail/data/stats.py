"""Summary statistics of a dataset (and its labels) and a printable table."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from pcail.data.dataset import Dataset
from pcail.data.label_sets import LabelSet

GROUP_KEYS = ("demonstrator", "operator")
"""``traj_meta`` keys that name who produced a trajectory, in order of preference."""
CONFIDENCE_BINS = (0.0, 0.2, 0.4, 0.6, 0.8, 1.0)


@dataclasses.dataclass(frozen=True)
class GroupStats:
    """Figures of the trajectories of one demonstrator (or of the whole set)."""

    name: str
    trajectories: int
    transitions: int
    mean_return: float | None
    """Mean return per trajectory; None without rewards or trajectories."""
    mean_confidence: float | None


@dataclasses.dataclass(frozen=True)
class DatasetSummary:
    """What ``pcail data info`` prints."""

    env_id: str
    source: str
    structured: bool
    trajectories: int
    transitions: int
    length_min: int
    length_mean: float
    length_max: int
    returns: tuple[float, ...] | None
    """Return of every trajectory (structured data with rewards only)."""
    groups: tuple[GroupStats, ...]
    """Per demonstrator, when ``traj_meta`` names them."""
    confidence_mean: float | None
    confidence_above_half: float | None
    """Share of transitions with confidence > 0.5."""
    confidence_histogram: tuple[int, ...] | None
    """Transitions per bin of :data:`CONFIDENCE_BINS`."""
    label_segments: int | None
    label_coverage: float | None
    label_optimal_share: float | None
    """Share of labeled transitions whose label is >= 0.5."""
    content_hash: str

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


def _returns(dataset: Dataset) -> np.ndarray | None:
    if dataset.rews is None or not dataset.structured:
        return None
    return np.add.reduceat(dataset.rews.astype(np.float64), dataset.episode_starts)


def _group_name(meta: dict[str, Any]) -> str | None:
    for key in GROUP_KEYS:
        if key in meta:
            return f"{key} {meta[key]}"
    return None


def _group(
    name: str, trajs: np.ndarray, dataset: Dataset, returns: np.ndarray | None
) -> GroupStats:
    rows = np.isin(dataset.traj_index, trajs)
    conf = dataset.confidence
    return GroupStats(
        name=name,
        trajectories=len(trajs),
        transitions=int(rows.sum()),
        mean_return=float(returns[trajs].mean()) if returns is not None else None,
        mean_confidence=float(conf[rows].mean()) if conf is not None else None,
    )


def summarize(dataset: Dataset, labels: LabelSet | None = None) -> DatasetSummary:
    """Compute the summary of a dataset and, optionally, its label set.

    Args:
        dataset: The demonstrations.
        labels: A label set for ``dataset`` (checked against it), or None.
    """
    lengths = dataset.episode_ends - dataset.episode_starts
    returns = _returns(dataset)
    names = [_group_name(meta) for meta in dataset.traj_meta]
    groups = []
    for name in dict.fromkeys(n for n in names if n is not None):
        trajs = np.array([k for k, n in enumerate(names) if n == name])
        groups.append(_group(name, trajs, dataset, returns))
    conf = dataset.confidence
    steps = labels.to_step_labels(dataset) if labels is not None else None
    labeled = steps[~np.isnan(steps)] if steps is not None else None
    return DatasetSummary(
        env_id=dataset.env_id,
        source=str(dataset.provenance.get("source", "unknown")),
        structured=dataset.structured,
        trajectories=dataset.n_trajectories,
        transitions=len(dataset),
        length_min=int(lengths.min()) if len(lengths) else 0,
        length_mean=float(lengths.mean()) if len(lengths) else 0.0,
        length_max=int(lengths.max()) if len(lengths) else 0,
        returns=tuple(returns.tolist()) if returns is not None else None,
        groups=tuple(groups),
        confidence_mean=float(conf.mean()) if conf is not None else None,
        confidence_above_half=float(np.mean(conf > 0.5)) if conf is not None else None,
        confidence_histogram=(
            tuple(np.histogram(conf, bins=CONFIDENCE_BINS)[0].tolist())
            if conf is not None
            else None
        ),
        label_segments=len(labels) if labels is not None else None,
        label_coverage=labels.coverage(dataset) if labels is not None else None,
        label_optimal_share=(
            float(np.mean(labeled >= 0.5))
            if labeled is not None and len(labeled)
            else None
        ),
        content_hash=dataset.content_hash(),
    )


def _num(value: float | None, digits: int = 1) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def format_summary(summary: DatasetSummary) -> str:
    """The summary as an aligned plain-text table."""
    rows: list[tuple[str, str]] = [
        ("environment", summary.env_id),
        ("source", summary.source),
        ("structured", "yes" if summary.structured else "no (state-action pairs)"),
        ("trajectories", str(summary.trajectories)),
        ("transitions", str(summary.transitions)),
        (
            "length min / mean / max",
            f"{summary.length_min} / {summary.length_mean:.1f} / {summary.length_max}",
        ),
    ]
    if summary.returns is not None:
        rets = np.asarray(summary.returns)
        rows.append(
            (
                "return mean / std / min / max",
                f"{rets.mean():.1f} / {rets.std():.1f} / {rets.min():.1f} / "
                f"{rets.max():.1f}",
            )
        )
    else:
        rows.append(("return", "- (no rewards)"))
    if summary.confidence_histogram is not None:
        edges = CONFIDENCE_BINS
        hist = ", ".join(
            f"[{lo:.1f},{hi:.1f}{']' if hi == edges[-1] else ')'}: {count}"
            for lo, hi, count in zip(
                edges[:-1], edges[1:], summary.confidence_histogram, strict=True
            )
        )
        rows += [
            ("confidence mean", _num(summary.confidence_mean, 3)),
            ("confidence > 0.5", _num(summary.confidence_above_half, 3)),
            ("confidence histogram", hist),
        ]
    else:
        rows.append(("confidence", "- (no ground truth)"))
    if summary.label_coverage is not None:
        rows += [
            ("label segments", str(summary.label_segments)),
            ("label coverage", _num(summary.label_coverage, 3)),
            ("labeled optimal share", _num(summary.label_optimal_share, 3)),
        ]
    rows.append(("content hash", summary.content_hash[:16]))
    width = max(len(key) for key, _ in rows)
    lines = [f"{key:<{width}}  {value}" for key, value in rows]
    if summary.groups:
        header = ("group", "trajs", "transitions", "mean return", "mean conf")
        table = [header] + [
            (
                g.name,
                str(g.trajectories),
                str(g.transitions),
                _num(g.mean_return),
                _num(g.mean_confidence, 3),
            )
            for g in summary.groups
        ]
        widths = [max(len(row[i]) for row in table) for i in range(len(header))]
        lines.append("")
        lines += [
            "  ".join(
                cell.ljust(w) if i == 0 else cell.rjust(w)
                for i, (cell, w) in enumerate(zip(row, widths, strict=True))
            )
            for row in table
        ]
    return "\n".join(lines)
