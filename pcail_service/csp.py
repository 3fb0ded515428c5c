"""The Content-Security-Policy of every page the service serves.

Scripts run only from the service's own files: the dashboard, the replay
viewer and the API docs load theirs from ``/`` (the docs pages' inline
start-up script is allowed by its hash), and no page may connect anywhere
but its own origin (``connect-src 'self'``, WebSockets included), so that
injected HTML cannot run inline handlers nor send what it reads elsewhere.

viser's client (one self-contained HTML file) starts from one inline
loader, allowed by its hash, which unpacks the app into a module script:
``'strict-dynamic'`` extends the trust to that script, ``'wasm-unsafe-eval'``
lets it compile its WebAssembly decoders and ``'unsafe-eval'`` its
emscripten bindings (which build functions from strings). Inline event
handlers stay forbidden, and the client may fetch only its own origin and
the ``blob:`` replay the viewer hands it.
"""

from __future__ import annotations

import base64
import hashlib
import re
from functools import lru_cache
from pathlib import Path

BASE: dict[str, str] = {
    "default-src": "'self'",
    "script-src": "'self'",
    "connect-src": "'self'",
    "style-src": "'self' 'unsafe-inline'",
    "img-src": "'self' data: blob:",
    "font-src": "'self' data:",
    "worker-src": "'self' blob:",
    "object-src": "'none'",
    "base-uri": "'self'",
    "form-action": "'self'",
    "frame-ancestors": "'self'",
}
"""The dashboard's policy; other pages change some directives."""
_INLINE_SCRIPT = re.compile(r"<script(?![^>]*\bsrc=)[^>]*>(.*?)</script>", re.S | re.I)


def policy(**changes: str) -> str:
    """:data:`BASE` with ``changes`` (``script_src="..."`` sets ``script-src``)."""
    directives = {**BASE, **{k.replace("_", "-"): v for k, v in changes.items()}}
    return "; ".join(f"{k} {v}" for k, v in directives.items())


DASHBOARD = policy()
"""Every response's policy unless its route sets another."""


def inline_script_hashes(html: str) -> list[str]:
    """CSP sources (``'sha256-...'``) of every inline script of ``html``."""
    return [
        "'sha256-"
        + base64.b64encode(hashlib.sha256(body.encode()).digest()).decode()
        + "'"
        for body in _INLINE_SCRIPT.findall(html)
    ]


def page_policy(html: str) -> str:
    """The policy of an HTML page whose inline scripts are ours (the API docs)."""
    return policy(script_src=" ".join(["'self'", *inline_script_hashes(html)]))


@lru_cache(maxsize=4)
def viser_client_policy(index: Path, mtime_ns: int) -> str:
    """The policy of viser's client build ``index`` (cached per file version)."""
    del mtime_ns  # part of the cache key only
    hashes = inline_script_hashes(index.read_text(encoding="utf-8"))
    return policy(
        script_src=" ".join(
            [*hashes, "'strict-dynamic'", "'wasm-unsafe-eval'", "'unsafe-eval'"]
        ),
        connect_src="'self' blob: data:",
        worker_src="'self' blob: data:",
        base_uri="'none'",
        form_action="'none'",
    )
