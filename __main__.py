"""``python -m soccerzoo``: the ``soccerzoo`` command (:mod:`soccerzoo.cli`)."""

import sys

from .cli import main

sys.exit(main())
