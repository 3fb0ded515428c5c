"""Scripted use of a PCAIL run service over HTTP (httpx only, no web stack).

:class:`~pcail.remote.client.Client` is the typed client;
:func:`~pcail.remote.cli.register` adds ``pcail remote submit|runs|wait|metrics``.
"""

from pcail.remote.client import Client, RemoteError, Run

__all__ = ["Client", "RemoteError", "Run"]
