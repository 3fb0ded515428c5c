"""``python -m pcail_service``: the run service's command line.

See :mod:`pcail_service.cli`.
"""

from pcail_service.cli import main

raise SystemExit(main())
