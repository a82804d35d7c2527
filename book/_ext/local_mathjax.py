"""Ship MathJax with the site, so that equations render offline.

The MathJax 2.7 distribution carried by the PyPI package
``jupyter-server-mathjax`` is copied into ``_static/mathjax`` of the HTML
output; ``_config.yml`` points ``mathjax_path`` at it.
"""
from __future__ import annotations

import shutil
from pathlib import Path


def _mathjax_source() -> Path:
    import jupyter_server_mathjax

    src = Path(jupyter_server_mathjax.__file__).parent / "static"
    if not (src / "MathJax.js").is_file():
        raise RuntimeError(f"MathJax.js not found in {src}")
    return src


def _copy(app, exception):
    if exception is not None or app.builder.format != "html":
        return
    dst = Path(app.outdir) / "_static" / "mathjax"
    if not (dst / "MathJax.js").is_file():
        shutil.copytree(_mathjax_source(), dst, dirs_exist_ok=True)


def setup(app):
    _mathjax_source()  # fail early when the package is missing
    app.connect("build-finished", _copy)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
