"""``python -m lra_lib``: the ``lra`` command."""
import sys

from .cli import main

sys.exit(main())
