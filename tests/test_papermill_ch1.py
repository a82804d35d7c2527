"""Chapter 1 run as a notebook user runs it: papermill, changed parameters.

The chapter is executed outside the book build, in a fresh kernel, with the
values injected after its ``parameters`` cell: ``la = 0.35`` (the vertical
struts moved in) and ``c = 500`` (the high damping). Every glued table must
then hold what the package computes for those parameters (plant poles,
Jacobians, real approximation and SVD, closed-loop stability, the parameter
table), and the notebook must show its figures and tables as displayed
outputs (``image/png``, ``text/markdown``), not only as glue records.
"""
import numpy as np
import pytest
from numpy.testing import assert_allclose

import _notebooks as N
from test_report_figures import problems

from decoupling import decouple, design, freqresp, plants, study
from decoupling_book import report
from decoupling_book.report_figures import FIGURES

pytestmark = pytest.mark.slow

CASES = {"la=0.35": {"la": 0.35}, "c=500": {"c": 500.0}}
TABLES = ["ch1-params-md", "ch1-poles-md", "ch1-Ja-md", "ch1-Jt-md", "ch1-table11-md",
          "ch1-table12-md", "ch1-table13-md", "ch1-stability-md", "ch1-K-M-md",
          "ch1-K-K-md", "ch1-JKa-md", "ch1-JKt-md"]


@pytest.fixture(scope="module", params=list(CASES))
def run(request):
    params = CASES[request.param]
    return params, N.execute("ch1_gravimeter", params)


def _rows(markdown):
    """Cells of a Markdown table, without its two header lines."""
    lines = [ln for ln in markdown.strip().splitlines() if ln.startswith("|")]
    return [[c.strip() for c in ln.strip().strip("|").split("|")] for ln in lines[2:]]


def _table(nb, name):
    data = N.glued(nb)[name]
    assert "text/markdown" in data, f"{name} is not a displayed Markdown table"
    return data["text/markdown"]


def _book_columns(nb, name):
    """The "book" columns of a report-vs-book table, as floats."""
    rows = _rows(_table(nb, name))
    m = (len(rows[0]) - 1) // 2
    return np.array([[float(v) for v in r[m + 1:]] for r in rows])


def _plant(params):
    return dict(plants.GRAVIMETER_PARAMETERS, **params)


def test_the_parameters_were_injected(run):
    params, nb = run
    assert "la = 0.5" in N.parameters_cell(nb)
    injected = [c.source for c in nb.cells
                if "injected-parameters" in c.get("metadata", {}).get("tags", [])]
    assert injected and all(f"{key} = {val!r}" in injected[0] for key, val in params.items())


def test_figures_and_tables_are_displayed(run):
    _, nb = run
    assert len(N.displayed(nb, "image/png")) >= 20
    glued = N.glued(nb)
    for name in TABLES:
        assert name in glued, f"table {name} missing"
        assert "text/markdown" in glued[name], f"table {name} is only a glue record"
    assert len(N.displayed(nb, "text/markdown")) >= len(TABLES)


def test_figures_are_numbered_and_ranged_as_the_report(run):
    _, nb = run
    mirrored = [f["report_figure"] for f in N.figures(nb) if f["report_figure"]]
    assert mirrored == [f"1.{k}" for k in range(1, 28)]
    for fig in N.figures(nb):
        entry = FIGURES.get(fig["report_figure"] or "")
        if entry is not None and entry.kind == "plot":
            assert problems(entry, fig["axes"]) == [], fig["report_figure"]


def test_parameter_table_follows_the_parameters(run):
    params, nb = run
    P = plants.gravimeter_parameters(**params)
    units = {"l": "m", "h": "m", "la": "m", "ha": "m", "m": "kg", "I": "kg m²",
             "k": "N/m", "c": "N/(m/s)", "deq": "m", "g": "m/s²"}
    expected = report.markdown_table([[key, P[key], unit] for key, unit in units.items()],
                                     ["parameter", "value", "unit"], sig=6)
    assert _table(nb, "ch1-params-md") == expected
    key, val = next(iter(params.items()))
    assert [key, report.fmt_number(val, 6)] in [r[:2] for r in _rows(expected)]


def test_plant_poles_follow_the_parameters(run):
    params, nb = run
    poles = plants.gravimeter(**params).poles()
    poles = poles[np.lexsort((-poles.imag, -np.abs(poles.imag)))]
    shown = np.array([complex(r[1]) for r in _rows(_table(nb, "ch1-poles-md"))])
    assert_allclose(shown, poles, rtol=1e-4)
    # and they are not the report's (default) poles
    default = plants.gravimeter().poles()
    assert np.abs(np.sort_complex(shown) - np.sort_complex(default)).max() > 1e-3


def test_jacobians_follow_the_parameters(run):
    params, nb = run
    model = plants.gravimeter_model(**params)
    dof = ["x", "y", "Rz"]
    assert _table(nb, "ch1-Ja-md") == report.matrix_markdown(
        model.J_sensors, row_names=["Ax1", "Ay1", "Ax2", "Ay2"], col_names=dof)
    assert _table(nb, "ch1-Jt-md") == report.matrix_markdown(
        model.J_actuators, row_names=["F1", "F2", "F3"], col_names=dof)
    assert _table(nb, "ch1-K-M-md") == report.matrix_markdown(
        model.K, sig=6, row_names=dof, col_names=dof)


def test_svd_tables_follow_the_parameters(run):
    params, nb = run
    G = plants.gravimeter(**params)
    H1 = decouple.real_approximation(freqresp(G, 2 * np.pi * 10.0)[0])
    assert_allclose(_book_columns(nb, "ch1-table11-md"), H1, rtol=0.051, atol=0)
    U, S, V = decouple.svd_decoupling(G, 2 * np.pi * 10.0)
    for name, M in (("ch1-table12-md", U), ("ch1-table13-md", V)):
        shown = _book_columns(nb, name)        # shown with the report's column signs
        signs = np.sign(np.sum(shown * M, axis=0))
        assert_allclose(shown, np.round(M * signs, 2), atol=1e-12)


def test_closed_loop_stability_follows_the_parameters(run):
    params, nb = run
    s = study.gravimeter(**params)
    P = _plant(params)
    Gd = plants.gravimeter(disturbances=True, **dict(params, la=0.7 * P["la"],
                                                     ha=0.7 * P["ha"]))
    model = plants.gravimeter_model(**params)
    sens, act = list(s.G.output_labels), list(s.G.input_labels)
    moved = {"centralized": design.close_loop(Gd, design.jacobian_controller(
                 s.K_cen, model.J_sensors, model.J_actuators, inputs=sens, outputs=act)),
             "SVD": design.close_loop(Gd, design.svd_controller(
                 s.K_svd, s.U, s.V, inputs=sens, outputs=act))}
    expected = {("centralized", "nominal"): s.T_cen, ("SVD", "nominal"): s.T_svd,
                ("centralized", "moved"): moved["centralized"], ("SVD", "moved"): moved["SVD"]}
    rows = _rows(_table(nb, "ch1-stability-md"))
    assert len(rows) == 4
    for ctrl, act_, maxre, stable in rows:
        a = float(np.max(expected[(ctrl, act_)].poles().real))
        assert_allclose(float(maxre), a, rtol=5e-3)
        assert stable == ("yes" if a < 0 else "**no**")
