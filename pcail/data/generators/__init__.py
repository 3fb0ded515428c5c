"""Generators of demonstration datasets from the project's own demonstrators."""
