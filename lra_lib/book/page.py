"""The printed page: what ``make pdf`` prints on, for every part that measures it.

Chromium prints on US Letter with its default margins of 0.4 in. The print
style (``book/_ext/print_style.py``) lays a page out in a window of the body's
size and lets a table or a box taller than a share of the body break; the
PDF's build opens that window; the browser test reads the pages back in points.
"""

__all__ = ["PAGE_SIZE_IN", "PAGE_MARGIN_IN", "body"]

#: The printed page's width and height (US Letter). [in]
PAGE_SIZE_IN = (8.5, 11.0)
#: Chromium's default margin on every side. [in]
PAGE_MARGIN_IN = 0.4


def body(per_inch: float = 96.0) -> tuple[float, float]:
    """The page's body, inside its margins: (width, height) in a unit of
    ``per_inch`` to the inch (96: CSS px, the default; 72: PDF points)."""
    return tuple((side - 2 * PAGE_MARGIN_IN) * per_inch for side in PAGE_SIZE_IN)
