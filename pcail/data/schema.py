"""The one schema for a user's own demonstrations, from files or from Python.

A demonstration set is per-step arrays of one length ``N``, in trajectory
order (docs/datasets.md, "Your own demonstrations"):

========================  ===================  =================================
field                     shape, type          meaning
========================  ===================  =================================
``obs``                   (N, obs_dim) float   the state the action was taken in
``acts``                  (N, act_dim) float   the action
``next_obs`` (optional)   (N, obs_dim) float   the state after the step (else
                                               the next row's, NaN at episode ends)
``terminated`` (opt.)     (N,) bool            the step reached a terminal state
``truncated`` (opt.)      (N,) bool            the episode was cut after the step
``episode_starts`` (opt.) (K,) int             first row of each episode (0 first,
                                               increasing): a cut before each
``rews`` (optional)       (N,) float           the true reward, for reports only
``confidence`` (opt.)     (N,) float in [0,1]  ground-truth quality (simulated
                                               labels and estimator scores)
``labels`` (optional)     (N,) float in [0,1]  1 optimal, 0 sub-optimal, NaN
                                               unlabeled (the label methods)
========================  ===================  =================================

An episode ends at every step that is ``terminated`` or ``truncated``, before
every entry of ``episode_starts``, and at the last row. Only ``terminated``
steps are terminal states for the methods (AIRL's and the absorbing states'
``dones``); a ``truncated`` step is a cut. Without any of the three the whole
set is one trajectory. Common other names are accepted (``observations``,
``actions``, ``next_observations``, ``terminals``/``dones``, ``timeouts``,
``rewards``).

:func:`from_arrays` builds a :class:`~pcail.data.dataset.Dataset` from such
arrays, :func:`from_trajectories` from trajectory objects (``imitation``'s
``Trajectory``: ``obs`` one longer than ``acts``, ``terminal``, optional
``rews``; or mappings with those keys), and :func:`read_arrays` reads them
from a ``.npz`` or HDF5 file. Every malformed input raises
:class:`~pcail.data.dataset.DatasetError` naming the field.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from pcail.data.dataset import Dataset, DatasetError, next_obs_from_order

FIELDS = (
    "obs",
    "acts",
    "next_obs",
    "terminated",
    "truncated",
    "episode_starts",
    "rews",
    "confidence",
    "labels",
)
"""The schema's field names, in its order."""

ALIASES: dict[str, str] = {
    "observations": "obs",
    "actions": "acts",
    "next_observations": "next_obs",
    "terminals": "terminated",
    "terminations": "terminated",
    "dones": "terminated",
    "timeouts": "truncated",
    "truncations": "truncated",
    "rewards": "rews",
}
"""Other names for the schema's fields, as other libraries write them."""


def _field(name: str, value: Any, n: int | None, ndim: int) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise DatasetError(f"{name}: not a numeric array ({exc})") from None
    if arr.ndim == 1 and ndim == 2:
        arr = arr[:, None]
    if arr.ndim != ndim:
        shape = "(N,)" if ndim == 1 else f"(N, {name}_dim)"
        raise DatasetError(f"{name}: expected shape {shape}, got {arr.shape}")
    if n is not None and len(arr) != n:
        raise DatasetError(f"{name}: has {len(arr)} rows, obs has {n}")
    return arr


def _finite(name: str, arr: np.ndarray) -> None:
    if not np.isfinite(arr).all():
        bad = int(np.argwhere(~np.isfinite(arr))[0][0])
        raise DatasetError(f"{name}: row {bad} is not finite")


def _in_unit(name: str, arr: np.ndarray, nan_ok: bool) -> None:
    values = arr[~np.isnan(arr)] if nan_ok else arr
    if not nan_ok:
        _finite(name, arr)
    if values.size and (values.min() < 0 or values.max() > 1):
        raise DatasetError(
            f"{name}: values must lie in [0, 1]"
            f"{' (NaN: unlabeled)' if nan_ok else ''}, got "
            f"[{values.min():g}, {values.max():g}]"
        )


def canonical(fields: Mapping[str, Any]) -> dict[str, Any]:
    """The mapping with aliases renamed; unknown names are an error."""
    out: dict[str, Any] = {}
    for key, value in fields.items():
        name = ALIASES.get(key, key)
        if name not in FIELDS:
            raise DatasetError(
                f"{key}: unknown field; the schema's fields are {', '.join(FIELDS)}"
                f" (also accepted: {', '.join(ALIASES)})"
            )
        if name in out:
            raise DatasetError(f"{key}: given twice (as {name} too)")
        out[name] = value
    for required in ("obs", "acts"):
        if required not in out:
            raise DatasetError(f"{required}: required field is missing")
    return out


def from_arrays(
    obs: Any,
    acts: Any,
    *,
    env_id: str,
    next_obs: Any = None,
    terminated: Any = None,
    truncated: Any = None,
    episode_starts: Any = None,
    rews: Any = None,
    confidence: Any = None,
    labels: Any = None,
    source: str = "arrays",
) -> Dataset:
    """A dataset from per-step arrays (see the module docstring for the schema).

    Args:
        obs: (N, obs_dim) states.
        acts: (N, act_dim) actions.
        env_id: The task the demonstrations are for.
        next_obs: (N, obs_dim) next states, or None.
        terminated: (N,) terminal-state flags, or None.
        truncated: (N,) cut-episode flags, or None.
        episode_starts: (K,) first row of each episode (0 first, strictly
            increasing below N), or None; the step before each is a cut.
        rews: (N,) true rewards, or None.
        confidence: (N,) ground-truth confidence in [0, 1], or None.
        labels: (N,) labels in [0, 1], NaN unlabeled, or None.
        source: Recorded in the dataset's provenance.

    Raises:
        DatasetError: Naming the field that is missing, mis-shaped, not
            finite or out of range.
    """
    obs_a = _field("obs", obs, None, 2)
    n = len(obs_a)
    if n == 0:
        raise DatasetError("obs: no rows; a demonstration set needs at least one step")
    _finite("obs", obs_a)
    acts_a = _field("acts", acts, n, 2)
    _finite("acts", acts_a)
    ends = np.zeros(n, dtype=bool)
    flags: dict[str, np.ndarray] = {}
    for name, value in (("terminated", terminated), ("truncated", truncated)):
        if value is None:
            continue
        arr = np.asarray(value)
        if arr.shape != (n,):
            raise DatasetError(f"{name}: expected shape ({n},), got {arr.shape}")
        if arr.dtype != bool and not np.isin(arr, (0, 1)).all():
            raise DatasetError(f"{name}: must be true/false (or 0/1) per step")
        flags[name] = arr.astype(bool)
        ends |= flags[name]
    if episode_starts is not None:
        given = np.asarray(episode_starts)
        if given.ndim != 1 or given.dtype.kind not in "iu" or not len(given):
            raise DatasetError("episode_starts: expected a 1-D integer array")
        if given[0] != 0 or np.any(np.diff(given) <= 0) or given[-1] >= n:
            raise DatasetError(
                f"episode_starts: must begin with 0 and increase below {n}"
            )
        ends[given[1:] - 1] = True
    ends[-1] = True
    starts = np.concatenate([[0], np.flatnonzero(ends[:-1]) + 1]).astype(np.int64)
    optional: dict[str, Any] = {}
    if next_obs is not None:
        nxt = _field("next_obs", next_obs, n, 2)
        if nxt.shape[1] != obs_a.shape[1]:
            raise DatasetError(
                f"next_obs: width {nxt.shape[1]}, obs has {obs_a.shape[1]}"
            )
        optional["next_obs"] = nxt.astype(np.float32)
    else:
        optional["next_obs"] = next_obs_from_order(obs_a.astype(np.float32), starts)
    if rews is not None:
        rew_a = _field("rews", rews, n, 1)
        _finite("rews", rew_a)
        optional["rews"] = rew_a
    if confidence is not None:
        conf = _field("confidence", confidence, n, 1)
        _in_unit("confidence", conf, nan_ok=False)
        optional["confidence"] = conf.astype(np.float32)
    if labels is not None:
        lab = _field("labels", labels, n, 1)
        _in_unit("labels", lab, nan_ok=True)
        optional["labels"] = lab.astype(np.float32)
    return Dataset(
        obs=obs_a.astype(np.float32),
        acts=acts_a.astype(np.float32),
        episode_starts=starts,
        env_id=env_id,
        terminals=flags.get("terminated", np.zeros(n, dtype=bool)),
        provenance={"source": source, "env_id": env_id, "schema": "pcail-demos"},
        **optional,
    )


def _get(traj: Any, name: str) -> Any:
    if isinstance(traj, Mapping):
        return traj.get(name)
    return getattr(traj, name, None)


def from_trajectories(
    trajectories: Iterable[Any], *, env_id: str, source: str = "trajectories"
) -> Dataset:
    """A dataset from trajectory objects.

    Each trajectory has ``obs`` (T + 1, obs_dim: every state, the last one
    after the final action), ``acts`` (T, act_dim), ``terminal`` (True when
    the last state is terminal, False when the episode was cut) and
    optionally ``rews`` (T,), ``confidence`` and ``labels`` (T,): the fields
    of ``imitation``'s ``Trajectory`` / ``TrajectoryWithRew``, as attributes
    or mapping keys.

    Raises:
        DatasetError: Naming the trajectory and the field at fault.
    """
    parts: dict[str, list[np.ndarray]] = {k: [] for k in FIELDS}
    count = 0
    for i, traj in enumerate(trajectories):
        count += 1
        where = f"trajectory {i}"
        obs = _get(traj, "obs")
        acts = _get(traj, "acts")
        if obs is None or acts is None:
            missing = "obs" if obs is None else "acts"
            raise DatasetError(f"{where}: {missing}: required field is missing")
        obs_a = _field(f"{where}: obs", obs, None, 2)
        acts_a = _field(f"{where}: acts", acts, None, 2)
        steps = len(acts_a)
        if steps == 0 or len(obs_a) != steps + 1:
            raise DatasetError(
                f"{where}: obs must have one row more than acts (the final "
                f"state), got {len(obs_a)} and {steps}"
            )
        terminal = bool(_get(traj, "terminal") or False)
        parts["obs"].append(obs_a[:-1])
        parts["next_obs"].append(obs_a[1:])
        parts["acts"].append(acts_a)
        done = np.zeros(steps, dtype=bool)
        cut = np.zeros(steps, dtype=bool)
        (done if terminal else cut)[-1] = True
        parts["terminated"].append(done)
        parts["truncated"].append(cut)
        for name in ("rews", "confidence", "labels"):
            value = _get(traj, name)
            if value is not None:
                parts[name].append(_field(f"{where}: {name}", value, steps, 1))
    if count == 0:
        raise DatasetError("trajectories: none given")
    arrays: dict[str, Any] = {}
    for name, values in parts.items():
        if not values:
            continue
        if len(values) != count:
            raise DatasetError(
                f"{name}: given for {len(values)} of {count} trajectories; give it "
                "for every trajectory or none"
            )
        arrays[name] = np.concatenate(values)
    return from_arrays(env_id=env_id, source=source, **arrays)


def read_arrays(path: Path) -> dict[str, np.ndarray] | None:
    """The schema's fields of a ``.npz`` or HDF5 file, or None when the file
    holds no ``obs``/``observations`` field at its top level (another format)."""
    suffix = path.suffix.lower()
    if suffix == ".npz":
        with np.load(path, allow_pickle=False) as npz:
            names = list(npz.files)
            if "meta" in names or not ({"obs", "observations"} & set(names)):
                return None
            return {k: npz[k] for k in names}
    import h5py

    with h5py.File(path, "r") as fh:
        names = [k for k in fh if isinstance(fh[k], h5py.Dataset)]
        if not ({"obs", "observations"} & set(names)):
            return None
        return {k: fh[k][()] for k in names}


def load_file(path: Path, env_id: str | None) -> Dataset | None:
    """A schema file as a dataset (None when it is in another format).

    Raises:
        DatasetError: When the file is in the schema but malformed, or no
            task is known for it.
    """
    arrays = read_arrays(path)
    if arrays is None:
        return None
    env_arr = arrays.pop("env_id", None)
    recorded = str(env_arr) if env_arr is not None else None
    if env_id is None and recorded is None:
        raise DatasetError(
            f"{path}: env_id: the file names no task; pass env_id (--env-id)"
        )
    if env_id is not None and recorded is not None and env_id != recorded:
        raise DatasetError(f"{path}: env_id: the file holds {recorded} data")
    try:
        return from_arrays(
            env_id=str(env_id or recorded), source=str(path), **canonical(arrays)
        )
    except DatasetError as exc:
        raise DatasetError(f"{path}: {exc}") from None
