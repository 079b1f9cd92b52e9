"""``python -m orac.bench``: every benchmark (``make bench``)."""

import sys

from orac.bench import main

sys.exit(main())
