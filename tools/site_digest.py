"""What a built site holds, page by page, to compare two builds.

    .venv/bin/python tools/site_digest.py _build/html > a.txt
    (change the build) ... site_digest.py _build/html > b.txt; diff a.txt b.txt

For every page of ``book/``: its title, its numbered sections, its figures
and tables (number and caption), the number of images, and a hash of the
page's text (image file names and element ids left out), so that a changed
sentence or number shows as a changed hash. Two builds of the same sources
must give the same digest, whatever the build's parallelism or caching.
"""
from __future__ import annotations

import hashlib
import html
import pathlib
import re
import sys


def _text(fragment: str) -> str:
    return re.sub(r"\s+", " ", html.unescape(re.sub(r"<[^>]+>", " ", fragment))).strip()


def digest(site: pathlib.Path) -> list:
    out = []
    for page in sorted((site / "book").glob("*.html")):
        src = page.read_text(encoding="utf-8")
        main = re.search(r'<main[^>]*>(.*?)</main>', src, re.S)
        body = main.group(1) if main else src
        title = _text(re.search(r"<h1[^>]*>(.*?)</h1>", body, re.S).group(1)) \
            if "<h1" in body else ""
        out.append(f"== {page.name}: {title}")
        for h in re.findall(r"<h[23][^>]*>(.*?)</h[23]>", body, re.S):
            out.append(f"   section {_text(h)}")
        for cap in re.findall(r"<figcaption[^>]*>(.*?)</figcaption>", body, re.S):
            out.append(f"   figure  {_text(cap)[:100]}")
        for cap in re.findall(r"<caption[^>]*>(.*?)</caption>", body, re.S):
            out.append(f"   table   {_text(cap)[:100]}")
        out.append(f"   images  {len(re.findall(r'<img ', body))}")
        text = re.sub(r"data:image/[^\"']+", "", body)
        text = re.sub(r'src="[^"]*"', "", text)          # image file names (hashes)
        text = re.sub(r'id="[^"]*"', "", text)
        out.append(f"   text    {hashlib.sha256(_text(text).encode()).hexdigest()[:16]}")
    return out


if __name__ == "__main__":
    print("\n".join(digest(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "_build/html"))))
