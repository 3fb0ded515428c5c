"""What labelers may not see: the ground-truth quality of demonstrations.

Labelers label blind (docs/architecture.md, Trust boundaries). Every route that
shows a dataset, a trajectory or a demonstration's replay to a labeler
passes it through these functions; researchers and admins see everything.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from backend.models import Role, User

HIDDEN_META = frozenset(
    {"demonstrator", "source", "quality", "noise", "policy", "confidence", "optimal"}
)
"""Trajectory metadata keys that name or measure a demonstrator's quality."""
HIDDEN_STATS = frozenset({"confidence_mean"})
"""Dataset statistics computed from the ground-truth confidence."""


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
