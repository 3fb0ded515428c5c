"""Importers of the public imperfect-demonstration files, one module per source.

Each module has ``load(path, env_id=None) -> Dataset``;
:func:`pcail.data.loading.load_dataset` picks the module by file format.
"""
