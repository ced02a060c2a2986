"""The built report in a real browser: whole, offline, every equation and figure.

Opens every page of ``_build/html`` in headless Chromium (Debian's
``chromium`` and ``chromium-driver``; ``make browser`` installs them when
missing), served from a local HTTP server, and checks that

* the browser logs no console error and no request fails or leaves the
  machine (everything, MathJax included, comes from the build folder);
* every equation is typeset by MathJax, with no raw TeX left, in an
  equation or in the text;
* no number meant for reading has an exponent letter (``2.5e+02``), and no
  page cites the project's reference notes (``parameters.md``);
* every image has loaded (natural width > 0);
* every internal link resolves, to a page and, with a fragment, to an id;
* every figure's text is 9 pt or larger on the PDF's page;
* no page of the PDF but a chapter's last is left mostly empty, and no
  chapter's last page holds only a line or two;

and saves a full-page screenshot of each page under ``_build/screenshots/``.

Without a built book or a browser the tests are skipped, unless
``LRA_REQUIRE_BROWSER=1`` (as CI sets after ``make book``), when that is a
failure.
"""
import functools
import http.server
import json
import os
import re
import shutil
import threading
from pathlib import Path
from urllib.parse import unquote, urljoin, urlparse

import pytest

from lra_lib.book import page

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "_build" / "html"
SHOTS = ROOT / "_build" / "screenshots"
CHROMIUM, CHROMEDRIVER = shutil.which("chromium"), shutil.which("chromedriver")
#: A browser over every page, and the PDF read page by page: over a minute.
pytestmark = pytest.mark.slow
REQUIRED = os.environ.get("LRA_REQUIRE_BROWSER") == "1"
# Every page of the report; _static and _sources hold theme templates and sources.
PAGES = sorted(p.relative_to(HTML).as_posix() for p in HTML.rglob("*.html")
               if p.relative_to(HTML).parts[0] not in ("_static", "_sources")) \
    if HTML.exists() else []


def _missing():
    if not (HTML / "index.html").exists():
        return "the book is not built (make book)"
    if not (CHROMIUM and CHROMEDRIVER):
        return "chromium and chromedriver are not installed (make browser installs them)"
    return None


if _missing():
    if REQUIRED:
        raise RuntimeError(f"browser test required but {_missing()}")
    pytest.skip(_missing(), allow_module_level=True)

from selenium import webdriver  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def server():
    handler = functools.partial(_QuietHandler, directory=str(HTML))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}/"
    httpd.shutdown()


@pytest.fixture(scope="module")
def browser():
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--disable-dev-shm-usage",
                 "--window-size=1300,2000"):
        opts.add_argument(flag)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
    driver.set_script_timeout(60)
    yield driver
    driver.quit()


WAIT_FOR_MATHJAX = """
const done = arguments[arguments.length - 1];
const settle = () => setTimeout(() => done(true), 200);
if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
  MathJax.startup.promise.then(settle, () => done(false));
} else if (document.querySelector('.math')) {
  setTimeout(() => done(!!(window.MathJax && MathJax.startup)), 5000);
} else { settle(); }
"""

PAGE_FACTS = """
const maths = Array.from(document.querySelectorAll('.math'));
return {
  text: (document.querySelector('.bd-article') || document.body).innerText,
  // what a reader reads: the article without its code (outputs, tables, prose)
  prose: (() => {
    const article = (document.querySelector('.bd-article') || document.body).cloneNode(true);
    article.querySelectorAll('.cell_input, .math, mjx-container').forEach(e => e.remove());
    return article.textContent;
  })(),
  dropdowns: Array.from(document.querySelectorAll('.bd-article details.dropdown, .bd-article .admonition.dropdown'))
    .map(e => (e.textContent || '').trim().slice(0, 60)),
  math: maths.length,
  typeset: maths.filter(m => m.querySelector('mjx-container')).length,
  rawTex: maths.filter(m => !m.querySelector('mjx-container')).map(m => m.textContent.slice(0, 60)),
  images: Array.from(document.images).map(i => [i.getAttribute('src'), i.complete, i.naturalWidth]),
  links: Array.from(document.querySelectorAll('a[href]')).map(a => a.getAttribute('href')),
  // code, outputs, tables and equations wider than the page: cut off behind a scrollbar
  scrolled: Array.from(document.querySelectorAll(
      '.bd-article pre, .bd-article div.output, ' +
      '.bd-article .pst-scrollable-table-container, .bd-article div.math, ' +
      '.bd-article mjx-container[display="true"]'))
    .filter(e => e.scrollWidth > e.clientWidth + 2 && e.clientWidth > 0)
    .map(e => (e.textContent || '').trim().slice(0, 70)),
};
"""


def _network_problems(driver, base):
    problems = []
    for entry in driver.get_log("performance"):
        msg = json.loads(entry["message"])["message"]
        method, params = msg.get("method"), msg.get("params", {})
        if method == "Network.requestWillBeSent":
            url = params["request"]["url"]
            if not (url.startswith(base) or url.startswith(("data:", "blob:", "about:"))):
                problems.append(f"request leaves the machine: {url}")
        elif method == "Network.loadingFailed" and not params.get("canceled"):
            problems.append(f"request failed: {params.get('errorText')}")
        elif method == "Network.responseReceived":
            status = params["response"]["status"]
            if status >= 400:
                problems.append(f"HTTP {status}: {params['response']['url']}")
    return problems


FULL_PAGE = """
const heights = [document.documentElement.scrollHeight, document.body.scrollHeight];
for (const el of document.querySelectorAll('.bd-main, .bd-content, .bd-article-container')) {
  heights.push(el.scrollHeight);
}
return Math.max(...heights);
"""


def _full_page_screenshot(driver, path):
    """The whole page, top to bottom: the window grown to the page's height."""
    path.parent.mkdir(parents=True, exist_ok=True)
    height = min(int(driver.execute_script(FULL_PAGE)), 16000)
    driver.set_window_size(1300, height + 140)        # the browser's frame takes its share
    try:
        driver.save_screenshot(str(path))
    finally:
        driver.set_window_size(1300, 2000)


@functools.lru_cache(maxsize=None)
def _ids(path):
    """Every id of an HTML file: the targets of its fragment links."""
    return frozenset(re.findall(r'\bid="([^"]+)"', path.read_text(errors="replace")))


@pytest.mark.parametrize("page", PAGES)
def test_page_is_whole(page, server, browser):
    browser.get_log("performance")
    browser.get_log("browser")
    browser.get(server + page)
    assert browser.execute_async_script(WAIT_FOR_MATHJAX), f"{page}: MathJax did not start"
    facts = browser.execute_script(PAGE_FACTS)
    _full_page_screenshot(browser, SHOTS / (page.replace("/", "__")[:-5] + ".png"))

    errors = [e["message"] for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, f"{page}: console errors: {errors}"
    problems = _network_problems(browser, server)
    assert not problems, f"{page}: {problems}"
    assert facts["typeset"] == facts["math"], f"{page}: raw TeX left: {facts['rawTex']}"
    if not page.endswith("api.html"):   # the API reference's signatures may be long
        assert not facts["scrolled"], f"{page}: cut off behind a scrollbar: {facts['scrolled']}"
    broken = [src for src, complete, width in facts["images"] if not (complete and width > 0)]
    assert not broken, f"{page}: images not loaded: {broken}"
    if not page.endswith("api.html"):
        prose = " ".join(facts["prose"].split())
        # numbers for people carry no exponent letters (6.6 × 10⁻⁵, 66 µ, not 6.6e-05)
        exponent = re.findall(r".{0,40}\b\d+(?:\.\d+)?e[+-]?\d+\b", prose)
        assert not exponent, f"{page}: a number with an exponent letter: {exponent[:3]}"
        # TeX outside an equation is printed as typed
        tex = re.findall(r".{0,40}(?:\$\\|\\(?:frac|omega|pm|mathrm|sqrt|cdot|times)\b).{0,20}",
                         prose)
        assert not tex, f"{page}: raw TeX in the text: {tex[:3]}"
        # nothing the text relies on is folded away
        folded = re.findall(r"(?:Show|Hide) code cell \w+", prose)
        assert not folded, f"{page}: content behind a fold: {folded[:3]}"
        assert not facts["dropdowns"], f"{page}: a folded box: {facts['dropdowns']}"
        # the project's reference notes are not the reader's: the book cites their sources
        assert "parameters.md" not in prose, f"{page}: cites parameters.md"
    # the reader's text is the current answer: the book's history is in the commit log
    history = re.findall(r"[^.]*\b(?:earlier|previous|former) (?:edition|version)\b[^.]*",
                         facts["text"], re.I)
    assert not history, f"{page}: edit history in the text: {history[:2]}"

    page_url = browser.current_url          # index.html redirects to the first chapter
    for href in facts["links"]:
        target = urlparse(urljoin(page_url, href))
        if f"{target.scheme}://{target.netloc}/" != server:
            continue                                  # external links are not followed
        path = HTML / unquote(target.path.lstrip("/"))
        if path.is_dir():
            path = path / "index.html"
        assert path.exists(), f"{page}: broken link {href}"
        if target.fragment and path.suffix == ".html":
            assert unquote(target.fragment) in _ids(path), f"{page}: no anchor for {href}"


# The PDF's page body as ``make pdf`` prints it, in CSS pixels.
PRINT_WIDTH_PX = round(page.body()[0])
SMALLEST_PRINTED_PT = 9.0
# A text of a matplotlib SVG drawn as paths: its glyphs scaled by size / 100.
_SVG_TEXT = re.compile(r'<g id="text_\d+">\s*(?:<!--(.*?)-->)?(.*?)scale\(([\d.]+) -[\d.]+\)', re.S)


def _svg_texts(path):
    """A figure's width [pt] and each text's (size [pt], words) in it."""
    svg = path.read_text(errors="replace")
    width = float(re.search(r'<svg[^>]*\bwidth="([\d.]+)pt"', svg).group(1))
    return width, [(100 * float(m.group(3)), " ".join((m.group(1) or "").split())[:40])
                   for m in _SVG_TEXT.finditer(svg)]


@pytest.mark.parametrize("page", [p for p in PAGES if p.startswith("notebooks/")
                                  or p == "book/intro.html"])
def test_figures_are_legible_on_paper(page, server, browser):
    # Each figure laid out as the PDF prints it; its smallest text, scaled with
    # the figure to the width it is shown at, at least 9 pt on paper.
    browser.execute_cdp_cmd("Emulation.setEmulatedMedia", {"media": "print"})
    browser.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                            {"width": PRINT_WIDTH_PX, "height": 1000, "deviceScaleFactor": 1,
                             "mobile": False})
    try:
        browser.get(server + page)
        shown = browser.execute_script(
            "return Array.from(document.querySelectorAll('.bd-article img'))"
            ".map(i => [i.getAttribute('src'), i.getBoundingClientRect().width])")
    finally:
        browser.execute_cdp_cmd("Emulation.clearDeviceMetricsOverride", {})
        browser.execute_cdp_cmd("Emulation.setEmulatedMedia", {"media": ""})
    small, svgs, read = [], 0, 0
    for src, width_px in shown:
        path = (HTML / page).parent / unquote(src)
        if path.suffix != ".svg":
            continue
        width_pt, texts = _svg_texts(path.resolve())
        svgs, read = svgs + 1, read + bool(texts)
        on_paper = 0.75 * width_px / width_pt            # printed pt per figure pt
        small += [(round(size * on_paper, 1), words, path.name[:10]) for size, words in texts
                  if size * on_paper < SMALLEST_PRINTED_PT - 0.05]
    assert read == svgs, f"{page}: the text of {svgs - read} of {svgs} figures was not found"
    assert not small, f"{page}: text under {SMALLEST_PRINTED_PT:g} pt on paper: {sorted(set(small))[:6]}"


PDF = ROOT / "_build" / "lra-book.pdf"


def test_the_pdf_has_every_chapter():
    if not PDF.exists():
        if REQUIRED:
            pytest.fail("the PDF is not built (make pdf)")
        pytest.skip("the PDF is not built (make pdf)")
    from pypdf import PdfReader

    from lra_lib.book.build import book_pages
    reader = PdfReader(str(PDF))
    titles = [item.title for item in reader.outline]
    from lra_lib.book.build import APPENDIX_PAGES
    pages = [p for p in book_pages(ROOT) if p not in APPENDIX_PAGES]
    assert len(titles) == len(pages)
    import unicodedata
    from html import unescape
    text = " ".join(page.extract_text() or "" for page in reader.pages)
    text = " ".join(unicodedata.normalize("NFKC", text).split())      # ligatures, line breaks
    for page, title in zip(pages, titles):
        html = (HTML / f"{page}.html").read_text(errors="replace")
        name = unescape(re.search(r"<title>(.*?)</title>", html, re.S).group(1))
        name = name.split(" — ")[0].strip()
        assert title == name, (page, title, name)
        assert " ".join(unicodedata.normalize("NFKC", name).split())[:25] in text, \
            f"the PDF lacks {page}"
    assert "\\frac" not in text and "\\begin{" not in text       # every equation typeset
    assert len(reader.pages) > len(pages)


API_PDF = ROOT / "_build" / "lra-api.pdf"


def _pdf_or_skip(path):
    if not path.exists():
        if REQUIRED:
            pytest.fail(f"{path.name} is not built (make pdf)")
        pytest.skip(f"{path.name} is not built (make pdf)")
    from pypdf import PdfReader
    return PdfReader(str(path))


# A page's body as Chromium prints it, from the page's foot. [pt]
BODY_BOTTOM = page.PAGE_MARGIN_IN * 72
BODY_TOP = BODY_BOTTOM + page.body(72)[1]
#: A page that does not end its chapter fills at least this share of its body. [-]
FILLED_SHARE = 0.4
#: A chapter's last page holds more than two lines of text (a line is 2 % of a body). [-]
LAST_PAGE_SHARE = 0.06
_PAINTS = {"S", "s", "f", "F", "f*", "B", "B*", "b", "b*"}


def _product(m, n):
    a, b, c, d, e, f = m
    p, q, r, s, t, u = n
    return (a * p + b * r, a * q + b * s, c * p + d * r, c * q + d * s,
            e * p + f * r + t, e * q + f * s + u)


def _heights(stream, resources, reader, ctm=(1, 0, 0, 1, 0, 0), depth=0):
    """The heights [pt] of everything a content stream marks: each glyph run's
    baseline, each stroked or filled path's points (a clip, or a white fill,
    marks nothing), each image's corners; forms (Chromium's figures) followed."""
    from pypdf.generic import ContentStream

    def at(m, x, y):
        return m[1] * x + m[3] * y + m[5]

    out, saved, path, white = [], [], [], False
    text = line = (1, 0, 0, 1, 0, 0)
    leading = 0.0
    for operands, op in ContentStream(stream, reader).operations:
        op = op.decode() if isinstance(op, bytes) else op
        v = [float(x) for x in operands] if op in ("cm", "m", "l", "c", "v", "y", "re", "Tm",
                                                   "Td", "TD", "TL") else None
        if op == "q":
            saved.append((ctm, white))
        elif op == "Q" and saved:
            ctm, white = saved.pop()
        elif op == "cm":
            ctm = _product(tuple(v), ctm)
        elif op in ("rg", "g", "sc", "scn"):
            try:
                white = bool(operands) and all(float(x) >= 0.99 for x in operands)
            except (TypeError, ValueError):
                white = False
        elif op in ("m", "l", "c", "v", "y"):
            path += [at(ctm, v[i], v[i + 1]) for i in range(0, len(v), 2)]
        elif op == "re":
            path += [at(ctm, v[0], v[1]), at(ctm, v[0] + v[2], v[1] + v[3])]
        elif op in _PAINTS:
            out += [] if white and op in ("f", "F", "f*") else path
            path = []
        elif op == "n":
            path = []
        elif op == "BT":
            text = line = (1, 0, 0, 1, 0, 0)
        elif op == "Tm":
            text = line = tuple(v)
        elif op in ("Td", "TD"):
            text = line = _product((1, 0, 0, 1, v[0], v[1]), line)
            leading = -v[1] if op == "TD" else leading
        elif op == "TL":
            leading = v[0]
        elif op in ("T*", "'", '"'):
            text = line = _product((1, 0, 0, 1, 0, -leading), line)
        if op in ("Tj", "TJ", "'", '"'):
            out.append(at(_product(text, ctm), 0, 0))
        elif op == "Do":
            xobject = resources["/XObject"][operands[0]].get_object()
            if xobject["/Subtype"] == "/Image":
                out += [at(ctm, 0, 0), at(ctm, 1, 1)]
            elif depth < 8:
                matrix = tuple(float(x) for x in xobject.get("/Matrix", (1, 0, 0, 1, 0, 0)))
                out += _heights(xobject, xobject.get("/Resources", resources), reader,
                                _product(matrix, ctm), depth + 1)
    return out


def _filled(page, reader):
    """The share of a printed page's body its content fills, from its top down."""
    ys = [y for y in _heights(page.get_contents(), page["/Resources"], reader)
          if BODY_BOTTOM < y <= BODY_TOP + 1]
    return (BODY_TOP - min(ys)) / (BODY_TOP - BODY_BOTTOM) if ys else 0.0


def test_no_page_is_left_mostly_empty():
    """A figure, a table or a box too tall for what is left of a page moves to the
    next; none may leave the page before it mostly empty, except at a chapter's end,
    and no chapter's last page holds only a line or two."""
    reader = _pdf_or_skip(PDF)
    starts = {reader.get_destination_page_number(item) for item in reader.outline}
    n = len(reader.pages)
    filled = [_filled(page, reader) for page in reader.pages]
    empty = [(k + 1, round(share, 2)) for k, share in enumerate(filled)
             if k + 1 < n and k + 1 not in starts and share < FILLED_SHARE]
    assert not empty, f"pages (number, share filled) less than {FILLED_SHARE:.0%} full " \
                      f"that do not end a chapter: {empty}"
    stub = [(k + 1, round(share, 2)) for k, share in enumerate(filled)
            if k + 1 < n and k + 1 in starts and share < LAST_PAGE_SHARE]
    assert not stub, f"chapters' last pages (number, share filled) holding two lines or " \
                     f"fewer: {stub}"


@pytest.mark.parametrize("path", [PDF, API_PDF], ids=["book", "api"])
def test_the_pdf_stands_alone(path):
    """No link into the building machine's files; internal links go to pages of
    the PDF; every page has the build stamp and its page number; no blank page."""
    reader = _pdf_or_skip(path)
    n = len(reader.pages)
    internal = 0
    for k, page in enumerate(reader.pages):
        text = " ".join((page.extract_text() or "").split())
        assert f"page {k + 1} of {n}" in text, f"{path.name}: page {k + 1} has no page number"
        assert "Built " in text and "lra_lib" in text, f"{path.name}: page {k + 1} has no stamp"
        assert len(text) > len(f"page {k + 1} of {n}") + 80 or page.get("/Resources", {}).get(
            "/XObject"), f"{path.name}: page {k + 1} is blank"
        for ref in page.get("/Annots") or []:
            annot = ref.get_object()
            action = annot.get("/A")
            action = action.get_object() if action is not None else {}
            uri = str(action.get("/URI", ""))
            assert not uri.startswith("file:"), f"{path.name}: page {k + 1} links to {uri}"
            internal += action.get("/S") == "/GoTo" or "/Dest" in annot
    if path == PDF:
        assert internal > 50            # the chapters' cross-references and citations
    from lra_lib.book.build import book_title
    assert reader.metadata.title and reader.metadata.title.startswith(book_title(ROOT))


def test_the_api_reference_is_outside_the_books_pdf():
    book = _pdf_or_skip(PDF)
    api = _pdf_or_skip(API_PDF)
    assert "API reference" not in [item.title for item in book.outline]
    assert [item.title for item in api.outline] == ["API reference"]
    assert len(api.pages) > 20 and len(book.pages) < 150


def test_every_chapter_has_a_page():
    for md in (ROOT / "notebooks").glob("*.md"):
        assert f"notebooks/{md.stem}.html" in PAGES, md.stem


def test_references_are_labelled_as_the_text_cites_them():
    html = (HTML / "book" / "references.html").read_text(errors="replace")
    labels = [re.sub(r"<[^>]+>", "", m) for m in re.findall(
        r'<span class="label">((?:<span class="fn-bracket">.</span>|[^<])*)</span>', html)]
    assert labels, "no bibliography labels found"
    for label in labels:                       # [Brisben et al. 1999], [Qualcomm n.d.]
        assert re.fullmatch(r"\[?[A-Z][^\[\]{}]* (\d{4}|n\.d\.)\]?", label.strip()), label
    assert labels == sorted(labels, key=str.lower)   # by author, then year
