"""Where the browser side lives: this package's viewer page and viser's client.

The viewer (``viewer.html``, ``page.js``, ``viewer.js``, ``viewer.css``)
ships in ``pcail/replay/static``; viser's client is the single
``client/build/index.html`` inside the installed viser package (the build
that plays the ``.viser`` files the same viser version writes). Found without
importing viser, so a web server can serve them cheaply.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

VIEWER_DIR = Path(__file__).resolve().parent / "static"
VIEWER_FILES = ("viewer.html", "page.js", "viewer.js", "viewer.css")
"""Every file of the viewer, served as they are."""


def viser_client_index() -> Path:
    """viser's client build (one self-contained HTML file).

    Raises:
        FileNotFoundError: If viser is not installed or ships no client build.
    """
    spec = importlib.util.find_spec("viser")
    if spec is None or not spec.submodule_search_locations:
        raise FileNotFoundError("the viser package is not installed")
    index = (
        Path(next(iter(spec.submodule_search_locations))) / "client/build/index.html"
    )
    if not index.is_file():
        raise FileNotFoundError(f"viser's client build is missing: {index}")
    return index
