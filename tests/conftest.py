"""Test-suite configuration: what counts as slow.

``pytest -m "not slow"`` runs the unit tests alone (well under 30 s). Slow
are: the hypothesis fuzzing (every ``@given`` test, marked here), and the
tests that execute notebooks, drive a browser or sweep large grids (marked
``@pytest.mark.slow`` or ``pytestmark`` in their modules).
"""
import pytest


def pytest_collection_modifyitems(config, items):
    for item in items:
        fn = getattr(item, "function", None)
        if fn is not None and getattr(fn, "is_hypothesis_test", False):
            item.add_marker(pytest.mark.slow)
