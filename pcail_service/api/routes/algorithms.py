"""Training methods and the config fields a launch form can set."""

from __future__ import annotations

import dataclasses
import typing
from functools import lru_cache

from fastapi import APIRouter, HTTPException, status

from pcail.config import AlgoParams, PPOParams, TrainConfig
from pcail.methods import METHOD_SPECS
from pcail.params import UNBOUNDED_BELOW, bounds_of, field_docs
from pcail_service.deps import Labeler
from pcail_service.schemas.meta import AlgorithmPublic, ConfigField

router = APIRouter(prefix="/algorithms", tags=["algorithms"])

_GROUPS: tuple[tuple[str, type], ...] = (
    ("config", TrainConfig),
    ("ppo", PPOParams),
    ("params", AlgoParams),
)


def _type_name(hint: typing.Any) -> str:
    text = getattr(hint, "__name__", None) or str(hint)
    return text.replace("typing.", "")


def _constraints(
    field: dataclasses.Field[typing.Any], hint: typing.Any
) -> dict[str, typing.Any]:
    """Choices, nullability and the numeric range of one field."""
    args = typing.get_args(hint)
    out: dict[str, typing.Any] = {"nullable": type(None) in args}
    if typing.get_origin(hint) is typing.Literal:
        out["choices"] = [str(a) for a in args]
    elif hint in (int, float) or (out["nullable"] and set(args) & {int, float}):
        bounds = bounds_of(field) or UNBOUNDED_BELOW
        out.update(
            minimum=bounds.low,
            maximum=bounds.high,
            exclusive_minimum=bounds.low is not None and bounds.low_open,
        )
    return out


@lru_cache
def config_fields() -> list[ConfigField]:
    """Every field of TrainConfig and its nested parameter groups, documented."""
    out = []
    for group, cls in _GROUPS:
        docs = field_docs(cls)
        hints = typing.get_type_hints(cls)
        for field in dataclasses.fields(cls):
            if field.name in ("ppo", "params"):
                continue
            required = False
            if field.default is not dataclasses.MISSING:
                default = field.default
            elif field.default_factory is not dataclasses.MISSING:
                default = field.default_factory()
            else:
                default, required = None, True
            out.append(
                ConfigField(
                    name=field.name if group == "config" else f"{group}.{field.name}",
                    group=group,
                    type=_type_name(hints[field.name]),
                    default=list(default) if isinstance(default, tuple) else default,
                    doc=docs.get(field.name, ""),
                    required=required,
                    **_constraints(field, hints[field.name]),
                )
            )
    return out


def method_fields(algo: str) -> list[ConfigField]:
    """The run and PPO fields, and of ``params`` only what ``algo`` reads."""
    used = {f"params.{name}" for name in METHOD_SPECS[algo].params}
    return [f for f in config_fields() if f.group != "params" or f.name in used]


@router.get("", response_model=list[AlgorithmPublic])
def list_algorithms(_: Labeler) -> list[AlgorithmPublic]:
    """Every method with the config fields of its launch form."""
    return [_public(a) for a in METHOD_SPECS]


def _public(name: str) -> AlgorithmPublic:
    spec = METHOD_SPECS[name]
    return AlgorithmPublic(
        name=name,
        reads_labels=spec.reads_labels,
        needs_next_obs=spec.needs_next_obs,
        fields=method_fields(name),
    )


@router.get("/{name}", response_model=AlgorithmPublic)
def get_algorithm(name: str, _: Labeler) -> AlgorithmPublic:
    """One method."""
    if name not in METHOD_SPECS:
        raise HTTPException(
            status.HTTP_404_NOT_FOUND,
            f"unknown algorithm {name!r}; choose from {', '.join(METHOD_SPECS)}",
        )
    return _public(name)
