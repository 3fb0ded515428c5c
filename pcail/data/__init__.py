"""Demonstration datasets: one format for every source, importers, label sets."""
