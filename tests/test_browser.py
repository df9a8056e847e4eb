"""The built documentation and a generated report, opened in a real browser.

Headless Chromium (the Debian package ``chromium``; ``.ci/run`` installs it) is driven over
the DevTools protocol with a small websocket client: the test loads a page from disk,
waits for its load event and for the network to go quiet, and then checks that

* every ``<img>`` has loaded (``complete`` and a non-zero natural width),
* every link and resource inside the site resolves (the file exists, and so does the
  ``#fragment`` in it), and no request failed,
* the page logged no console error and threw no exception.

It saves a screenshot of each page under ``docs/_build/screenshots/``. A missing Chromium
is a failure, never a skip. The site is ``docs/_build/html`` as ``.ci/run`` builds it
before the tests; when it is missing outside CI the test builds it (notebooks not
executed) into a temporary directory. Besides the pages opened in the browser, every page
of the site is checked for broken internal links by parsing its HTML.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "docs" / "_build"
SITE = BUILD / "html"
SHOTS = BUILD / "screenshots"
# Pages opened in the browser: the index, the equations (MathJax), a guide page (math,
# figures, code), the gallery (thumbnails), executed notebooks (embedded figures, a
# Markdown table output), the API reference and the generated CLI reference.
PAGES = ("index.html", "model.html", "guide/lateral.html", "gallery.html",
         "notebooks/01_model_tour.html", "notebooks/03_paper_study.html", "api/index.html",
         "cli.html")
# The code of the guides and notebooks fits the text column at this window width (no
# sideways scrolling)
CODE_WIDTH_PX = 1400


def _chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    pytest.fail("headless Chromium is needed for the browser test and is not installed: "
                "apt-get install -y chromium (as .ci/run does)", pytrace=False)


# ---------------------------------------------------------------------------------------
# A minimal DevTools-protocol client
# ---------------------------------------------------------------------------------------
class Browser:
    """One headless Chromium with one page, driven over the DevTools websocket."""

    def __init__(self, executable: str, profile: Path):
        import websocket  # websocket-client, in the test extra

        self.proc = subprocess.Popen(
            [executable, "--headless=new", "--no-sandbox", "--disable-gpu",
             "--disable-dev-shm-usage", "--no-first-run", "--no-default-browser-check",
             "--disable-extensions", "--disable-background-networking",
             "--allow-file-access-from-files", "--hide-scrollbars",
             "--window-size=1280,900", "--remote-debugging-address=127.0.0.1",
             "--remote-debugging-port=0", f"--user-data-dir={profile}", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = profile / "DevToolsActivePort"
        deadline = time.monotonic() + 30
        while not port_file.exists() or not port_file.read_text().strip():
            if self.proc.poll() is not None:
                raise RuntimeError(f"chromium exited with code {self.proc.returncode}")
            if time.monotonic() > deadline:
                self.close()
                raise RuntimeError("chromium did not open its DevTools port within 30 s")
            time.sleep(0.05)
        port = int(port_file.read_text().split()[0])
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as r:
            targets = json.load(r)
        page = next(t for t in targets if t.get("type") == "page")
        self.ws = websocket.create_connection(page["webSocketDebuggerUrl"], timeout=30,
                                              suppress_origin=True)
        self._id = 0
        self.events: list[dict] = []
        for domain in ("Page", "Runtime", "Log", "Network"):
            self.call(f"{domain}.enable")

    def call(self, method: str, **params):
        self._id += 1
        self.ws.send(json.dumps({"id": self._id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == self._id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            self.events.append(msg)

    def _pump(self, seconds: float) -> None:
        self.ws.settimeout(seconds)
        try:
            while True:
                self.events.append(json.loads(self.ws.recv()))
        except Exception:  # the websocket timed out: nothing more arrived
            pass
        finally:
            self.ws.settimeout(30)

    def open(self, url: str, *, timeout: float = 30.0, quiet: float = 1.0) -> None:
        """Navigate, wait for the load event, then until no event arrives for ``quiet`` s."""
        self.events.clear()
        self.call("Page.navigate", url=url)
        deadline = time.monotonic() + timeout
        while not any(e.get("method") == "Page.loadEventFired" for e in self.events):
            if time.monotonic() > deadline:
                raise AssertionError(f"{url} did not finish loading within {timeout} s")
            self._pump(0.2)
        n = -1
        while n != len(self.events) and time.monotonic() < deadline:
            n = len(self.events)
            self._pump(quiet)

    def evaluate(self, expression: str):
        res = self.call("Runtime.evaluate", expression=expression, returnByValue=True,
                        awaitPromise=True)
        if "exceptionDetails" in res:
            raise AssertionError(f"evaluating {expression!r}: {res['exceptionDetails']}")
        return res["result"].get("value")

    def screenshot(self, path: Path) -> None:
        height = self.evaluate("document.documentElement.scrollHeight")
        self.call("Emulation.setDeviceMetricsOverride", width=1280,
                  height=int(min(max(height, 900), 6000)), deviceScaleFactor=1, mobile=False)
        data = self.call("Page.captureScreenshot", format="png")["data"]
        self.call("Emulation.clearDeviceMetricsOverride")
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(base64.b64decode(data))

    def problems(self) -> list[str]:
        """Console errors, uncaught exceptions and failed requests since the last open."""
        out = []
        for e in self.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console: " + " ".join(str(a.get("value", a.get("description")))
                                                  for a in p.get("args", [])))
            elif m == "Runtime.exceptionThrown":
                d = p.get("exceptionDetails", {})
                out.append(f"exception: {d.get('exception', {}).get('description') or d}")
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                ent = p["entry"]
                out.append(f"log: {ent.get('text')} {ent.get('url', '')}")
            elif m == "Network.loadingFailed" and not p.get("canceled"):
                out.append(f"request failed: {p.get('errorText')} ({p.get('type')})")
        return out

    def close(self) -> None:
        try:
            self.ws.close()
        except Exception:
            pass
        self.proc.terminate()
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait(10)


# ---------------------------------------------------------------------------------------
# Links inside a site, from the HTML alone
# ---------------------------------------------------------------------------------------
class _Refs(HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids: set[str] = set()
        self.refs: list[tuple[str, str]] = []  # (attribute, value)
        self._last_tag = ""

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "span" and "problematic" in (a.get("class") or "").split():
            # docutils' marker of a markup error, linked to a message it does not render;
            # the -W build fails on any markup error; this guards a site built without -W
            if self.refs and self._last_tag == "a":
                self.refs.pop()
        self._last_tag = tag
        for key in ("id", "name") if tag == "a" else ("id",):
            if a.get(key):
                self.ids.add(a[key])
        for key in ("href", "src"):
            if a.get(key) and not (tag == "link" and key == "href" and
                                   a.get("rel") in ("preconnect", "dns-prefetch")):
                self.refs.append((key, a[key]))


def _parse(path: Path) -> _Refs:
    p = _Refs()
    p.feed(path.read_text(encoding="utf-8", errors="replace"))
    return p


def broken_links(page: Path, root: Path, cache: dict) -> list[str]:
    """Internal links and resources of ``page`` whose file or ``#fragment`` is missing.

    ``cache`` is shared between pages: the ids of each parsed target, and the verdict for
    each (directory, reference) pair (the theme repeats its navigation on every page).
    """
    parsed = _parse(page)
    cache.setdefault(("ids", page), parsed.ids)
    bad = []
    for key, ref in parsed.refs:
        parts = urlsplit(ref)
        if parts.scheme in ("http", "https", "mailto", "data", "javascript") or parts.netloc:
            continue
        memo = ("ref", page.parent if parts.path else page, ref)
        if memo not in cache:
            cache[memo] = _check_ref(page, root, parts, cache)
        if cache[memo]:
            bad.append(f"{key}={ref!r}: {cache[memo]}")
    return bad


def _check_ref(page: Path, root: Path, parts, cache: dict) -> str:
    """Why the reference is broken, or ``""``."""
    target = (page.parent / unquote(parts.path)).resolve() if parts.path else page
    if not target.is_relative_to(root.resolve()):
        return "leaves the site"
    if target.is_dir():
        target = target / "index.html"
    if not target.exists():
        return f"no file {target.relative_to(root.resolve())}"
    if parts.fragment and target.suffix == ".html":
        if ("ids", target) not in cache:
            cache[("ids", target)] = _parse(target).ids
        if unquote(parts.fragment) not in cache[("ids", target)]:
            return f"no id {parts.fragment!r} in {target.name}"
    return ""


# ---------------------------------------------------------------------------------------
# Fixtures
# ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    exe = _chromium()
    b = Browser(exe, tmp_path_factory.mktemp("chromium-profile"))
    yield b
    b.close()


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    if (SITE / "index.html").exists():
        return SITE
    if os.environ.get("CI"):
        pytest.fail("docs/_build/html is missing: .ci/run builds the docs before the tests",
                    pytrace=False)
    out = tmp_path_factory.mktemp("site")
    env = dict(os.environ, AYD_DOCS_NB_EXECUTION="off", PYTHONPATH=str(ROOT))
    subprocess.run([sys.executable, "-m", "sphinx", "-q", "-b", "html", str(ROOT / "docs"),
                    str(out)], check=True, env=env, cwd=ROOT)
    return out


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    from ayd_ss import build_report

    out = tmp_path_factory.mktemp("report")
    # the full report: --quick draws no figures, and the images are what this test checks
    build_report(out, quick=False, jobs=2, progress=False)
    return out / "report.html"


def _check_page(browser: Browser, page: Path, root: Path, shot: Path) -> tuple[list, list]:
    browser.open(page.as_uri())
    browser.screenshot(shot)
    images = browser.evaluate(
        "Array.from(document.images).map(i => [i.currentSrc || i.src, i.complete, "
        "i.naturalWidth])")
    broken = [src[:120] for src, done, width in images if not (done and width > 0)]
    links = browser.evaluate("Array.from(document.querySelectorAll('a[href]'), a => a.href)")
    problems = browser.problems()
    assert not broken, f"{page.name}: images that did not load: {broken}"
    assert not problems, f"{page.name}: {problems}"
    bad = broken_links(page, root, {})
    assert not bad, f"{page.name}: broken links: {bad}"
    return images, links


# ---------------------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------------------
def test_link_checker_finds_broken_links(tmp_path):
    # the checker must be able to fail: a missing file, a missing anchor, an escape
    (tmp_path / "a.html").write_text("<p id='here'>x</p>")
    (tmp_path / "index.html").write_text(
        "<a href='a.html#here'>ok</a><a href='a.html#gone'>no id</a>"
        "<a href='missing.html'>no file</a><img src='../outside.png'>"
        "<a href='https://example.org/x'>external</a><a href='#top'>self</a>")
    bad = broken_links(tmp_path / "index.html", tmp_path, {})
    assert len(bad) == 4, bad
    assert any("no id 'gone'" in b for b in bad) and any("missing.html" in b for b in bad)
    assert any("leaves the site" in b for b in bad) and any("'top'" in b for b in bad)


def test_browser_sees_broken_image_and_console_error(browser, tmp_path):
    page = tmp_path / "bad.html"
    page.write_text("<html><body><img src='nothing.png'>"
                    "<script>console.error('deliberate')</script></body></html>")
    browser.open(page.as_uri())
    images = browser.evaluate("Array.from(document.images).map(i => i.naturalWidth)")
    assert images == [0]
    assert any("deliberate" in p for p in browser.problems())


@pytest.mark.parametrize("name", PAGES)
def test_docs_page_in_browser(browser, site, name):
    page = site / name
    assert page.exists(), f"the site has no {name}"
    images, links = _check_page(browser, page, site, SHOTS / f"{name.replace('/', '_')}.png")
    assert links, f"{name} has no links"
    if name == "index.html":
        assert any("report-nmv-speed" in src for src, *_ in images)
    if name in ("model.html", "guide/lateral.html"):  # MathJax ran, offline, from _static
        n = browser.evaluate("document.querySelectorAll('mjx-container').length")
        assert n > (20 if name == "model.html" else 3), f"MathJax typeset only {n} on {name}"
    if name == "gallery.html":  # a thumbnail per notebook, each one loaded
        thumbs = [src for src, done, width in images if "gallery-" in src and width > 0]
        assert len(thumbs) >= 4, thumbs
    if name == "notebooks/03_paper_study.html":  # the Markdown table output is a table
        assert browser.evaluate("document.querySelectorAll('.cell_output table').length") >= 1
    if name in ("cli.html", "api/index.html"):
        return  # generated reference text (argparse usage lines), not examples to read
    wide = _wide_code(browser)
    assert not wide, f"{name}: code blocks scroll sideways at {CODE_WIDTH_PX} px: {wide[:5]}"


def _wide_code(browser: Browser) -> list[str]:
    """The longest line of each code block of the open page that scrolls sideways."""
    browser.call("Emulation.setDeviceMetricsOverride", width=CODE_WIDTH_PX, height=900,
                 deviceScaleFactor=1, mobile=False)
    wide = browser.evaluate(
        "Array.from(document.querySelectorAll('div.highlight pre'))"
        ".filter(p => p.scrollWidth > p.clientWidth + 1)"
        ".map(p => p.textContent.split('\\n').reduce((a, b) => a.length > b.length ? a : b))")
    browser.call("Emulation.clearDeviceMetricsOverride")
    return wide


def test_code_fits_on_every_user_page(browser, site):
    # every page written for users (not the generated API and CLI reference), not only
    # the ones opened above: examples and printed output fit the column at 1400 px
    pages = sorted(p for p in site.rglob("*.html")
                   if p.relative_to(site).parts[0] not in ("api", "_static", "_modules")
                   and p.name not in ("cli.html", "genindex.html", "search.html",
                                      "py-modindex.html"))
    assert len(pages) > 20
    wide = {}
    for page in pages:
        browser.open(page.as_uri())
        if found := _wide_code(browser):
            wide[str(page.relative_to(site))] = found[:3]
    assert not wide, f"code blocks that scroll sideways at {CODE_WIDTH_PX} px: {wide}"


def test_every_docs_page_has_working_internal_links(site):
    cache: dict = {}
    # _static/ holds the theme's template fragments, not pages
    pages = sorted(p for p in site.rglob("*.html") if "_static" not in p.relative_to(site).parts)
    assert len(pages) > 20
    bad = [f"{p.relative_to(site)}: {b}" for p in pages for b in broken_links(p, site, cache)]
    assert not bad, f"{len(bad)} broken internal links, e.g. {bad[:10]}"


def test_report_in_browser(browser, report):
    images, _ = _check_page(browser, report, report.parent, SHOTS / "report.png")
    assert len(images) >= 13, f"the report shows {len(images)} figures"


if __name__ == "__main__":  # pragma: no cover - a manual look: python tests/test_browser.py
    with tempfile.TemporaryDirectory() as d:
        b = Browser(_chromium(), Path(d))
        try:
            b.open((SITE / "index.html").as_uri())
            b.screenshot(SHOTS / "index.png")
            print(b.problems())
        finally:
            b.close()
