"""The built documentation site, read as HTML: links, cross-references and markup.

* every internal link and resource resolves (the file, and the ``#fragment`` in it);
* every link into another project's documentation (intersphinx, from the offline
  inventories in ``docs/_intersphinx``) is a URL that the inventory lists, spelled out
  (Sphinx expands ``$`` only at the end of an inventory URI, so a ``generated/$.html``
  entry used to give dead links such as ``.../generated/$.html``);
* no page shows raw Markdown table markup (``| a | b |`` lines, ``|---|`` rules) as text;
* on the pages written for users (everything outside ``api/``) every Python role is a link:
  Sphinx renders a role whose target it cannot find as unlinked code, silently when
  ``nitpicky`` is off, so a misspelt ``{func}`ayd_ss.nmv_mnay``` would pass unnoticed;
* every guide page links the names in its prose to the API reference.

The site is ``docs/_build/html`` (``.ci/run`` builds it before the tests; outside CI the
``site`` fixture of ``test_browser.py`` builds it when missing).
"""

from __future__ import annotations

import re
import zlib
from html.parser import HTMLParser
from pathlib import Path

import pytest

from tests.test_browser import broken_links, site  # noqa: F401  (site is a fixture)

ROOT = Path(__file__).resolve().parents[1]
INVENTORIES = ROOT / "docs" / "_intersphinx"
# base URL of each offline inventory, as in docs/conf.py's intersphinx_mapping
_CONF = (ROOT / "docs" / "conf.py").read_text(encoding="utf-8")
BASES = dict(re.findall(r'"(\w+)": "(https://[^"]+/)"', _CONF))
_ROW = re.compile(r"^\s*\|.*\|.*\|\s*$|^\s*\|?\s*:?-{3,}:?\s*\|")
_BLOCK = {"p", "div", "li", "tr", "br", "h1", "h2", "h3", "h4", "section", "table"}
_SKIP = {"pre", "code", "script", "style", "textarea"}
# MyST role markup left as text (a role in text that is not parsed as MyST, e.g. raw HTML)
_RAW_ROLE = re.compile(r"\{(?:py:)?(?:func|class|meth|mod|data|attr|exc|obj|ref|doc|term|math)\}`")
# a Python role as Sphinx writes it: resolved, the <code> is the first child of an <a>
_XREF = re.compile(r'(<a\s[^>]*>\s*)?<code class="xref py[^"]*"[^>]*>(.*?)</code>', re.S)
_API_LINK = re.compile(r'<a class="reference internal" href="(?:\.\./)*api/[^"]*"[^>]*>'
                       r'\s*<code class="xref py')


def inventory_urls() -> set[str]:
    """Every URL the offline inventories point to (the ``$`` abbreviation expanded)."""
    urls = set()
    for name, base in BASES.items():
        data = (INVENTORIES / f"{name}.inv").read_bytes()
        body = zlib.decompress(data.split(b"zlib.\n", 1)[1]).decode()
        for line in body.splitlines():
            m = re.match(r"(\S+)\s+\S+:\S+\s+-?\d+\s+(\S+)", line)
            if m:
                key, uri = m.groups()
                urls.add(base + (uri[:-1] + key if uri.endswith("$") else uri))
    return urls


class _Page(HTMLParser):
    """External links, and the text outside code, scripts and rendered math."""

    def __init__(self):
        super().__init__()
        self.external: list[str] = []
        self.text: list[str] = []
        self._skip = 0
        self._stack: list[bool] = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "a" and (a.get("href") or "").startswith(("http://", "https://")):
            self.external.append(a["href"])
        if tag in _BLOCK:
            self.text.append("\n")
        if tag in ("br", "img", "meta", "link", "input", "hr", "wbr", "source"):
            return  # void elements have no end tag
        skip = tag in _SKIP or "math" in (a.get("class") or "").split()
        self._stack.append(skip)
        self._skip += skip

    def handle_endtag(self, tag):
        if self._stack:
            self._skip -= self._stack.pop()

    def handle_data(self, data):
        if not self._skip:
            self.text.append(data)


def read_page(path: Path) -> _Page:
    p = _Page()
    p.feed(path.read_text(encoding="utf-8", errors="replace"))
    return p


def raw_roles(page: _Page) -> list[str]:
    text = "".join(page.text)
    return [text[max(0, m.start() - 30):m.end() + 30] for m in _RAW_ROLE.finditer(text)]


def raw_table_lines(page: _Page) -> list[str]:
    return [ln.strip() for ln in "".join(page.text).splitlines() if _ROW.match(ln)]


def bad_references(page: _Page, known: set[str]) -> list[str]:
    bad = []
    for href in page.external:
        if "$" in href:
            bad.append(f"{href} (an unexpanded '$')")
        elif any(href.startswith(base) for base in BASES.values()) and href not in known:
            bad.append(f"{href} (not in the offline inventories)")
    return bad


def unlinked_roles(html: str) -> list[str]:
    """The text of every Python role on a page that is not a link."""
    return [re.sub(r"<[^>]+>", "", m.group(2)) for m in _XREF.finditer(html) if not m.group(1)]


def _pages(site: Path) -> list[Path]:  # noqa: F811
    return sorted(p for p in site.rglob("*.html") if "_static" not in p.relative_to(site).parts)


# ---------------------------------------------------------------------------------------
# The checkers can fail
# ---------------------------------------------------------------------------------------
def test_checkers_find_raw_tables_and_dead_references(tmp_path):
    page = tmp_path / "p.html"
    page.write_text(
        "<p>| k (N/m) | point | NMV |</p><p>|---|---|</p><pre>| in code | is fine |</pre>"
        "<span class='math'>\\lvert a | b | c \\rvert</span>"
        "<p><a href='https://python-control.readthedocs.io/en/latest/generated/$.html'>x</a>"
        "<a href='https://numpy.org/doc/stable/reference/generated/numpy.nothing.html'>y</a>"
        "<a href='https://example.org/a'>z</a></p>")
    parsed = read_page(page)
    assert raw_table_lines(parsed) == ["| k (N/m) | point | NMV |", "|---|---|"]
    page.write_text("<p>checked against {func}`nmv <ayd_ss.nmv>`</p><pre>{func}`x`</pre>")
    assert len(raw_roles(read_page(page))) == 1
    bad = bad_references(parsed, inventory_urls())
    assert len(bad) == 2 and "'$'" in bad[0] and "not in the offline" in bad[1]


def test_checker_finds_unlinked_roles():
    html = ('<p><a class="reference internal" href="../api/generated/ayd_ss.nmv.html" '
            'title="ayd_ss.nmv"><code class="xref py py-func docutils literal notranslate">'
            '<span class="pre">nmv</span></code></a> and <code class="xref py py-func docutils'
            ' literal notranslate"><span class="pre">nmv_mnay</span></code></p>')
    assert unlinked_roles(html) == ["nmv_mnay"]
    assert len(_API_LINK.findall(html)) == 1


def test_inventories_spell_out_every_url():
    urls = inventory_urls()
    assert len(urls) > 50
    assert not [u for u in urls if "$" in u]
    assert "https://python-control.readthedocs.io/en/latest/generated/control.StateSpace.html" \
        in urls


# ---------------------------------------------------------------------------------------
# The built site
# ---------------------------------------------------------------------------------------
def test_no_dead_internal_links(site):  # noqa: F811
    cache: dict = {}
    pages = _pages(site)
    assert len(pages) > 20
    bad = [f"{p.relative_to(site)}: {b}" for p in pages for b in broken_links(p, site, cache)]
    assert not bad, f"{len(bad)} dead internal links, e.g. {bad[:10]}"


def test_cross_references_resolve_to_inventory_targets(site):  # noqa: F811
    known = inventory_urls()
    bad, n = [], 0
    for p in _pages(site):
        page = read_page(p)
        n += sum(any(h.startswith(b) for b in BASES.values()) for h in page.external)
        bad += [f"{p.relative_to(site)}: {b}" for b in bad_references(page, known)]
    assert n > 20, f"only {n} links into other projects' documentation"
    assert not bad, f"{len(bad)} dead cross-references, e.g. {bad[:10]}"


def test_no_raw_table_markup(site):  # noqa: F811
    bad = [f"{p.relative_to(site)}: {line[:100]}" for p in _pages(site)
           for line in raw_table_lines(read_page(p))]
    assert not bad, f"{len(bad)} lines of raw table markup, e.g. {bad[:10]}"


def test_no_raw_role_markup(site):  # noqa: F811
    bad = [f"{p.relative_to(site)}: {t!r}" for p in _pages(site) for t in raw_roles(read_page(p))]
    assert not bad, f"{len(bad)} MyST roles shown as text, e.g. {bad[:10]}"


def test_roles_on_user_pages_are_links(site):  # noqa: F811
    bad = [f"{p.relative_to(site)}: {t}" for p in _pages(site)
           if p.relative_to(site).parts[0] != "api"
           for t in unlinked_roles(p.read_text(encoding="utf-8"))]
    assert not bad, f"{len(bad)} Python roles that link nowhere, e.g. {bad[:10]}"


def test_guides_link_their_names_to_the_api(site):  # noqa: F811
    guides = sorted(p for p in (site / "guide").glob("*.html") if p.name != "index.html")
    assert len(guides) >= 8
    few = {p.name: n for p in guides
           if (n := len(_API_LINK.findall(p.read_text(encoding="utf-8")))) < 5}
    assert not few, f"guide pages with fewer than 5 links from their prose to the API: {few}"


@pytest.mark.parametrize("page", ["notebooks/03_paper_study.html", "guide/comfort.html",
                                  "validation.html"])
def test_tables_render(site, page):  # noqa: F811
    html = (site / page).read_text(encoding="utf-8")
    assert html.count("<table") >= 1, f"{page} has no table"


def test_notebook_pages_show_their_figures(site):  # noqa: F811
    # an executed notebook's figures are images on its page, and each gallery thumbnail
    # is that notebook's own first figure (not a stand-in shared by all)
    import hashlib

    pages = sorted((site / "notebooks").glob("[0-9][0-9]_*.html"))
    assert pages
    for page in pages:
        html = page.read_text(encoding="utf-8")
        assert re.search(r'<img[^>]+src="[^"]+\.png"', html), f"{page.name} has no figure"
    thumbs = sorted((site / "_images").glob("gallery-*.png"))
    assert len(thumbs) == len(pages)
    digests = {hashlib.sha256(t.read_bytes()).hexdigest() for t in thumbs}
    assert len(digests) == len(thumbs), "gallery thumbnails are copies of one picture"
