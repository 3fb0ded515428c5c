import sys

from pcail.cli.main import main

sys.exit(main())
