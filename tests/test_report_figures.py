"""The book's figures show what the report's show.

Every plot of the report (:data:`decoupling_book.report_figures.FIGURES`)
has a counterpart in the built book, recorded by
:func:`decoupling_book.nb.figure` in the executed notebooks of the build
(``_build/jupyter_execute/book/*.ipynb``). Each counterpart must cover the
report's frequency span, have the report's axis limits and scales, name the
unit of the magnitude and carry the report's legend entries. The book may
add to a figure (curves, panels), not remove.
"""
from __future__ import annotations

import json
import math
import os
import pathlib

import pytest

from decoupling_book import nb
from decoupling_book.report_figures import FIGURES

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXECUTED = pathlib.Path(os.environ.get(
    "DECOUPLING_EXECUTED", ROOT / "_build" / "jupyter_execute" / "book"))
#: relative tolerance on a limit: 3 % (half a tick label's rounding)
TOL = 0.03


def _recorded() -> dict:
    """report figure number -> list of (notebook, axes records)."""
    out = {}
    for path in sorted(EXECUTED.glob("*.ipynb")):
        notebook = json.loads(path.read_text())
        for cell in notebook["cells"]:
            for o in cell.get("outputs", []):
                meta = o.get("metadata", {}).get(nb.METADATA_KEY, {})
                if meta.get("kind") == "figure" and meta.get("report_figure"):
                    out.setdefault(meta["report_figure"], []).append(
                        (path.stem, meta["axes"]))
    return out


def _close(a, b, scale):
    if scale == "log":
        if a <= 0 or b <= 0:
            return False
        return abs(math.log10(a) - math.log10(b)) <= math.log10(1 + TOL)
    span = max(abs(a), abs(b), 1e-300)
    return abs(a - b) <= TOL * span


def _covers(lim, want, scale):
    """``lim`` spans at least ``want`` (up to TOL at each end)."""
    lo, hi = sorted(lim)
    wlo, whi = sorted(want)
    return (lo <= wlo or _close(lo, wlo, scale)) and (hi >= whi or _close(hi, whi, scale))


def problems(entry, axes) -> list:
    """What the book's figure lacks against the report's ``entry``."""
    out = []
    data = [a for a in axes if a["lines"] > 0 or a["yscale"] == entry.yscale]
    main = [a for a in data if a["yscale"] == entry.yscale]
    if not main:
        return [f"no axes with a {entry.yscale} vertical scale"]
    if entry.panels and len(main) < entry.panels:
        out.append(f"{len(main)} panels, the report has {entry.panels}")
    for i, a in enumerate(main):
        if a["xscale"] != entry.xscale:
            out.append(f"axes {i}: x scale {a['xscale']}, report {entry.xscale}")
        if entry.x and not _covers(a["xlim"], entry.x, entry.xscale):
            out.append(f"axes {i}: x span {a['xlim']} does not cover {entry.x}")
        if entry.y and not all(_close(v, w, entry.yscale) for v, w in
                               zip(sorted(a["ylim"]), sorted(entry.y))):
            out.append(f"axes {i}: y limits {a['ylim']}, report {entry.y}")
    if entry.phase:
        phase = [a for a in axes if a["yscale"] == "linear"]
        if not phase:
            out.append("no phase panel")
        for a in phase:
            if not all(_close(v, w, "linear") for v, w in
                       zip(sorted(a["ylim"]), sorted(entry.phase))):
                out.append(f"phase limits {a['ylim']}, report {entry.phase}")
    if entry.yunit and not any(entry.yunit in a["ylabel"] for a in axes):
        out.append(f"no axis label names the unit {entry.yunit!r}")
    legend = " | ".join(t for a in axes for t in a["legend"])
    for item in entry.legend:
        if item not in legend:
            out.append(f"legend entry {item!r} missing (book: {legend!r})")
    return out


def test_the_table_is_complete():
    plots = [k for k, e in FIGURES.items() if e.kind == "plot"]
    assert len(FIGURES) == 47 and len(plots) == 24
    unread = [k for k in plots if FIGURES[k].x is None or FIGURES[k].y is None]
    assert unread == [], f"report figures not read into the table: {unread}"


def test_the_checker_finds_a_squashed_figure():
    """Fig 1.4 as it was: 0.01-100 Hz and 1e-23-1e-1."""
    entry = FIGURES["1.4"]
    if entry.x is None:
        pytest.skip("Fig 1.4 not read yet")
    bad = [{"xlim": [0.01, 100.0], "ylim": [1e-23, 1e-1], "xscale": "log",
            "yscale": "log", "ylabel": "", "legend": [], "lines": 1}]
    assert any("y limits" in p for p in problems(entry, bad))
    good = [{"xlim": list(entry.x), "ylim": list(entry.y), "xscale": entry.xscale,
             "yscale": entry.yscale, "ylabel": entry.yunit,
             "legend": list(entry.legend), "lines": 1}] * max(entry.panels, 1)
    good += [{"xlim": list(entry.x), "ylim": list(entry.phase), "xscale": "log",
              "yscale": "linear", "ylabel": "", "legend": [], "lines": 1}] \
        if entry.phase else []
    assert problems(entry, good) == []


@pytest.fixture(scope="module")
def recorded():
    if not EXECUTED.is_dir():
        pytest.skip("the book is not built (make book)")
    return _recorded()


@pytest.mark.parametrize("number", [k for k, e in FIGURES.items() if e.kind == "plot"])
def test_book_figure_mirrors_report_figure(number, recorded):
    entry = FIGURES[number]
    assert number in recorded, f"no book figure mirrors the report's Fig {number}"
    found = [(page, problems(entry, axes)) for page, axes in recorded[number]]
    assert any(not p for _, p in found), found
