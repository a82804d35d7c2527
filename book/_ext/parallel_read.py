"""Let Sphinx read the book's pages in parallel (``tools/build.py -j``).

Jupyter Book 1 loads two extensions that do not declare whether they are
safe for parallel reading, so Sphinx falls back to a serial read ("doing
serial read"):

- ``sphinx_multitoc_numbering`` only replaces the environment's
  ``assign_section_numbers``, which Sphinx runs in the main process once all
  pages are read (the consistency phase): reading pages in several
  processes does not touch it;
- ``sphinx_jupyterbook_latex`` registers nodes and transforms that act on
  the document being read (and, in an HTML build, only mark the root
  page's toctrees); it keeps no state in the environment.

This extension declares both safe, once extensions are loaded. The
parallel build was compared with a serial one: the same pages with the same
chapter, section, figure and table numbers.
"""
from __future__ import annotations

_DECLARED = ("sphinx_multitoc_numbering", "sphinx_jupyterbook_latex")


def _declare(app, config):
    for name in _DECLARED:
        ext = app.extensions.get(name)
        if ext is not None:
            ext.parallel_read_safe = True


def setup(app):
    app.connect("config-inited", _declare)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
