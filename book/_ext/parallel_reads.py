"""Sphinx extension: let the chapters execute in parallel.

Almost all of the book's build time is its notebooks' execution, one after
another, because Sphinx reads serially as soon as one extension does not say
that parallel reading is safe. The one that does not is
``sphinx_multitoc_numbering`` (loaded by sphinx-external-toc), whose only
effect is to replace ``TocTreeCollector.assign_section_numbers``; Sphinx calls
that once, in the main process, after the parallel reads have been merged,
so it is safe. This declares it so. ``python -m lra_lib.book build`` then
runs Jupyter Book with one reading process per core.
"""


def _declare(app):
    extension = app.extensions.get("sphinx_multitoc_numbering")
    if extension is not None:
        extension.parallel_read_safe = True
        extension.parallel_write_safe = True


def setup(app):
    app.connect("builder-inited", _declare)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
