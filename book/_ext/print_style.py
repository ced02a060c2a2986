"""Sphinx extension: how a page prints (``make pdf`` prints every page with Chromium).

A figure, a table, a box or an equation is kept on one page, unless it is
taller than :data:`BREAKABLE_SHARE` of a page: a long table then breaks
between its rows and a long box between its paragraphs, so that neither
leaves most of the page before it empty. A heading stays with what follows
it; the chapter's notebook download, a file of the build, is left out of
print; and a page printed with ``?print`` opens its folds.
"""

from lra_lib.book.page import body

#: A table or a box taller than this share of a printed page's body may break
#: across pages. [-]
BREAKABLE_SHARE = 0.4
#: The printed page's body height (:func:`lra_lib.book.page.body`). [CSS px]
BODY_HEIGHT_PX = round(body()[1])


PRINT_CSS = """<style media="print">
.lra-breakable, .bd-main .bd-content table.lra-breakable, .admonition.lra-breakable {
  break-inside: auto; page-break-inside: auto; overflow: visible; }
.pst-scrollable-table-container { overflow: visible; }
.lra-breakable tr, .lra-breakable > p, .lra-breakable li { break-inside: avoid;
  page-break-inside: avoid; }
.lra-breakable thead { display: table-header-group; }
figure, table, .math-wrapper, mjx-container[display="true"], .cell_output img {
  break-inside: avoid; page-break-inside: avoid; }
figure img, .cell_output img { max-height: 21cm; object-fit: contain; }
h1, h2, h3, h4, .caption { break-after: avoid; page-break-after: avoid;
  break-inside: avoid; page-break-inside: avoid; }
.lra-download { display: none; }
.toggle-hidden, details > * { display: block !important; visibility: visible !important; }
</style>
<script>
// make pdf prints each page with ?print: every fold open, so that print shows it all
if (new URLSearchParams(location.search).has("print")) {
  document.addEventListener("DOMContentLoaded", () => {
    document.querySelectorAll("details").forEach(d => { d.open = true; });
    document.querySelectorAll(".toggle-hidden").forEach(e => e.classList.remove("toggle-hidden"));
  });
  // laid out at about the printed width: a table or a box too tall to move whole
  window.addEventListener("load", () => {
    document.querySelectorAll("table, .admonition").forEach(e => {
      if (e.getBoundingClientRect().height > %(share)s * %(body)s) e.classList.add("lra-breakable");
    });
  });
}
</script>""" % {"share": BREAKABLE_SHARE, "body": BODY_HEIGHT_PX}


def _page(app, pagename, templatename, context, doctree):
    context["metatags"] = context.get("metatags", "") + PRINT_CSS


def setup(app):
    app.connect("html-page-context", _page)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
