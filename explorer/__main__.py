"""``python -m explorer``: the ``explorer`` command line (see :mod:`explorer.cli`)."""

import sys

from .cli import main

sys.exit(main())
