"""Running a chapter as a notebook user does: papermill, outside the book.

Shared by the tests that execute chapters with changed parameters
(``tests/test_papermill_*.py``). Papermill injects the new values after the
cell tagged ``parameters``; the notebook then runs top to bottom in a fresh
kernel, as "Restart and run all" in JupyterLab.
"""
from __future__ import annotations

import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
META = "decoupling_book"


def execute(chapter: str, parameters: dict | None = None, *, timeout=600):
    """Execute ``book/<chapter>.ipynb`` with papermill; return the notebook
    (an ``nbformat.NotebookNode``)."""
    import nbformat
    import papermill as pm

    src = BOOK / f"{chapter}.ipynb"
    nb = pm.execute_notebook(str(src), None, parameters=parameters or {},
                             cwd=str(BOOK), kernel_name="python3",
                             progress_bar=False, execution_timeout=timeout,
                             log_output=False)
    return nbformat.from_dict(nb)


def built_or_execute(chapter: str):
    """The chapter at its default parameters: the build's execution
    (``_build/jupyter_execute``) when it is up to date with the notebook and
    with ``src/`` (``tools/build.py`` records a hash of ``src/``), else a
    fresh execution. Saves executing again what ``make book`` executed."""
    import importlib.util

    import nbformat

    built = ROOT / "_build" / "jupyter_execute" / "book" / f"{chapter}.ipynb"
    stamp = ROOT / "_build" / ".src-hash"
    spec = importlib.util.spec_from_file_location("_build_tool", ROOT / "tools" / "build.py")
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    fresh = (built.is_file() and stamp.is_file()
             and built.stat().st_mtime >= (BOOK / f"{chapter}.ipynb").stat().st_mtime
             and stamp.read_text() == tool.src_hash())
    return nbformat.read(built, as_version=4) if fresh else execute(chapter)


def outputs(nb):
    """Every output of every code cell, in order."""
    return [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]


def displayed(nb, mime: str) -> list:
    """Outputs that a notebook front end renders with ``mime`` (glue
    records with ``display=False`` carry a ``application/papermill.record/``
    prefix and are not displayed)."""
    return [o for o in outputs(nb) if mime in o.get("data", {})]


def glued(nb) -> dict:
    """Glue key -> the output that holds it (displayed or not)."""
    out = {}
    for o in outputs(nb):
        name = o.get("metadata", {}).get("scrapbook", {}).get("name")
        if name:
            prefix = o["metadata"]["scrapbook"].get("mime_prefix", "")
            out[name] = {k[len(prefix):]: v for k, v in o.get("data", {}).items()}
    return out


def figures(nb) -> list:
    """Figures shown by ``decoupling_book.nb.figure``: their metadata."""
    return [o["metadata"][META] for o in outputs(nb)
            if o.get("metadata", {}).get(META, {}).get("kind") == "figure"]


def parameters_cell(nb) -> str:
    """Source of the cell tagged ``parameters``."""
    for c in nb.cells:
        if "parameters" in c.get("metadata", {}).get("tags", []):
            return c.source
    raise AssertionError("no cell is tagged 'parameters'")
