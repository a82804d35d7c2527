"""``jupyter-book build`` with Sphinx's parallel reading (``make book``).

Jupyter Book 1 does not expose Sphinx's ``-j``; its ``build_sphinx`` takes
``jobs``. Every chapter is executed by myst-nb while Sphinx reads it
(``inline`` mode, for the ``{eval}`` numbers of the prose), so reading in
``JOBS`` processes executes ``JOBS`` notebooks at a time. Sphinx reads in
parallel only when more than 5 pages changed; a rebuild after editing one
chapter reads, and so executes, that chapter alone.

    .venv/bin/python tools/build.py [JOBS] [jupyter-book build options...]

``JOBS`` defaults to the number of CPUs (at most 4).
"""
from __future__ import annotations

import functools
import os
import sys


def main(argv):
    jobs = min(os.cpu_count() or 1, 4)
    if argv and argv[0].isdigit():
        jobs = int(argv.pop(0))
    import jupyter_book.sphinx as jbs

    jbs.build_sphinx = functools.partial(jbs.build_sphinx, jobs=jobs)
    from jupyter_book.cli.main import main as jb_main

    sys.argv = ["jupyter-book", "build", *argv]
    jb_main()


if __name__ == "__main__":
    main(sys.argv[1:])
