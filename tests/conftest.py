"""Test-suite configuration: what counts as slow.

``pytest -m "not slow"`` runs the unit tests alone (about 20 s on two
workers, the default of ``pyproject.toml``). Slow
are: the hypothesis fuzzing (every ``@given`` test, marked here), and the
tests that execute notebooks, drive a browser or sweep large grids (marked
``@pytest.mark.slow`` or ``pytestmark`` in their modules).
"""
import os

# one BLAS thread, as `make test` sets it (see the Makefile): the accuracy
# bounds of tests/test_freqresp_systems.py hold for a BLAS that sums in one
# order; this only takes effect if numpy is not loaded yet
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import pytest  # noqa: E402


def pytest_collection_modifyitems(config, items):
    for item in items:
        fn = getattr(item, "function", None)
        if fn is not None and getattr(fn, "is_hypothesis_test", False):
            item.add_marker(pytest.mark.slow)
