"""Sphinx extension: how a page prints (``make pdf`` prints every page with Chromium).

A figure, a table or an equation is kept on one page; a heading stays with
what follows it; the chapter's notebook download, a file of the build, is
left out of print; and a page printed with ``?print`` opens its folds.
"""

PRINT_CSS = """<style media="print">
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
}
</script>"""


def _page(app, pagename, templatename, context, doctree):
    context["metatags"] = context.get("metatags", "") + PRINT_CSS


def setup(app):
    app.connect("html-page-context", _page)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
