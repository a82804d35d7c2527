"""``jupyter-book build`` with Sphinx's parallel reading (``make book``).

Jupyter Book 1 does not expose Sphinx's ``-j``; its ``build_sphinx`` takes
``jobs``. Every chapter is executed by myst-nb while Sphinx reads it
(``inline`` mode, for the ``{eval}`` numbers of the prose), so reading in
``JOBS`` processes executes ``JOBS`` notebooks at a time. Sphinx reads in
parallel only when more than 5 pages changed; a rebuild after editing one
chapter reads, and so executes, that chapter alone.

    .venv/bin/python tools/build.py [JOBS] [jupyter-book build options...]

``JOBS`` defaults to the number of CPUs (at most 4).

Sphinx knows when a notebook changed, not when the package it imports did:
after an edit of ``src/`` a page whose notebook did not change would keep
the outputs of the old code (and nbval, which compares a fresh execution
with the build's, would fail). So the build keeps a hash of ``src/`` in
``_build/.src-hash`` and passes ``--all`` (re-read and re-execute every
page) when it changed.
"""
from __future__ import annotations

import functools
import hashlib
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
STAMP = ROOT / "_build" / ".src-hash"


def src_hash() -> str:
    """Hash of every file of ``src/`` (names and contents)."""
    h = hashlib.sha256()
    for path in sorted((ROOT / "src").rglob("*.py")):
        h.update(str(path.relative_to(ROOT)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def main(argv):
    jobs = min(os.cpu_count() or 1, 4)
    if argv and argv[0].isdigit():
        jobs = int(argv.pop(0))
    import jupyter_book.sphinx as jbs

    jbs.build_sphinx = functools.partial(jbs.build_sphinx, jobs=jobs)
    from jupyter_book.cli.main import main as jb_main

    current = src_hash()
    if not (STAMP.is_file() and STAMP.read_text() == current) and "--all" not in argv:
        argv = [*argv, "--all"]
    sys.argv = ["jupyter-book", "build", *argv]
    try:
        jb_main()
    except SystemExit as exc:
        if exc.code not in (0, None):
            raise
    STAMP.parent.mkdir(exist_ok=True)
    STAMP.write_text(current)


if __name__ == "__main__":
    main(sys.argv[1:])
