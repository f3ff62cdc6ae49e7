"""``python -m accord.bench``: see :mod:`accord.bench.cli`."""

import sys

from .cli import main

sys.exit(main())
