"""Registry of dataset generators: name -> callable building a :class:`Dataset`.

A generator is called as ``fn(seed=seed, **options)`` and returns a
:class:`~pcail.data.dataset.Dataset`; all its randomness derives from
``seed``. Entries are callables or lazy references, ``"module:attr"`` or
``"module:attr[key]"`` (an item of a mapping), so that listing the registry
imports nothing heavy. Other packages add theirs with
:func:`register_generator`, or pass a mapping to the CLI's ``register``.
"""

from __future__ import annotations

import importlib
import re
from collections.abc import Callable, Mapping
from typing import Any

from pcail.data.dataset import Dataset, DatasetError

GeneratorFn = Callable[..., Dataset]
GeneratorEntry = GeneratorFn | str

_MUJOCO = "pcail.data.generators.mujoco:GENERATORS"
GENERATORS: dict[str, GeneratorEntry] = {
    "pendulum-mixture": "pcail.data.generators.pendulum:pendulum_mixture",
    "usv-operators": "pcail.data.generators.usv_operators:generate_operator_dataset",
    **{
        f"{task}-{kind}": f"{_MUJOCO}[{task}-{kind}]"
        for task in ("hopper", "walker2d", "halfcheetah", "swimmer", "ant")
        for kind in ("progression", "noise")
    },
}
"""The generators ``pcail data generate`` knows, by name."""

_REFERENCE = re.compile(r"(?P<module>[\w.]+):(?P<attr>\w+)(\[(?P<key>[^\]]+)\])?")


def register_generator(name: str, fn: GeneratorEntry) -> None:
    """Add (or replace) a generator under ``name``."""
    GENERATORS[name] = fn


def resolve_generator(
    name: str, generators: Mapping[str, GeneratorEntry] | None = None
) -> GeneratorFn:
    """The callable registered under ``name`` (importing it if a reference).

    Raises:
        DatasetError: When no generator has that name.
    """
    table = GENERATORS if generators is None else generators
    if name not in table:
        raise DatasetError(
            f"generator {name!r} is unknown; known: {', '.join(sorted(table))}"
        )
    entry = table[name]
    if not isinstance(entry, str):
        return entry
    match = _REFERENCE.fullmatch(entry)
    if match is None:
        raise DatasetError(f"generator {name!r}: malformed reference {entry!r}")
    target = getattr(importlib.import_module(match["module"]), match["attr"])
    return target[match["key"]] if match["key"] else target


def generate(
    name: str,
    seed: int,
    generators: Mapping[str, GeneratorEntry] | None = None,
    **options: Any,
) -> Dataset:
    """Run the generator ``name`` as ``fn(seed=seed, **options)``.

    The dataset's provenance gains ``generated_by`` (registry name, seed and
    options), so the same call makes the same dataset again.

    Raises:
        DatasetError: When the name is unknown or an option is not accepted.
    """
    fn = resolve_generator(name, generators)
    try:
        dataset = fn(seed=seed, **options)
    except TypeError as exc:
        raise DatasetError(f"generator {name!r}: {exc}") from exc
    generated_by = {"name": name, "seed": seed, "options": options}
    return dataset.replace(
        provenance={**dataset.provenance, "generated_by": generated_by}
    )
