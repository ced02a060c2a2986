"""``python -m lra_lib.book build | pdf | check``."""

import sys

from .build import main

sys.exit(main())
