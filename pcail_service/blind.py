"""What labelers may not see: the ground-truth quality of demonstrations.

Labelers label blind (docs/architecture.md, Trust boundaries). Every route that
shows a dataset, a trajectory or a demonstration's replay to a labeler
passes it through these functions; researchers and admins see everything.
Fields a labeler may not see are left out of the answer, not set to null.
Labelers also see no absolute server paths (dataset files, run configs).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from pcail_service.models import Role, User

HIDDEN_META = frozenset(
    {
        "demonstrator",
        "source",
        "quality",
        "noise",
        "policy",
        "confidence",
        "optimal",
        "return",
        "ret",
    }
)
"""Trajectory metadata keys that name or measure a demonstrator's quality
(a trajectory's return is the ground truth labelers judge)."""
HIDDEN_STATS = frozenset({"confidence_mean", "return_mean", "return_std"})
"""Dataset statistics computed from the ground-truth confidence or returns."""
HIDDEN_SERIES = frozenset({"rews"})
"""Per-step arrays of a trajectory that give its return away (true rewards)."""


def is_blind(user: User) -> bool:
    """Whether ``user`` must not see ground-truth quality (a labeler)."""
    return user.role == Role.labeler


def meta(values: Mapping[str, Any]) -> dict[str, Any]:
    """Trajectory metadata without the keys that reveal quality."""
    return {
        k: v
        for k, v in values.items()
        if k not in HIDDEN_META and not k.startswith(("confidence", "demonstrator"))
    }


def stats(values: dict[str, Any]) -> dict[str, Any]:
    """Dataset statistics without the ground-truth confidence."""
    return {k: v for k, v in values.items() if k not in HIDDEN_STATS}


def provenance(values: dict[str, Any]) -> dict[str, Any]:
    """Provenance reduced to where the file came from (no generator details)."""
    return {k: values[k] for k in ("env_id", "created_by") if k in values}


def series(values: Mapping[str, Any]) -> dict[str, Any]:
    """Per-step series without the true rewards (their sum is the return)."""
    return {k: v for k, v in values.items() if k not in HIDDEN_SERIES}


def is_server_path(value: Any) -> bool:
    """Whether ``value`` is an absolute path (POSIX or Windows) on the server."""
    return isinstance(value, str) and (
        value.startswith(("/", "\\"))
        or (len(value) > 2 and value[1:3] in (":\\", ":/"))
    )


def without_paths(values: Mapping[str, Any]) -> dict[str, Any]:
    """A config (nested) without the entries whose value is a server path."""
    return {
        k: without_paths(v) if isinstance(v, Mapping) else v
        for k, v in values.items()
        if not is_server_path(v)
    }
