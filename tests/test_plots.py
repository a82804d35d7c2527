"""One contract for every frequency-domain plot of decoupling.plots.

Each returns a matplotlib Figure, draws on the given ``ax``/``fig`` when one
is passed, labels its frequency axis in Hz and its other axis with units,
never calls ``plt.show()``, and rejects a frequency vector whose length does
not match the data with a ValueError.
"""
import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from decoupling import freqresp, metrics, plots, study  # noqa: E402

F = np.logspace(-1, 2, 60)
W = 2 * np.pi * F


@pytest.fixture(scope="module")
def data():
    s = study.gravimeter()
    Hx = freqresp(s.Gx, W)
    Hs = freqresp(s.Gsvd, W)
    return {
        "HG": freqresp(s.G, W), "Hx": Hx, "Hs": Hs,
        "radii": {"SVD": metrics.gershgorin_radii(Hs),
                  "Jacobian": metrics.gershgorin_radii(Hx)},
        "rga": {"SVD": metrics.rga(Hs), "Jacobian": metrics.rga(Hx)},
        "rgan": {"SVD": metrics.rga_number(Hs), "Jacobian": metrics.rga_number(Hx)},
        "L": {"Jacobian": freqresp(s.K_cen, W) @ Hx},
        "T": {"open loop": freqresp(s.T_ol, W), "SVD": freqresp(s.T_svd, W)},
    }


@pytest.fixture(autouse=True)
def no_show(monkeypatch):
    def show(*a, **k):
        raise AssertionError("plots must not call plt.show()")
    monkeypatch.setattr(plt, "show", show)
    yield
    plt.close("all")


# name -> (call with data d, frequencies f and optional target, takes "ax" or "fig")
CASES = {
    "bode_matrix": (lambda d, f, **kw: plots.bode_matrix(f, d["HG"], **kw), "fig"),
    "diag_offdiag": (lambda d, f, **kw: plots.diag_offdiag(f, d["Hx"], **kw), "ax"),
    "diag_offdiag_bode": (lambda d, f, **kw: plots.diag_offdiag_bode(f, d["Hs"], **kw), "fig"),
    "gershgorin": (lambda d, f, **kw: plots.gershgorin(f, d["radii"], **kw), "ax"),
    "rga_elements": (lambda d, f, **kw: plots.rga_elements(f, d["rga"], **kw), "fig"),
    "rga_number": (lambda d, f, **kw: plots.rga_number(f, d["rgan"], **kw), "ax"),
    "loop_gains": (lambda d, f, **kw: plots.loop_gains(f, d["L"], fc=10.0, **kw), "ax"),
    "transmissibility": (lambda d, f, **kw: plots.transmissibility(
        f, d["T"], channels=[(0, 0), (1, 1)], **kw), "fig"),
    "response_panels": (lambda d, f, **kw: plots.response_panels(
        f, d["T"], channels=[(0, 0), (2, 0)], ylabels=["[-]", "[rad/m]"], **kw), "fig"),
}


def test_every_frequency_plot_is_covered():
    freq_plots = {"bode_matrix", "diag_offdiag", "diag_offdiag_bode", "gershgorin",
                  "rga_elements", "rga_number", "loop_gains", "transmissibility",
                  "response_panels"}
    assert freq_plots <= set(plots.__all__)
    assert set(CASES) == freq_plots


@pytest.mark.parametrize("name", sorted(CASES))
def test_plot_contract(name, data):
    call, target = CASES[name]
    fig = call(data, F)
    assert isinstance(fig, matplotlib.figure.Figure)
    axes = [a for a in fig.axes if a.get_xlabel()]
    assert axes, f"{name}: no labelled axis"
    assert any(a.get_xlabel() == plots.LABELS["freq"] for a in fig.axes)
    assert any(a.get_ylabel() for a in fig.axes), f"{name}: no y label"
    # draws where it is told
    if target == "ax":
        fig2, ax = plt.subplots()
        assert call(data, F, ax=ax) is fig2
        assert ax.lines, f"{name}: nothing drawn on the given axes"
    else:
        fig2 = plt.figure()
        assert call(data, F, fig=fig2) is fig2
        assert fig2.axes


@pytest.mark.parametrize("name", sorted(CASES))
def test_plot_rejects_mismatched_frequencies(name, data):
    call, _ = CASES[name]
    with pytest.raises(ValueError):
        call(data, F[:-5])


def test_limits_and_phase_options(data):
    """xlim/ylim are honoured; loop_gains(phase=True) adds a phase panel."""
    fig = plots.bode_matrix(F, data["HG"], xlim=(0.2, 20), ylim=(1e-4, 1))
    assert all(a.get_xlim() == (0.2, 20) and a.get_ylim() == (1e-4, 1) for a in fig.axes)
    ax = plots.diag_offdiag(F, data["Hx"], xlim=(0.5, 50)).axes[0]
    assert ax.get_xlim() == (0.5, 50)
    assert plots.rga_number(F, data["rgan"], ylim=(1e-9, 1e3)).axes[0].get_ylim() == (1e-9, 1e3)
    fig = plots.loop_gains(F, data["L"], fc=10.0, phase=True, ylim=(1e-2, 1e3))
    mag, ph = fig.axes
    assert mag.get_ylim() == (1e-2, 1e3) and ph.get_ylim() == (-180, 180)
    assert ph.get_ylabel() == plots.LABELS["phase"]
    assert len([ln for ln in ph.lines if np.size(ln.get_xdata()) == F.size]) == 3
    with pytest.raises(ValueError, match="ax"):
        plots.loop_gains(F, data["L"], phase=True, ax=plt.subplots()[1])
    fig = plots.diag_offdiag_bode(F, data["Hs"], phase_lim=(-180, 180))
    assert fig.axes[1].get_ylim() == (-180, 180)
    with pytest.raises(ValueError, match="phase_lim"):
        plots.diag_offdiag_bode(F, data["Hs"], phase_lim=(180, -180))
    fig = plots.transmissibility(F, data["T"], channels=[(0, 0)], xlim=(0.3, 30))
    assert fig.axes[0].get_xlim() == (0.3, 30)


def test_zero_elements_are_left_out_but_named():
    """Exactly zero off-diagonal terms: nothing drawn, the legend says so;
    a zero channel of a response is left out of its panel."""
    H = np.zeros((F.size, 2, 2), complex)
    H[:, 0, 0], H[:, 1, 1] = 1.0 / (1 + 1j * F), 2.0
    ax = plots.diag_offdiag(F, H, offdiag_label="$G(i,j)$").axes[0]
    assert len(ax.lines) == 2
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts[0] == "$G(i,j)$: all zero"
    H[:, 0, 1] = 1e-3
    ax = plots.diag_offdiag(F, H, offdiag_label="$G(i,j)$").axes[0]
    assert len(ax.lines) == 3 and "$G(i,j)$" in [t.get_text() for t in ax.get_legend().get_texts()]
    fig = plots.response_panels(F, {"a": H, "b": H * [[1, 0], [0, 1]]}, channels=[(0, 1)],
                                ylabels=["[-]"])
    assert [ln.get_label() for ln in fig.axes[0].lines] == ["a"]



# --- options that make the book's figures look like the report's ---------
def test_diag_offdiag_offdiag_label(data):
    fig = plots.diag_offdiag(F, data["Hx"], offdiag_label="$G_x(i,j)$")
    texts = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "$G_x(i,j)$" in texts
    with pytest.raises(TypeError, match="offdiag_label"):
        plots.diag_offdiag(F, data["Hx"], offdiag_label=3)


def test_diag_offdiag_bode_phase_limits(data):
    fig = plots.diag_offdiag_bode(F, data["Hs"], phase_lim=(0, 180))
    ax_p = fig.axes[1]
    assert ax_p.get_ylim() == (0.0, 180.0)
    assert list(ax_p.get_yticks()) == [0, 45, 90, 135, 180]
    fig = plots.diag_offdiag_bode(F, data["Hs"], phase_lim=(-180, 180))
    assert list(fig.axes[1].get_yticks()) == [-180, -90, 0, 90, 180]
    assert plots.diag_offdiag_bode(F, data["Hs"]).axes[1].get_ylim() == (-200.0, 200.0)
    with pytest.raises(ValueError, match="phase_lim"):
        plots.diag_offdiag_bode(F, data["Hs"], phase_lim=(10, -10))
    with pytest.raises(TypeError, match="phase_lim"):
        plots.diag_offdiag_bode(F, data["Hs"], phase_lim=5)


def test_loop_gains_phase_panel_and_groups(data):
    fig, (ax, ax_p) = plt.subplots(2, 1)
    L = {"SVD": data["L"]["Jacobian"], "Jacobian": data["L"]["Jacobian"]}
    plots.loop_gains(F, L, ax=ax, fc=10.0, ylim=(1e-2, 1e3), phase_ax=ax_p, group=True)
    n = data["L"]["Jacobian"].shape[1]
    assert len([ln for ln in ax_p.get_lines() if np.size(ln.get_xdata()) == F.size]) == 2 * n
    assert ax.get_ylim() == (1e-2, 1e3) and ax_p.get_ylim() == (-180.0, 180.0)
    assert [t.get_text() for t in ax.get_legend().get_texts()] == \
        ["SVD $L(i,i)$", "Jacobian $L(i,i)$"]
    # one colour per loop gain
    colours = {ln.get_color() for ln in ax.get_lines()[:n]}
    assert len(colours) == 1
    # the phase is the angle of the diagonal elements
    np.testing.assert_allclose(ax_p.get_lines()[0].get_ydata(),
                               np.degrees(np.angle(data["L"]["Jacobian"][:, 0, 0])))
    with pytest.raises(TypeError, match="phase_ax"):
        plots.loop_gains(F, L, phase_ax="below")
    with pytest.raises(TypeError, match="group"):
        plots.loop_gains(F, L, group="yes")


def test_transmissibility_panels_in_rows(data):
    fig = plots.transmissibility(F, data["T"], channels=[(0, 0), (1, 1), (2, 2)],
                                 ncols=2)
    visible = [a for a in fig.axes if a.get_visible()]
    assert len(fig.axes) == 4 and len(visible) == 3
    assert [a.get_ylabel() for a in fig.axes[::2]] == [plots.LABELS["transmissibility"]] * 2
    with pytest.raises(ValueError, match="ncols"):
        plots.transmissibility(F, data["T"], channels=[(0, 0)], ncols=0)


def test_transmissibility_line_styles(data):
    """A curve that lies on another can be dashed, by name."""
    T = {"a": data["T"]["SVD"], "b": data["T"]["SVD"]}
    fig = plots.transmissibility(F, T, channels=[(0, 0)], linestyles={"b": "--"})
    styles = {ln.get_label(): ln.get_linestyle() for ln in fig.axes[0].get_lines()}
    assert styles == {"a": "-", "b": "--"}
    with pytest.raises(ValueError, match="linestyles"):
        plots.transmissibility(F, T, channels=[(0, 0)], linestyles={"c": "--"})
    with pytest.raises(TypeError, match="linestyles"):
        plots.transmissibility(F, T, channels=[(0, 0)], linestyles={"b": 2})
