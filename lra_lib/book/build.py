"""The book's build: the report with the study's parameters, and its PDF.

``python -m lra_lib.book build`` (``make book``) builds the report with the
parameters of ``LRA_SET`` and lists the findings that do not hold for them;
``python -m lra_lib.book pdf`` (``make pdf``) prints every page with
headless Chromium into one PDF; ``check`` validates ``LRA_SET``.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from .study import FINDINGS_ENV, SET_ENV, set_items, study_network, study_parameters

__all__ = ["build_book", "book_pages", "build_pdf", "main"]


def _output_folder(items) -> str:
    """The build folder's name for ``items``: readable, and short enough for any file
    system (a long SET is cut and told apart by a hash of the whole)."""
    import hashlib

    name = "set-" + re.sub(r"[^A-Za-z0-9.=_-]", "_", "_".join(items))
    if len(name) > 80:
        digest = hashlib.sha256(" ".join(items).encode()).hexdigest()[:12]
        name = f"{name[:60]}-{digest}"
    return name


def _absolute_network(item: str, base: Path) -> str:
    """``network=FILE`` with the file's absolute path; any other item as it is."""
    name, sep, value = item.partition("=")
    if name.strip() == "network" and sep and value.strip().endswith(".toml"):
        return f"network={(base / value.strip()).resolve()}"
    return item


def _invalid_set() -> str | None:
    """What is wrong with ``LRA_SET`` (its parameters and its network), or None."""
    try:
        study_parameters()
        study_network()
    except ValueError as exc:
        return str(exc)
    return None


def build_book(root: Path | None = None) -> int:
    """Build the report with the parameters of ``LRA_SET``; returns an exit status.

    Without overrides the report goes to ``_build/html``; with them to
    ``_build/set-<values>/html``, and the findings that do not hold for them
    are listed at the end, chapter by chapter. The overrides travel in the
    environment, never through a shell.
    """
    root = Path.cwd() if root is None else Path(root)
    items = set_items()
    error = _invalid_set()
    if error:
        print(f"make book: error: {error}", file=sys.stderr)
        return 2
    command = [sys.executable, "-m", "lra_lib.book", "jupyter-book", "build", str(root),
               "-W", "-n", "--keep-going"]
    env = dict(os.environ)
    # the chapters run in parallel, a process per core: single-threaded BLAS in
    # each, or their threads contend for the cores (the batched 6 x 6 products
    # gain nothing from more threads)
    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        env.setdefault(name, "1")
    if not items:
        env.pop(SET_ENV, None)
        return subprocess.call(command, env=env)
    out = root / "_build" / _output_folder(items)
    work = root / "_build" / (".work-" + out.name)
    findings = out.parent / (out.name + ".findings.jsonl")
    out.parent.mkdir(parents=True, exist_ok=True)
    findings.unlink(missing_ok=True)
    env[FINDINGS_ENV] = str(findings)
    # the chapters run in notebooks/: a network file is named from where make ran
    env[SET_ENV] = " ".join(_absolute_network(item, Path.cwd()) for item in items)
    status = subprocess.call(command + ["--path-output", str(work)], env=env)
    if (work / "_build" / "html").is_dir():
        shutil.rmtree(out, ignore_errors=True)
        out.mkdir(parents=True)
        shutil.move(str(work / "_build" / "html"), str(out / "html"))
        shutil.rmtree(work, ignore_errors=True)
    failed = [json.loads(line) for line in findings.read_text().splitlines()] \
        if findings.exists() else []
    if status != 0:
        print(f"make book: the build with SET={' '.join(items)} failed (status {status}); "
              f"the cause is above", file=sys.stderr)
        return status
    print(f"report with SET={' '.join(items)}: {out / 'html' / 'index.html'}")
    if failed:
        print(f"{len(failed)} finding(s) of the book do not hold for these parameters "
              f"(each is marked on its page):")
        # in reading order: the chapters run in parallel and finish in any order
        order = {Path(page).name: k for k, page in enumerate(book_pages(root))}
        for chapter in sorted(dict.fromkeys(f["chapter"] for f in failed),
                              key=lambda c: order.get(c, len(order))):
            print(f"  {chapter}:")
            for f in failed:
                if f["chapter"] == chapter:
                    print(f"    - {f['finding']}")
    else:
        print("every finding of the book holds for these parameters")
    return status


def book_pages(root: Path) -> list[str]:
    """The book's pages in reading order, from ``_toc.yml`` (root first)."""
    import yaml

    toc = yaml.safe_load((root / "_toc.yml").read_text())
    pages = [toc["root"]]
    for entry in toc.get("chapters", []):
        pages.append(entry["file"])
    return [p[:-3] if p.endswith((".md", ".ipynb")) else p for p in pages]


def build_pdf(root: Path | None = None) -> int:
    """The built report as one PDF, ``_build/lra-book.pdf``; returns an exit status.

    Every page of ``_build/html``, in the order of ``_toc.yml``, is printed
    by headless Chromium (the theme's print styles; MathJax given time to
    typeset), and the pages are joined with an outline entry per chapter.
    Offline: nothing is fetched.
    """
    import tempfile

    from pypdf import PdfReader, PdfWriter

    from ..io import atomic_write

    root = Path.cwd() if root is None else Path(root)
    html = root / "_build" / "html"
    if not (html / "index.html").exists():
        print("make pdf: error: the book is not built: run make book first", file=sys.stderr)
        return 2
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        print("make pdf: error: needs Chromium (on Debian: apt-get install chromium)",
              file=sys.stderr)
        return 2
    writer = PdfWriter()
    with tempfile.TemporaryDirectory() as tmp:
        for k, page in enumerate(book_pages(root)):
            source = html / f"{page}.html"
            if not source.exists():
                print(f"make pdf: error: {source} is missing: rebuild the book", file=sys.stderr)
                return 2
            target = Path(tmp) / f"{k:02d}.pdf"
            command = [chromium, "--headless=new", "--no-sandbox", "--disable-gpu",
                       "--no-pdf-header-footer", "--virtual-time-budget=20000",
                       "--run-all-compositor-stages-before-draw",
                       f"--print-to-pdf={target}", source.resolve().as_uri()]
            done = subprocess.run(command, capture_output=True, text=True, timeout=300)
            if done.returncode != 0 or not target.exists():
                print(f"make pdf: error: Chromium could not print {page}: "
                      f"{done.stderr.strip()[-300:]}", file=sys.stderr)
                return 2
            title = re.search(r"<title>(.*?)</title>", source.read_text(errors="replace"), re.S)
            title = _unescape(title.group(1)).split(" — ")[0].strip() if title else page
            print(f"make pdf: {title}")
            writer.append(PdfReader(str(target)), outline_item=title)
        out = root / "_build" / "lra-book.pdf"
        atomic_write(out, lambda path: writer.write(path))
    print(f"the book as one PDF: {out}")
    return 0


def _unescape(text: str) -> str:
    import html

    return html.unescape(text)


def _jupyter_book(argv) -> int:
    """Jupyter Book's command line, its Sphinx build reading with one process per core.

    Jupyter Book 1's ``build`` has no ``-j``; its ``build_sphinx`` takes
    ``jobs``, passed here. The notebooks are executed as Sphinx reads them,
    so this runs them in parallel (``book/_ext/parallel_reads.py``).
    """
    import functools

    import jupyter_book.sphinx
    from jupyter_book.cli.main import main as jupyter_book_main

    jobs = max(1, min(os.cpu_count() or 1, 4))
    jupyter_book.sphinx.build_sphinx = functools.partial(jupyter_book.sphinx.build_sphinx,
                                                         jobs=jobs)
    try:
        jupyter_book_main(args=argv, prog_name="jupyter-book", standalone_mode=False)
    except SystemExit as exc:
        return int(exc.code or 0)
    except Exception as exc:   # click's usage errors and a failed build
        print(f"jupyter-book: {exc}", file=sys.stderr)
        return 1
    return 0


def main(argv=None) -> int:
    """``python -m lra_lib.book build``: :func:`build_book`; ``pdf``: :func:`build_pdf`;
    ``check``: validate ``LRA_SET``."""
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["jupyter-book"]:
        return _jupyter_book(argv[1:])
    if argv == ["build"]:
        return build_book()
    if argv == ["pdf"]:
        return build_pdf()
    if argv == ["check"]:
        error = _invalid_set()
        if error:
            print(f"error: {error}", file=sys.stderr)
            return 2
        print(f"SET is valid: {' '.join(set_items()) or '(empty: the draft study)'}")
        return 0
    print("usage: python -m lra_lib.book build | pdf | check", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
