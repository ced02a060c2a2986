"""Deprecated: the study's key numbers are :mod:`lra_lib.book.answers`."""

import warnings

from .book.answers import *  # noqa: F401,F403
from .book.answers import __all__, detuning_cost, key_numbers, summary_curves  # noqa: F401

warnings.warn("lra_lib.answers is deprecated: use lra_lib.book.answers", DeprecationWarning,
              stacklevel=2)
