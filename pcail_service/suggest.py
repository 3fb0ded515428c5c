"""Which trajectory to label next: where the current confidence estimate is least sure.

The estimate is a kernel-weighted vote of the labels given
so far, computed with numpy from the stored dataset and label set (nothing
is trained in the request):

1. Every step is a point ``z = (obs, act)``, standardised per dimension over
   the dataset and divided by ``sqrt(dim)`` (so a distance of 1 is one
   standard deviation on every dimension, in root mean square).
2. Every labeled step ``i`` votes for an unlabeled step with the weight
   ``w_i = exp(-|z - z_i|^2 / (2 h^2))``; the unlabeled step's confidence
   estimate is the posterior mean of a Beta(1, 1) prior after those soft
   counts::

       c = (1 + sum_i w_i y_i) / (2 + sum_i w_i)

   so a step far from every label stays at 0.5, and one near consistent
   labels moves toward them.
3. Its uncertainty is the binary entropy ``H(c)`` in bits (1 at 0.5, 0 at 0
   or 1); a labeled step's is 0.
4. A trajectory's uncertainty is the mean over its steps; the suggestion is
   the most uncertain trajectory (ties: fewer labeled steps, then the lower
   index). With no labels every step is at 0.5 and the first trajectory
   comes first; a fully labeled trajectory is never suggested.

Ground-truth ``confidence`` in the file is never read: it exists to simulate
labels, not to guide labelers. On large sets the work is bounded: at most
:data:`MAX_REFS` labeled and :data:`MAX_QUERIES` unlabeled steps, taken
every k-th, are used, and a trajectory's mean is over its sampled steps
(trajectories shorter than the stride compete only when one of their steps
is sampled). Results are cached per dataset and set of live segments.
"""

from __future__ import annotations

import dataclasses
from collections import OrderedDict
from collections.abc import Hashable

import numpy as np

from pcail.data import Dataset

BANDWIDTH = 0.25
"""Kernel width ``h``, in standardised root-mean-square units."""
MAX_REFS = 1000
MAX_QUERIES = 5000
_CHUNK = 1024
_CACHE_SIZE = 32


@dataclasses.dataclass(frozen=True)
class TrajectoryScore:
    """How unsure the estimate is about one trajectory."""

    trajectory: int
    length: int
    labeled: int
    """Labeled steps."""
    uncertainty: float
    """Mean binary entropy (bits) of the estimate over its steps, 0 where labeled."""
    estimate: float | None
    """Mean estimated confidence of its unlabeled sampled steps (None: none)."""


_CACHE: OrderedDict[Hashable, list[TrajectoryScore]] = OrderedDict()


def _every(idx: np.ndarray, limit: int) -> np.ndarray:
    return idx[:: max(1, -(-len(idx) // limit))]


def _entropy(p: np.ndarray) -> np.ndarray:
    q = np.clip(p, 1e-12, 1 - 1e-12)
    return -(q * np.log2(q) + (1 - q) * np.log2(1 - q))


def estimate(points: np.ndarray, refs: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Confidence estimate (step 2 of the module docstring) of every row of ``points``.

    Args:
        points: Standardised query points, shape (n, d).
        refs: Standardised labeled points, shape (m, d).
        values: Their labels in [0, 1], shape (m,).
    """
    out = np.full(len(points), 0.5)
    if len(refs) == 0:
        return out
    refs32 = refs.astype(np.float32)
    ref_sq = (refs32**2).sum(1)
    votes = values.astype(np.float32)
    for lo in range(0, len(points), _CHUNK):
        chunk = points[lo : lo + _CHUNK].astype(np.float32)
        d2 = (chunk**2).sum(1)[:, None] + ref_sq[None, :] - 2 * chunk @ refs32.T
        w = np.exp(-np.maximum(d2, 0) / (2 * BANDWIDTH**2))
        out[lo : lo + len(chunk)] = (1 + w @ votes) / (2 + w.sum(1))
    return out


def rank(data: Dataset, step_labels: np.ndarray) -> list[TrajectoryScore]:
    """Every trajectory's score, most uncertain first (the module's rule).

    Args:
        data: The demonstrations.
        step_labels: Per-row labels, shape (N,), NaN where unlabeled.
    """
    x = np.concatenate(
        [data.obs.reshape(len(data), -1), data.acts.reshape(len(data), -1)], 1
    ).astype(np.float64)
    z = (x - x.mean(0)) / np.maximum(x.std(0), 1e-6) / np.sqrt(x.shape[1])
    labeled = ~np.isnan(step_labels)
    refs = _every(np.flatnonzero(labeled), MAX_REFS)
    queries = _every(np.flatnonzero(~labeled), MAX_QUERIES)
    conf = estimate(z[queries], z[refs], step_labels[refs])
    traj = data.traj_index
    n = data.n_trajectories
    lengths = data.episode_ends - data.episode_starts
    n_labeled = np.bincount(traj[labeled], minlength=n)
    sampled = np.bincount(traj[queries], minlength=n)
    entropy_sum = np.bincount(traj[queries], weights=_entropy(conf), minlength=n)
    conf_sum = np.bincount(traj[queries], weights=conf, minlength=n)
    has = sampled > 0
    unlabeled_share = (lengths - n_labeled) / np.maximum(lengths, 1)
    score = np.where(has, entropy_sum / np.maximum(sampled, 1), 0.0) * unlabeled_share
    order = np.lexsort((np.arange(n), n_labeled, -score))
    return [
        TrajectoryScore(
            trajectory=int(k),
            length=int(lengths[k]),
            labeled=int(n_labeled[k]),
            uncertainty=float(score[k]),
            estimate=float(conf_sum[k] / sampled[k]) if has[k] else None,
        )
        for k in order
        if has[k]
    ]


def cached_rank(
    key: Hashable, data: Dataset, step_labels: np.ndarray
) -> list[TrajectoryScore]:
    """:func:`rank`, remembered under ``key`` (a dataset and its live segments)."""
    if key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key]
    result = rank(data, step_labels)
    _CACHE[key] = result
    if len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return result
