"""``python -m backend``: the run service's command line (see :mod:`backend.cli`)."""

from backend.cli import main

raise SystemExit(main())
