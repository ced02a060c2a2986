"""The book's glue: its parameters, findings, key numbers and build.

Nothing else in :mod:`lra_lib` imports this subpackage (a test holds the
layers): the library computes, the book presents.

:mod:`.study`
    The study's parameters (``LRA_SET``, ``make book SET=...``), the page
    banner, numbered tables, and the findings' checks.
:mod:`.answers`
    The numbers that carry the study's answer, each with where it holds.
:mod:`.build`
    The report's build with the study's parameters, and its PDF
    (``python -m lra_lib.book build | pdf | check``).
"""
