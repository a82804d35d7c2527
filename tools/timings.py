"""Build and test times of the book, per notebook (``make timings``).

    .venv/bin/python tools/timings.py            # everything below
    .venv/bin/python tools/timings.py notebooks  # each notebook, executed alone
    .venv/bin/python tools/timings.py build      # clean build, then a one-chapter rebuild
    .venv/bin/python tools/timings.py test       # make test, phase by phase

``notebooks`` executes every notebook of the table of contents in a fresh
kernel (nbclient, as the build and nbval do) and prints its wall time, the
time of its slowest cells, and its share of the sum. ``build`` removes
``_build``, times ``make book``, then touches one chapter and times the
rebuild (Sphinx re-reads, and so re-executes, only that page). ``test``
times each command of ``make test``. Wall times on a shared machine move
between runs: run twice before believing a difference of 10 %.
"""
from __future__ import annotations

import pathlib
import re
import shutil
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
PY = sys.executable
TOUCHED = ROOT / "book" / "ch3_planar_stiffness.ipynb"


def toc_notebooks() -> list:
    """Notebooks of ``_toc.yml``, in its order."""
    files = re.findall(r"file:\s*(\S+)", (ROOT / "_toc.yml").read_text())
    root = re.search(r"root:\s*(\S+)", (ROOT / "_toc.yml").read_text()).group(1)
    out = []
    for f in [root] + files:
        p = ROOT / (f + ".ipynb")
        if p.exists():
            out.append(p)
    return out


def time_notebook(path: pathlib.Path):
    """Wall time [s] of one execution, and the 3 slowest cells."""
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    cells = []

    class Client(NotebookClient):
        async def async_execute_cell(self, cell, cell_index, **kw):
            t = time.perf_counter()
            out = await super().async_execute_cell(cell, cell_index, **kw)
            cells.append((time.perf_counter() - t, cell_index,
                          cell.source.splitlines()[0][:60] if cell.source else ""))
            return out

    t0 = time.perf_counter()
    Client(nb, timeout=900, kernel_name="python3",
           resources={"metadata": {"path": str(path.parent)}}).execute()
    return time.perf_counter() - t0, sorted(cells, reverse=True)[:3]


def notebooks():
    rows, total = [], 0.0
    for p in toc_notebooks():
        t, slow = time_notebook(p)
        total += t
        rows.append((p.stem, t, slow))
    print(f"\n{'notebook':<28} {'wall [s]':>9} {'share':>6}   slowest cells [s]")
    for name, t, slow in rows:
        cells = "; ".join(f"#{i} {dt:.1f} ({src})" for dt, i, src in slow)
        print(f"{name:<28} {t:9.1f} {t / total:6.0%}   {cells}")
    print(f"{'sum':<28} {total:9.1f}")


def _timed(cmd, **kw) -> float:
    t = time.perf_counter()
    subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.DEVNULL, **kw)
    return time.perf_counter() - t


def build():
    shutil.rmtree(ROOT / "_build", ignore_errors=True)
    clean = _timed(["make", "book"])
    TOUCHED.touch()
    rebuild = _timed(["make", "book"])
    print(f"\nclean make book:                 {clean:7.1f} s")
    print(f"rebuild after touching {TOUCHED.name}: {rebuild:7.1f} s")


def test():
    """Time ``make test`` (after the build), and the share of each file."""
    make = subprocess.run(["make", "-n", "test"], cwd=ROOT, capture_output=True,
                          text=True, check=True).stdout.replace("\\\n", " ")
    cmds = [c for c in make.splitlines() if "pytest" in c]
    total = 0.0
    print()
    for c in cmds:
        t0 = time.perf_counter()
        out = subprocess.run(c + " -q --durations=0", shell=True, cwd=ROOT,
                             capture_output=True, text=True)
        t = time.perf_counter() - t0
        total += t
        per_file = {}
        for line in out.stdout.splitlines():
            m = re.match(r"([0-9.]+)s\s+(call|setup|teardown)\s+(\S+)", line)
            if m:
                f = m.group(3).split("::")[0]
                per_file[f] = per_file.get(f, 0.0) + float(m.group(1))
        print(f"{t:7.1f} s  {c.strip()}  (exit {out.returncode})")
        for f, s in sorted(per_file.items(), key=lambda kv: -kv[1])[:15]:
            print(f"{s:13.1f} s  {f}")
    print(f"{total:7.1f} s  make test (after the build; test times above are "
          "summed over both workers)")


if __name__ == "__main__":
    what = sys.argv[1:] or ["notebooks", "build", "test"]
    for w in what:
        {"notebooks": notebooks, "build": build, "test": test}[w]()
