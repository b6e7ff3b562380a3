"""The documentation site, opened page by page in headless Chromium with no network.

`make docs-check` runs this (it needs Debian's ``chromium`` and ``chromium-driver``; ``.ci/run``
installs them). The site is built in strict mode into a temporary folder (or taken from
``TTR_SITE_DIR``), served on 127.0.0.1, and every page is checked for:

* no console errors;
* every formula typeset: MathML rendered with a size, no ``arithmatex`` element or raw TeX left;
* every image loaded;
* every internal link resolving to a file of the site, and its ``#anchor`` to an id there;
* and the search box returning a result for "solver".
"""

from __future__ import annotations

import functools
import http.server
import os
import re
import shutil
import subprocess
import sys
import threading
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

pytestmark = pytest.mark.browser
ROOT = Path(__file__).resolve().parents[2]
CHROMIUM, DRIVER = shutil.which("chromium") or "/usr/bin/chromium", shutil.which("chromedriver") or "/usr/bin/chromedriver"
PAGE_CHECK = """
const out = {math: 0, unsized: [], leftover: [], images: [], links: []};
for (const m of document.querySelectorAll('article math')) {
  out.math += 1;
  const box = m.getBoundingClientRect();
  if (!(box.width > 0 && box.height > 0)) out.unsized.push(m.textContent.slice(0, 60));
}
for (const e of document.querySelectorAll('.arithmatex')) out.leftover.push(e.textContent.slice(0, 60));
const article = document.querySelector('article');
if (article) {
  const clone = article.cloneNode(true);
  clone.querySelectorAll('pre, code, math').forEach(e => e.remove());
  const text = clone.textContent;
  for (const token of ['$$', '\\\\[', '\\\\begin{']) {
    const i = text.indexOf(token);
    if (i >= 0) out.leftover.push(text.slice(Math.max(0, i - 40), i + 40));
  }
}
for (const pre of document.querySelectorAll('article pre')) {  // display math that fell into a code block
  if (pre.textContent.includes('$$')) out.leftover.push('code block: ' + pre.textContent.slice(0, 60));
}
out.lists = Array.from(document.querySelectorAll('article ol')).map(ol => ol.children.length);
for (const img of document.images) if (!(img.complete && img.naturalWidth > 0)) out.images.push(img.src);
for (const a of document.querySelectorAll('a[href]')) out.links.push(a.href);
return out;
"""


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """The built site's folder."""
    given = os.environ.get("TTR_SITE_DIR")
    if given:
        return Path(given)
    out = tmp_path_factory.mktemp("site") / "site"
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1")
    build = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--quiet", "-d", str(out)],
                           cwd=ROOT, capture_output=True, text=True, env=env)
    assert build.returncode == 0, build.stderr[-3000:]
    return out


@pytest.fixture(scope="module")
def server(site):
    """An HTTP server for the site on a free loopback port; yields its base URL."""
    handler = functools.partial(_QuietHandler, directory=str(site))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}/"
    httpd.shutdown()
    httpd.server_close()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # noqa: ANN002
        pass


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    """Headless Chromium through Debian's chromedriver, with its background networking off."""
    webdriver = pytest.importorskip("selenium.webdriver")
    if not (Path(CHROMIUM).exists() and Path(DRIVER).exists()):
        pytest.fail("the browser test needs Debian's chromium and chromium-driver: "
                    "apt-get install -y chromium chromium-driver (.ci/run does it)")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--disable-dev-shm-usage", f"--user-data-dir={tmp_path_factory.mktemp('chromium')}"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    from selenium.webdriver.chrome.service import Service

    driver = webdriver.Chrome(options=options, service=Service(DRIVER))
    driver.set_page_load_timeout(30)
    yield driver
    driver.quit()


def _pages(site: Path) -> list[str]:
    return sorted(p.relative_to(site).as_posix() for p in site.rglob("index.html") if "repo" not in p.parts)


def _target(site: Path, base: str, url: str) -> tuple[Path, str] | None:
    """The site file and the anchor an internal link points to; None for an outside link."""
    if not url.startswith(base):
        return None
    parts = urlsplit(url)
    path = site / unquote(parts.path).lstrip("/")
    if path.is_dir() or parts.path.endswith("/"):
        path = path / "index.html"
    return path, unquote(parts.fragment)


def test_every_page_renders_its_math_images_and_links(site, server, browser):
    pages = _pages(site)
    assert len(pages) > 30
    problems, formulas, ids = [], 0, {}
    for page in pages:
        browser.get(server + page)
        found = browser.execute_script(PAGE_CHECK)
        errors = [e["message"] for e in browser.get_log("browser") if e["level"] == "SEVERE"]
        formulas += found["math"]
        for kind in ("unsized", "leftover", "images"):
            problems += [f"{page}: {kind}: {item}" for item in found[kind]]
        problems += [f"{page}: console: {message}" for message in errors]
        for url in found["links"]:
            target = _target(site, server, url)
            if target is None:
                continue
            path, anchor = target
            if not path.is_file():
                problems.append(f"{page}: broken link {url}")
            elif anchor and path.suffix == ".html":
                if path not in ids:
                    ids[path] = set(re.findall(r'\bid="([^"]+)"', path.read_text(errors="replace")))
                if anchor not in ids[path]:
                    problems.append(f"{page}: link {url}: no #{anchor} there")
        if page == "concepts/index.html":  # the numbered list holds both steps, each with its formula
            items = browser.execute_script(
                "return Array.from(document.querySelectorAll('article ol')[0].children)"
                ".map(li => li.querySelectorAll('math').length)")
            if items != [1, 1]:
                problems.append(f"{page}: the method's numbered list is broken: formulas per item {items}")
    assert not problems, "\n".join(problems[:50])
    assert formulas >= 2  # concepts.md's two display formulas at least


def test_search_finds_solver(server, browser):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support import expected_conditions
    from selenium.webdriver.support.ui import WebDriverWait

    browser.get(server)
    browser.find_element(By.CSS_SELECTOR, "label.md-search__icon, .md-header__button[for='__search']").click()
    box = WebDriverWait(browser, 10).until(expected_conditions.element_to_be_clickable((By.CSS_SELECTOR,
                                                                                      "input.md-search__input")))
    from selenium.common.exceptions import StaleElementReferenceException

    box.send_keys("solver")

    def first_result(driver):  # the list re-renders while the query is typed: read it again until it settles
        items = driver.find_elements(By.CSS_SELECTOR, ".md-search-result__item")
        text = items[0].text.lower() if items else ""
        return text if "solver" in text else None

    text = WebDriverWait(browser, 20, ignored_exceptions=(StaleElementReferenceException,)).until(first_result)
    assert "solver" in text
