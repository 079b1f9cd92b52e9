"""``python -m orac.cli``: the ``orac`` command."""

import sys

from orac.cli import main

sys.exit(main())
