"""``python -m physics``: the command-line interface (see :mod:`physics.cli`)."""

import sys

from .cli import main

sys.exit(main())
