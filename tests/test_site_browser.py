"""The built site, opened page by page in a real headless browser.

Serves ``_build/html`` on 127.0.0.1 and opens every page in Debian's
Chromium (``/usr/bin/chromium``) through Playwright, never a downloaded
browser. For each page: every image loads, every local request succeeds,
no request leaves the machine, the console shows no JavaScript error,
MathJax has typeset every equation (no raw TeX left), and a full-page
screenshot is saved under ``_build/screenshots/``. Chapter pages must show
numbered figures with captions.

Run ``make book`` first (``make test`` does it when the site is missing).
"""
from __future__ import annotations

import functools
import http.server
import os
import re
import shutil
import threading
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
SITE = Path(os.environ.get("DECOUPLING_SITE", ROOT / "_build" / "html"))
SHOTS = ROOT / "_build" / "screenshots"
#: DECOUPLING_SCREENSHOTS=full saves whole pages (slow on the long pages:
#: 14 s for the API page); by default the first screen of each page
FULL_PAGE = os.environ.get("DECOUPLING_SCREENSHOTS", "") == "full"
CHROMIUM = os.environ.get("CHROMIUM", shutil.which("chromium") or "/usr/bin/chromium")

#: minimum number of numbered figures on each chapter page
CHAPTER_FIGURES = {
    "ch1_gravimeter": 20,
    "ch2_analytical_model": 3,
    "ch3_planar_stiffness": 2,
    "ch4_spatial_stiffness": 2,
    "ch5_stewart_platform": 10,
    "actuator_placement": 1,
    "stewart_design": 5,
}

if not Path(CHROMIUM).exists():
    pytest.skip(f"no Chromium browser at {CHROMIUM} (install Debian's "
                "'chromium' package to run the browser test)",
                allow_module_level=True)

playwright_sync = pytest.importorskip("playwright.sync_api")


def _pages():
    if not (SITE / "index.html").is_file():
        return []
    pages = sorted(p.relative_to(SITE).as_posix() for p in SITE.glob("book/*.html"))
    return pages + ["genindex.html", "search.html"]


PAGES = _pages()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # keep pytest's output clean
        pass


@pytest.fixture(scope="module")
def server():
    if not PAGES:
        pytest.fail(f"no built site in {SITE}: run `make book` first")
    handler = functools.partial(_QuietHandler, directory=str(SITE))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()


@pytest.fixture(scope="module")
def browser():
    with playwright_sync.sync_playwright() as p:
        b = p.chromium.launch(
            executable_path=CHROMIUM, headless=True,
            args=["--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync"])
        yield b
        b.close()


def test_site_has_every_chapter():
    names = {Path(p).stem for p in PAGES}
    missing = set(CHAPTER_FIGURES) - names
    assert not missing, f"chapters missing from the built site: {missing}"
    assert "api" in names


@pytest.mark.parametrize("page_path", PAGES)
def test_page_renders(server, browser, page_path):
    SHOTS.mkdir(parents=True, exist_ok=True)
    ctx = browser.new_context(viewport={"width": 1280, "height": 900})
    page = ctx.new_page()
    errors, failed, foreign = [], [], []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("requestfailed", lambda r: failed.append(f"{r.url} ({r.failure})"))

    def on_response(resp):
        if resp.status >= 400:
            failed.append(f"{resp.url} (HTTP {resp.status})")
    page.on("response", on_response)

    def route(r):
        if r.request.url.startswith(server) or r.request.url.startswith("data:"):
            r.continue_()
        else:
            foreign.append(r.request.url)
            r.abort()
    page.route("**/*", route)

    page.goto(f"{server}/{page_path}", wait_until="load")
    page.wait_for_load_state("networkidle")
    # MathJax 3: wait until its start-up typesetting has finished
    n_math = page.evaluate("document.querySelectorAll('.math.notranslate').length")
    if n_math:
        page.wait_for_function("window.MathJax && MathJax.startup && MathJax.startup.promise",
                               timeout=30_000)
        page.evaluate("MathJax.startup.promise.then(() => true)")
    page.screenshot(path=str(SHOTS / (page_path.replace("/", "_") + ".png")),
                    full_page=FULL_PAGE)

    broken = page.evaluate(
        "Array.from(document.images).filter(i => !(i.complete && i.naturalWidth > 0))"
        ".map(i => i.getAttribute('src'))")
    assert not broken, f"images that did not load: {broken}"
    assert not failed, f"failed requests: {failed}"
    assert not foreign, f"requests leaving the machine: {foreign}"
    assert not errors, f"console errors: {errors}"

    if n_math:
        raw = page.evaluate(r"""() => Array.from(document.querySelectorAll('.math.notranslate'))
            .filter(el => !el.querySelector('mjx-container'))
            .map(el => el.textContent.slice(0, 80))""")
        assert not raw, f"equations left as raw TeX: {raw[:5]}"
        errs = page.evaluate("document.querySelectorAll('mjx-merror, [data-mjx-error]').length")
        assert errs == 0, f"{errs} equations with TeX errors"

    stem = Path(page_path).stem
    if stem in CHAPTER_FIGURES:
        figs = page.evaluate("""Array.from(document.querySelectorAll('figure')).map(f => {
            const c = f.querySelector('figcaption');
            const i = f.querySelector('img');
            return {caption: c ? c.innerText : '', img: !!i};})""")
        numbered = [f for f in figs if re.match(r"\s*Fig\. ?\d+(\.\d+)?", f["caption"]) and f["img"]]
        assert len(numbered) >= CHAPTER_FIGURES[stem], (
            f"{stem}: {len(numbered)} numbered figures with image and caption, "
            f"expected at least {CHAPTER_FIGURES[stem]}")
        assert all(len(f["caption"]) > 12 for f in numbered), "a caption is empty"
    ctx.close()
