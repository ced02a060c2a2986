"""Sphinx extension: a build stamp on every page, and each chapter as a notebook.

Every page's footer says when the book was built, from which commit of the
project and which version of ``lra_lib``, and with which parameters (the
draft's Table 1, or the ``LRA_SET`` overrides of ``make book SET=...``).

Every chapter executed from ``notebooks/`` gets a link to its executed
notebook (``.ipynb``, outputs included), copied into the build under
``_notebooks/``.
"""

import datetime
import os
import shutil
import subprocess
from pathlib import Path


def _git(root, *args):
    try:
        return subprocess.run(["git", *args], cwd=root, capture_output=True, text=True,
                              timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def _stamp(root):
    import lra_lib

    commit = _git(root, "rev-parse", "--short", "HEAD") or "unknown"
    # only changes to tracked files: a log or a build written beside them is not a change
    dirty = (" with uncommitted changes"
             if _git(root, "status", "--porcelain", "--untracked-files=no") else "")
    overrides = os.environ.get("LRA_SET", "").strip()
    params = f"parameters LRA_SET = {overrides}" if overrides else "the draft's Table 1"
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    return (f"Built {date} by lra_lib {lra_lib.__version__}, commit {commit}{dirty}, "
            f"with {params}.")


def _config(app, config):
    root = Path(app.srcdir)
    options = dict(config.html_theme_options or {})
    options["extra_footer"] = f'<p class="lra-stamp">{_stamp(root)}</p>'
    config.html_theme_options = options


def _download_link(app, pagename, templatename, context, doctree):
    if not pagename.startswith("notebooks/") or "body" not in context:
        return
    name = pagename.split("/", 1)[1]
    context["body"] += (f'<p class="lra-download"><a href="../_notebooks/{name}.ipynb" '
                        f'download>Download this chapter as a Jupyter notebook '
                        f'({name}.ipynb, executed)</a></p>')


def _copy_notebooks(app, exception):
    if exception is not None or app.builder.format != "html":
        return
    executed = Path(app.outdir).parent / "jupyter_execute" / "notebooks"
    target = Path(app.outdir) / "_notebooks"
    if not executed.is_dir():
        return
    target.mkdir(exist_ok=True)
    for nb in executed.glob("*.ipynb"):
        shutil.copy2(nb, target / nb.name)


def setup(app):
    app.connect("config-inited", _config)
    app.connect("html-page-context", _download_link, priority=900)
    app.connect("build-finished", _copy_notebooks)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
