"""The measured-plant chapter as a notebook user runs it: papermill, with
changed parameters (more sensor noise, a shorter record, another strut
stiffness). Every figure and table must be a displayed output, and the
tables must follow the parameter cell: the model's side of the comparison
is the study of the changed plant, the data's side the changed test.
"""
import ast

import pytest

from decoupling import study
from decoupling_book import report

from _notebooks import displayed, execute, figures, glued, parameters_cell

pytestmark = pytest.mark.slow

CHAPTER = "measured_plant"
CHANGED = {"noise_level": 0.1, "duration": 30.0, "PLANT": {"kz": 500.0}}


@pytest.fixture(scope="module")
def changed():
    return execute(CHAPTER, CHANGED)


def test_parameter_cell_holds_the_settings(changed):
    tree = ast.parse(parameters_cell(changed))
    names = {t.id for node in tree.body if isinstance(node, ast.Assign)
             for t in node.targets if isinstance(t, ast.Name)}
    assert {"PLANT", "fs", "duration", "nperseg", "force_rms", "noise_level",
            "seed", "f_svd", "fc", "f0", "noise_levels", "durations",
            "nperseg_compare"} <= names


def test_every_figure_and_table_is_displayed(changed):
    figs = figures(changed)
    assert len(figs) == 5
    assert all(f["report_figure"] is None for f in figs)     # the book's own
    assert len(displayed(changed, "image/png")) == len(figs)
    g = glued(changed)
    for name in ("settings", "nperseg", "svd", "grids", "degradation"):
        assert "text/markdown" in g[f"tab-measured-{name}-md"]


def test_tables_follow_the_parameters(changed):
    g = glued(changed)
    settings = g["tab-measured-settings-md"]["text/markdown"]
    assert "| record length `duration` | 30 s |" in settings
    assert "white, 10 % of each output's RMS" in settings
    assert "| segments averaged (half overlap) | 29 |" in settings
    # the model's column is the study of the stiffer platform
    ref = study.stewart_platform(fc=80.0, f_svd=30.0, f0=0.1, kz=500.0)
    nominal = study.stewart_platform(fc=80.0, f_svd=30.0, f0=0.1)
    rows = [r for r in g["tab-measured-svd-md"]["text/markdown"].splitlines()
            if r.startswith("| ") and r.split("|")[1].strip().isdigit()]
    assert len(rows) == 6
    for i, row in enumerate(rows):
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert cells[2] == report.fmt_number(ref.S[i], 3)
        assert cells[4] == report.fmt_number(ref.K_svd.C[i, i], 3)
    assert any(report.fmt_number(ref.S[i], 3) != report.fmt_number(nominal.S[i], 3)
               for i in range(6))
    # the degradation table is computed, one row per noise level and record
    deg = g["tab-measured-degradation-md"]["text/markdown"].splitlines()
    assert len(deg) == 2 + 1 + 9
