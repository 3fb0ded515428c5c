"""Demonstration datasets: one format for every source, importers, label sets."""

from pcail.data.dataset import Dataset, DatasetError, next_obs_from_order
from pcail.data.loading import load_dataset, validate_for_env

__all__ = [
    "Dataset",
    "DatasetError",
    "load_dataset",
    "next_obs_from_order",
    "validate_for_env",
]
