"""Registry of dataset generators: name -> callable building a :class:`Dataset`.

A generator is ``fn(rng: np.random.Generator) -> Dataset``; its randomness
comes only from ``rng``. Entries may be ``"module:function"`` strings so that
registering one imports nothing until it is used. Other packages add theirs
with :func:`register_generator` (or pass a mapping to the CLI's ``register``).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping

import numpy as np

from pcail.data.dataset import Dataset, DatasetError

GeneratorFn = Callable[[np.random.Generator], Dataset]
GeneratorEntry = GeneratorFn | str

GENERATORS: dict[str, GeneratorEntry] = {
    "pendulum-mixture": "pcail.data.generators.pendulum:generate_pendulum_mixture",
}
"""The generators ``pcail data generate`` knows, by name."""


def register_generator(name: str, fn: GeneratorEntry) -> None:
    """Add (or replace) a generator under ``name``."""
    GENERATORS[name] = fn


def resolve_generator(
    name: str, generators: Mapping[str, GeneratorEntry] | None = None
) -> GeneratorFn:
    """The callable registered under ``name`` (importing it if a string).

    Raises:
        DatasetError: When no generator has that name.
    """
    table = GENERATORS if generators is None else generators
    if name not in table:
        raise DatasetError(
            f"generator {name!r} is unknown; known: {', '.join(sorted(table))}"
        )
    entry = table[name]
    if isinstance(entry, str):
        module, _, attr = entry.partition(":")
        return getattr(importlib.import_module(module), attr)
    return entry


def generate(
    name: str, seed: int, generators: Mapping[str, GeneratorEntry] | None = None
) -> Dataset:
    """Run a generator with ``np.random.default_rng(seed)``.

    The dataset's provenance records the generator name and the seed, so the
    same call makes the same dataset again.
    """
    dataset = resolve_generator(name, generators)(np.random.default_rng(seed))
    provenance = {**dataset.provenance, "generator": name, "seed": seed}
    return dataset.replace(provenance=provenance)
