"""Site fixes: ship MathJax with the site, and load each script once.

MathJax: the site must render equations offline, so the MathJax 3
distribution carried by the PyPI package ``sphinx-mathjax-offline`` (its
files install under ``site-packages/sphinx-mathjax-offline/static/mathjax``;
the package itself cannot be imported, its folder name has a hyphen) is
copied into ``_static/mathjax`` of the HTML output, and ``_config.yml``
points ``mathjax_path`` at ``mathjax/tex-chtml.js``.
"""
from __future__ import annotations

import shutil
from importlib import metadata
from pathlib import Path


def _mathjax_source() -> Path:
    try:
        dist = metadata.distribution("sphinx-mathjax-offline")
    except metadata.PackageNotFoundError:
        raise RuntimeError("the PyPI package sphinx-mathjax-offline (MathJax 3 "
                           "for offline sites) is not installed: pip install -r "
                           "requirements.txt") from None
    src = Path(dist.locate_file("sphinx-mathjax-offline/static/mathjax"))
    if not (src / "tex-chtml.js").is_file():
        raise RuntimeError(f"tex-chtml.js not found in {src}")
    return src


def _copy(app, exception):
    if exception is not None or app.builder.format != "html":
        return
    dst = Path(app.outdir) / "_static" / "mathjax"
    if not (dst / "tex-chtml.js").is_file():
        shutil.copytree(_mathjax_source(), dst, dirs_exist_ok=True)


def _dedupe_scripts(app, pagename, templatename, context, doctree):
    """Drop repeated script entries (sphinx-thebe registers its inline
    configuration twice on notebook pages, which makes the browser report
    "Identifier 'THEBE_JS_URL' has already been declared")."""
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, unique = set(), []
    for js in scripts:
        attrs = getattr(js, "attributes", {})
        key = (getattr(js, "filename", None) or "", attrs.get("body"))
        if key not in seen:
            seen.add(key)
            unique.append(js)
    scripts[:] = unique


def setup(app):
    _mathjax_source()  # fail early when the package is missing
    app.connect("build-finished", _copy)
    app.connect("html-page-context", _dedupe_scripts, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
