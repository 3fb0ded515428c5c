"""Per-cell statistics over seeds: mean, std, IQM and its bootstrap CI (rliable).

For the scores ``x_1..x_n`` of one (dataset, method, label fraction) cell:

- ``mean = (1/n) sum x_i``; ``std`` the sample standard deviation
  ``sqrt(sum (x_i - mean)^2 / (n - 1))`` (0 for one seed);
- ``iqm`` the interquartile mean: the mean of the scores left after cutting
  ``floor(0.25 n)`` from each end of the sorted list (``scipy.stats.trim_mean``
  with 0.25, rliable's ``aggregate_iqm``); for n < 4 nothing is cut;
- ``ci``: the 95 % percentile interval of the IQM over ``reps`` bootstrap
  resamples of the seeds (rliable's stratified bootstrap, one stratum).
  A single seed has no interval (``None``): resampling one score can only
  return that score, which says nothing about how firm it is. Two seeds
  have one, but it is just the span of the two scores, so a comparison is
  called firm (:meth:`CellStats.clearly_above`) only from ``FIRM_SEEDS``.

Across tasks (:func:`aggregate_iqm`), rliable's aggregate: the IQM of every
run's normalised score on every task pooled, with the 95 % interval of a
stratified bootstrap (seeds resampled within each task).
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Sequence

import numpy as np

CI_REPS = 2000
"""Bootstrap resamples per interval."""
FIRM_SEEDS = 3
"""Seeds each cell needs before intervals lying apart count as firm."""


@dataclasses.dataclass(frozen=True)
class CellStats:
    """Statistics of one cell's scores (see the module docstring)."""

    n: int
    mean: float
    std: float
    iqm: float
    ci: tuple[float, float] | None

    def clearly_above(self, other: CellStats) -> bool:
        """Whether this IQM interval lies wholly above ``other``'s, both cells
        having at least ``FIRM_SEEDS`` seeds."""
        return (
            min(self.n, other.n) >= FIRM_SEEDS
            and self.ci is not None
            and other.ci is not None
            and self.ci[0] > other.ci[1]
        )


def iqm(values: Sequence[float]) -> float:
    """The interquartile mean (rliable's ``aggregate_iqm``)."""
    from rliable import metrics

    return float(metrics.aggregate_iqm(np.asarray(values, dtype=float)))


def iqm_ci(
    values: Sequence[float], reps: int = CI_REPS, seed: int = 0
) -> tuple[float, float] | None:
    """95 % bootstrap percentile interval of the IQM over seeds (rliable).

    Returns:
        (low, high), or None for a single seed.
    """
    scores = np.asarray(values, dtype=float)
    if len(scores) < 2:
        return None
    (_, low, high) = aggregate_iqm({"cell": scores[:, None]}, reps, seed)["cell"]
    return low, high


def aggregate_iqm(
    scores: dict[str, np.ndarray], reps: int = CI_REPS, seed: int = 0
) -> dict[str, tuple[float, float, float]]:
    """rliable's IQM and its 95 % stratified-bootstrap interval per method.

    Args:
        scores: method -> array (runs, tasks).

    Returns:
        method -> (iqm, low, high).
    """
    from rliable import library, metrics

    # rliable's StratifiedBootstrap draws its resamples from numpy's global
    # generator whatever random_state says: seed that one for the call only,
    # so a report rewritten from the same cells gives the same intervals
    outside = np.random.get_state()
    np.random.seed(seed)
    try:
        with warnings.catch_warnings():  # arch's notice about random_state
            warnings.simplefilter("ignore", FutureWarning)
            points, intervals = library.get_interval_estimates(
                scores,
                lambda s: np.array([metrics.aggregate_iqm(s)]),
                reps=reps,
                random_state=np.random.RandomState(seed),
            )
    finally:
        np.random.set_state(outside)
    return {
        m: (float(points[m][0]), float(intervals[m][0, 0]), float(intervals[m][1, 0]))
        for m in scores
    }


def cell_stats(values: Sequence[float], reps: int = CI_REPS) -> CellStats:
    """Mean, std, IQM and IQM interval of one cell's scores.

    Raises:
        ValueError: When there are no scores.
    """
    scores = [float(v) for v in values]
    if not scores:
        raise ValueError("cell_stats: no scores")
    mean = sum(scores) / len(scores)
    std = (
        math.sqrt(sum((x - mean) ** 2 for x in scores) / (len(scores) - 1))
        if len(scores) > 1
        else 0.0
    )
    return CellStats(len(scores), mean, std, iqm(scores), iqm_ci(scores, reps))
