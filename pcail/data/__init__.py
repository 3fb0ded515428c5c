"""Demonstration datasets: one format for every source, importers, label sets."""

from pcail.data.dataset import Dataset, DatasetError, next_obs_from_order
from pcail.data.env_fit import validate_for_env
from pcail.data.loading import load_dataset

__all__ = [
    "Dataset",
    "DatasetError",
    "load_dataset",
    "next_obs_from_order",
    "validate_for_env",
]
