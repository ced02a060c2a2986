"""Deprecated: the study's parameters and findings are :mod:`lra_lib.book.study`,
its build :mod:`lra_lib.book.build` (``python -m lra_lib.book``)."""

import sys
import warnings

from .book.build import book_pages, build_book, build_pdf, main  # noqa: F401
from .book.study import *  # noqa: F401,F403
from .book.study import __all__ as _study_names

warnings.warn("lra_lib.study is deprecated: use lra_lib.book.study (and lra_lib.book.build, "
              "python -m lra_lib.book)", DeprecationWarning, stacklevel=2)
__all__ = list(_study_names) + ["build_book", "book_pages", "build_pdf", "main"]

if __name__ == "__main__":
    sys.exit(main())
