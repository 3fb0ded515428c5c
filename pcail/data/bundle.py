"""Small generated datasets shipped with the package (``pcail/data/bundled``).

Each bundled file is made by a registered generator with a fixed seed;
:data:`BUNDLED` records which, so ``pcail data generate NAME --seed SEED
--out pcail/data/bundled/FILE`` remakes it byte for byte in content.
"""

from __future__ import annotations

from pathlib import Path

from pcail.data.dataset import DatasetError

BUNDLED_DIR = Path(__file__).resolve().parent / "bundled"
BUNDLED: dict[str, tuple[str, int]] = {
    "pendulum_mixture": ("pendulum-mixture", 0),
}
"""Bundled dataset name -> (generator name, seed)."""


def bundled_dataset_path(name: str) -> Path:
    """Path of a bundled dataset file (``bundled_dataset_path("pendulum_mixture")``).

    Raises:
        DatasetError: When no bundled dataset has that name.
    """
    if name not in BUNDLED:
        raise DatasetError(
            f"no bundled dataset {name!r}; bundled: {', '.join(sorted(BUNDLED))}"
        )
    return BUNDLED_DIR / f"{name}.npz"
