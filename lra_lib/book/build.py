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
import threading
from pathlib import Path

from .page import body as page_body
from .study import FINDINGS_ENV, SET_ENV, set_items, study_network, study_parameters

__all__ = ["build_book", "book_pages", "build_pdf", "book_title", "main"]


def book_title(root: Path) -> str:
    """The book's title, as its ``_config.yml`` gives it."""
    found = re.search(r"^title:\s*(.+?)\s*$", (root / "_config.yml").read_text(), re.M)
    return found.group(1).strip("'\"") if found else "lra_lib report"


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
    except MemoryError:
        return f"{SET_ENV}: not enough memory to read what it names (a network file too large?)"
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
        return _call_moved(command, env)
    out = root / "_build" / _output_folder(items)
    work = root / "_build" / (".work-" + out.name)
    findings = out.parent / (out.name + ".findings.jsonl")
    out.parent.mkdir(parents=True, exist_ok=True)
    findings.unlink(missing_ok=True)
    env[FINDINGS_ENV] = str(findings)
    # the chapters run in notebooks/: a network file is named from where make ran
    env[SET_ENV] = " ".join(_absolute_network(item, Path.cwd()) for item in items)
    status = _call_moved(command + ["--path-output", str(work)], env,
                         str(work / "_build" / "html"), str(out / "html"))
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


#: What each chapter's kernel logs as it starts: its sockets listen on
#: 127.0.0.1 only, so the notice says nothing about this build.
_KERNEL_NOTICE = "Kernel is running over TCP without encryption"


def _call_moved(command, env, built: str | None = None, moved: str | None = None) -> int:
    """Run ``command``, its output passed on without the kernels' TCP notice and
    with the folder ``built`` named as ``moved``, where the report goes once it
    is built; returns its status."""
    with subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True, errors="replace", bufsize=1) as proc:
        def copy(source, sink):
            for line in source:
                if _KERNEL_NOTICE not in line:
                    sink.write(line.replace(built, moved) if built else line)
                    sink.flush()
        errors = threading.Thread(target=copy, args=(proc.stderr, sys.stderr), daemon=True)
        errors.start()
        copy(proc.stdout, sys.stdout)
        errors.join()
        return proc.wait()


def book_pages(root: Path) -> list[str]:
    """The book's pages in reading order, from ``_toc.yml`` (root first)."""
    import yaml

    toc = yaml.safe_load((root / "_toc.yml").read_text())
    pages = [toc["root"]]
    for entry in toc.get("chapters", []):
        pages.append(entry["file"])
    return [p[:-3] if p.endswith((".md", ".ipynb")) else p for p in pages]


#: Pages printed into a PDF of their own beside the book's (the library's API
#: reference is half the pages of the book's size and not read in order).
APPENDIX_PAGES = ("book/api",)


def build_pdf(root: Path | None = None) -> int:
    """The built report as PDFs: ``_build/lra-book.pdf`` (the book) and
    ``_build/lra-api.pdf`` (the API reference); returns an exit status.

    Every page of ``_build/html``, in the order of ``_toc.yml``, is printed
    by headless Chromium (the theme's print styles; MathJax given time to
    typeset) and the pages are joined with an outline entry per chapter.
    The PDF then stands alone (:func:`_finish_pdf`): its links to the book's
    own pages go to their pages in the PDF, links to files of the build
    (the chapters' notebooks, pages of the other PDF) are left out, blank
    pages are dropped, and every page carries the build stamp and its page
    number. Offline: nothing is fetched.
    """
    import tempfile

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
    pages = book_pages(root)
    stamp = _built_stamp(html / f"{pages[0]}.html")
    with tempfile.TemporaryDirectory() as tmp:
        printed = []
        for k, page in enumerate(pages):
            source = html / f"{page}.html"
            if not source.exists():
                print(f"make pdf: error: {source} is missing: rebuild the book", file=sys.stderr)
                return 2
            target = Path(tmp) / f"{k:02d}.pdf"
            # ?print: the page opens its folds (book/_ext/print_style.py)
            if not _chromium_print(chromium, source.resolve().as_uri() + "?print", target):
                print(f"make pdf: error: Chromium could not print {page}", file=sys.stderr)
                return 2
            title = re.search(r"<title>(.*?)</title>", source.read_text(errors="replace"), re.S)
            title = _unescape(title.group(1)).split(" — ")[0].strip() if title else page
            print(f"make pdf: {title}")
            printed.append((page, title, target))
        book = [p for p in printed if p[0] not in APPENDIX_PAGES]
        appendix = [p for p in printed if p[0] in APPENDIX_PAGES]
        out = root / "_build" / "lra-book.pdf"
        _finish_pdf(book, html, out, stamp, chromium, Path(tmp), book_title(root))
        print(f"the book as one PDF: {out}")
        if appendix:
            api = root / "_build" / "lra-api.pdf"
            _finish_pdf(appendix, html, api, stamp, chromium, Path(tmp),
                        f"{book_title(root)}: API reference")
            print(f"its API reference: {api}")
    return 0


#: The window a page is laid out in before it prints: the printed page's body
#: (:func:`lra_lib.book.page.body`) in CSS px, so that what the page measures of
#: itself (book/_ext/print_style.py) is what prints.
PRINT_WINDOW = ",".join(str(round(side)) for side in page_body())


def _chromium_print(chromium, url, target) -> bool:
    command = [chromium, "--headless=new", "--no-sandbox", "--disable-gpu",
               "--no-pdf-header-footer", "--virtual-time-budget=20000",
               f"--window-size={PRINT_WINDOW}",
               "--run-all-compositor-stages-before-draw", f"--print-to-pdf={target}", url]
    done = subprocess.run(command, capture_output=True, text=True, timeout=300)
    return done.returncode == 0 and Path(target).exists()


def _built_stamp(page: Path) -> str:
    """The build stamp of a built page (its footer's ``lra-stamp``)."""
    found = re.search(r'<p class="lra-stamp">(.*?)</p>', page.read_text(errors="replace"), re.S)
    return _unescape(re.sub(r"<[^>]+>", "", found.group(1))).strip() if found else ""


def _blank(page) -> bool:
    """A page with no text and no image."""
    if (page.extract_text() or "").strip():
        return False
    resources = page.get("/Resources") or {}
    xobjects = resources.get("/XObject") if hasattr(resources, "get") else None
    return not xobjects


def _finish_pdf(printed, html: Path, out: Path, stamp: str, chromium, tmp: Path,
                document_title: str) -> None:
    """Join printed pages into one PDF that stands alone (see :func:`build_pdf`);
    ``document_title`` is its title (what a reader's PDF viewer shows)."""
    from urllib.parse import unquote, urlparse

    from pypdf import PdfReader, PdfWriter
    from pypdf.generic import ArrayObject, DictionaryObject, NameObject

    from ..studies.io import atomic_write

    writer = PdfWriter()
    first = {}
    for page, title, path in printed:
        reader = PdfReader(str(path))
        kept = [p for p in reader.pages if not _blank(p)]
        first[page] = len(writer.pages)
        for p in kept:
            writer.add_page(p)
        writer.add_outline_item(title, first[page])
    html_root = html.resolve()
    for page in writer.pages:
        annots = page.get("/Annots")
        if annots is None:
            continue
        keep = ArrayObject()
        for ref in annots:
            annot = ref.get_object()
            action = annot.get("/A")
            uri = str(action.get_object().get("/URI", "")) if action is not None else ""
            if not uri.startswith("file:"):
                keep.append(ref)                  # external (https) or internal already
                continue
            target = Path(unquote(urlparse(uri).path))
            try:
                name = target.resolve().relative_to(html_root).with_suffix("").as_posix()
            except ValueError:
                name = None
            if name in first:
                annot[NameObject("/A")] = DictionaryObject({
                    NameObject("/S"): NameObject("/GoTo"),
                    NameObject("/D"): ArrayObject([writer.pages[first[name]].indirect_reference,
                                                   NameObject("/Fit")])})
                keep.append(ref)
            # else: a file of the build (a notebook, a page of the other PDF): no link
        page[NameObject("/Annots")] = keep
    _stamp_pages(writer, stamp, chromium, tmp / f"{out.stem}-overlay")
    writer.add_metadata({"/Title": document_title, "/Subject": stamp,
                         "/Creator": "lra_lib.book"})
    atomic_write(out, lambda path: writer.write(path))


def _stamp_pages(writer, stamp: str, chromium, base: Path) -> None:
    """Put the build stamp and 'page k of n' at the foot of every page."""
    import html as html_text

    from pypdf import PdfReader

    n = len(writer.pages)
    box = writer.pages[0].mediabox
    width, height = float(box.width), float(box.height)
    sheets = "".join(
        f'<div class="sheet"><p>{html_text.escape(stamp)}</p><p class="n">page {k + 1} of '
        f'{n}</p></div>' for k in range(n))
    base.with_suffix(".html").write_text(
        "<!doctype html><meta charset='utf-8'><style>"
        f"@page {{ size: {width}pt {height}pt; margin: 0 }} "
        "html, body { margin: 0; } "
        f".sheet {{ width: {width}pt; height: {height}pt; position: relative; "
        "page-break-after: always; overflow: hidden; } "
        ".sheet p { position: absolute; bottom: 10pt; margin: 0; font: 6.5pt sans-serif; "
        "color: #555; } .sheet p:first-child { left: 36pt; right: 110pt; } "
        ".sheet p.n { right: 36pt; }</style>" + sheets)
    overlay = base.with_suffix(".pdf")
    if not _chromium_print(chromium, base.with_suffix(".html").resolve().as_uri(), overlay):
        raise RuntimeError("Chromium could not print the page numbers")
    sheets = PdfReader(str(overlay)).pages
    for k, page in enumerate(writer.pages):
        page.merge_page(sheets[k])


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
