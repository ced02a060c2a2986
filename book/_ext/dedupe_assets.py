"""Sphinx extension: emit each script of a page once.

Jupyter Book 1 registers some inline scripts (sphinx-thebe's configuration,
sphinx-togglebutton's selector) twice; the repeated ``const`` declaration is
a console error in the browser. This drops exact repeats from each page.
"""


def _dedupe(app, pagename, templatename, context, doctree):
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, unique = set(), []
    for js in scripts:
        # an inline script's filename is None or "": same body, same script
        key = (getattr(js, "filename", None) or "",
               tuple(sorted((k, str(v)) for k, v in getattr(js, "attributes", {}).items())))
        if key not in seen:
            seen.add(key)
            unique.append(js)
    scripts[:] = unique


def setup(app):
    # html-page-context stops at the first handler that returns a template: run first
    app.connect("html-page-context", _dedupe, priority=1)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
