"""``python -m smoothik``: the command line."""

import sys

from smoothik.cli import main

sys.exit(main())
