"""Figures of the book: compute first, then draw.

Every function takes data (frequency responses ``(N, p, m)``, frequencies)
or systems, accepts ``ax=None`` (or ``fig=None`` for multi-axes figures),
never calls ``plt.show()`` and returns the :class:`matplotlib.figure.Figure`.
Axis labels carry units, from :data:`LABELS`.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ._freqresp import freqresp
from ._validate import (as_array, as_bool, as_frequencies, as_int, as_names,
                        as_positive, as_real)

__all__ = [
    "LABELS",
    "hz",
    "bode_matrix",
    "diag_offdiag",
    "gershgorin",
    "rga_elements",
    "rga_number",
    "loop_gains",
    "transmissibility",
    "style",
    "manipulator_2d",
    "manipulator_3d",
    "response_panels",
    "diag_offdiag_bode",
    "stewart_geometry",
    "placement_map",
    "placement_detail",
]

#: Axis labels with units.
LABELS = {
    "freq": "Frequency [Hz]",
    "acc_force": r"Amplitude [m/s$^2$/N]",
    "amp": "Amplitude",
    "phase": "Phase [deg]",
    "gershgorin": "Gershgorin radius [-]",
    "rga": "RGA element magnitude [-]",
    "rga_number": "RGA-number [-]",
    "loop": "Loop gain magnitude [-]",
    "transmissibility": "Transmissibility [-]",
    "x": "x [m]",
    "y": "y [m]",
    "z": "z [m]",
}


def style():
    """Apply the book's matplotlib style (a context-free rcParams update).

    Raises
    ------
    None
        It takes no input and raises nothing of its own.
    """
    import matplotlib as mpl

    mpl.rcParams.update({
        "figure.dpi": 100, "savefig.dpi": 120, "figure.figsize": (7, 4.2),
        "axes.grid": True, "grid.alpha": 0.35, "axes.grid.which": "both",
        "axes.spines.top": False, "axes.spines.right": False,
        "legend.fontsize": 8, "legend.framealpha": 0.85,
        "font.size": 9, "lines.linewidth": 1.3,
    })


def hz(omega):
    """Angular frequency [rad/s] to frequency [Hz].

    Parameters
    ----------
    omega : float or array_like
        Angular frequencies [rad/s], >= 0, of any shape.

    Returns
    -------
    float or ndarray
        ``omega / (2 pi)`` [Hz], of the same shape.

    Raises
    ------
    TypeError
        If ``omega`` is complex or not numeric (a string, ``None``...).
    ValueError
        If ``omega`` is empty, not finite or negative.
    """
    w = as_array(omega, "omega")
    if np.any(w < 0):
        raise ValueError(f"omega must be non-negative angular frequencies in "
                         f"rad/s, got min {w.min():g}")
    return w / (2 * np.pi)


def _fig_ax(ax, figsize=None):
    import matplotlib.pyplot as plt
    from matplotlib.axes import Axes

    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    elif not isinstance(ax, Axes):
        raise TypeError(f"ax must be a matplotlib Axes or None, got "
                        f"{type(ax).__name__}")
    else:
        fig = ax.figure
    return fig, ax


def _check_fig(fig):
    """``fig`` must be None or a matplotlib Figure (or SubFigure)."""
    from matplotlib.figure import FigureBase

    if fig is not None and not isinstance(fig, FigureBase):
        raise TypeError(f"fig must be a matplotlib Figure or None, got "
                        f"{type(fig).__name__}")
    return fig


def _as_dict(d, name, *, empty=True):
    """``d`` must be a mapping (of curve names to data)."""
    if not isinstance(d, Mapping):
        raise TypeError(f"{name} must be a dict of name -> data, got "
                        f"{type(d).__name__}")
    if not empty and not d:
        raise ValueError(f"{name} must not be empty")
    return d


def _as_lim(lim, name):
    """Axis limits of a log axis: None, or ``(lo, hi)`` with ``0 < lo < hi``."""
    if lim is None:
        return None
    if isinstance(lim, (str, bytes)) or not hasattr(lim, "__len__") \
            or len(lim) != 2:
        raise TypeError(f"{name} must be a pair (lo, hi), got {lim!r}")
    lo, hi = as_positive(lim[0], name), as_positive(lim[1], name)
    if not lo < hi:
        raise ValueError(f"{name} must be (lo, hi) with 0 < lo < hi, got {lim!r}")
    return lo, hi


def _as_channels(channels):
    """A non-empty list of ``(output, input)`` pairs of indices >= 0."""
    if isinstance(channels, (str, bytes)):
        raise TypeError(f"channels must be a list of (output, input) index "
                        f"pairs, got {channels!r}")
    try:
        pairs = [tuple(c) for c in channels]
    except TypeError:
        raise TypeError(f"channels must be a list of (output, input) index "
                        f"pairs, got {channels!r}") from None
    if not pairs:
        raise ValueError("channels must hold at least one (output, input) pair")
    out = []
    for c in pairs:
        if len(c) != 2:
            raise ValueError(f"channels must hold (output, input) pairs, got {c!r}")
        out.append((as_int(c[0], "channels", minimum=0),
                    as_int(c[1], "channels", minimum=0)))
    return out


def _check_channel(i, j, H, name):
    if not (i < H.shape[1] and j < H.shape[2]):
        raise ValueError(f"channel {(i, j)} is out of range for {name} of "
                         f"shape {H.shape}")


def _as_response(H, name="H"):
    return as_array(H, name, ndim=3, allow_complex=True)


def _check_n(f, H, name="the response"):
    f = as_frequencies(f, "f", unit="Hz")
    if f.shape[0] != H.shape[0]:
        raise ValueError(f"f has {f.shape[0]} frequencies but {name} has "
                         f"{H.shape[0]}")
    return f


def _square_response(H, name):
    H = _as_response(H, name)
    if H.shape[1] != H.shape[2]:
        raise ValueError(f"{name} must have shape (N, n, n), got {H.shape}")
    return H


def bode_matrix(G, f, *, phase=False, fig=None, ylabel=LABELS["acc_force"],
                inputs=None, outputs=None):
    """Magnitude (and phase) of every element of a MIMO plant, one axis each.

    Parameters
    ----------
    G : control.StateSpace or ndarray, shape (N, p, m)
        System or its frequency response.
    f : array_like, shape (N,)
        Frequencies [Hz].
    phase : bool
        Add a phase row [deg] under each magnitude row.
    fig : matplotlib.figure.Figure, optional
        Figure to draw in (default: a new one).
    ylabel : str
        Magnitude label, with units.
    inputs, outputs : list of str, optional
        Signal names for the titles, ``m`` and ``p`` of them (default: the
        system's names).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If ``f`` or ``G`` is not real/complex numeric (``f`` complex), ``G``
        is neither a state-space system nor an array, ``phase`` is not a
        bool, ``fig`` is not a Figure, or a name is not a string.
    ValueError
        If ``f`` is empty, not 1-D, negative or not finite, the response is
        not 3-D or not finite, its number of frequencies differs from
        ``f``'s, ``inputs``/``outputs`` do not hold ``m``/``p`` names, or
        ``2 pi f`` hits a pole of ``G`` (see :func:`decoupling.freqresp`).
    """
    import matplotlib.pyplot as plt

    f = as_frequencies(f, "f", unit="Hz")
    phase = as_bool(phase, "phase")
    fig = _check_fig(fig)
    if hasattr(G, "A"):
        H = freqresp(G, 2 * np.pi * f)
        default_in, default_out = list(G.input_labels), list(G.output_labels)
    else:
        H = _as_response(G, "G")
        default_in = default_out = None
    _check_n(f, H)
    N, p, m = H.shape
    inputs = (as_names(inputs, m, "inputs") or default_in
              or [f"u{j + 1}" for j in range(m)])
    outputs = (as_names(outputs, p, "outputs") or default_out
               or [f"y{i + 1}" for i in range(p)])
    rows = 2 * p if phase else p
    if fig is None:
        fig = plt.figure(figsize=(2.2 * m + 1, 1.6 * rows + 0.8))
    axes = fig.subplots(rows, m, sharex=True, squeeze=False)
    mag = np.abs(H)
    lo, hi = mag[mag > 0].min() if np.any(mag > 0) else 1e-12, mag.max()
    for i in range(p):
        for j in range(m):
            r = 2 * i if phase else i
            ax = axes[r, j]
            ax.loglog(f, mag[:, i, j], color="C0" if i == j else "C1")
            ax.set_ylim(lo / 2, hi * 2)
            if r == 0:
                ax.set_title(f"from {inputs[j]}", fontsize=8)
            if j == 0:
                ax.set_ylabel(f"{outputs[i]}\n" + ("|G|" if phase else ylabel),
                              fontsize=7)
            if phase:
                axp = axes[r + 1, j]
                axp.semilogx(f, np.degrees(np.angle(H[:, i, j])), color="C2")
                axp.set_ylim(-200, 200)
                axp.set_yticks([-180, 0, 180])
                if j == 0:
                    axp.set_ylabel(LABELS["phase"], fontsize=7)
    for j in range(m):
        axes[-1, j].set_xlabel(LABELS["freq"])
    fig.tight_layout()
    return fig


def diag_offdiag(H, f, *, ax=None, labels=None, ylabel=LABELS["acc_force"],
                 title=None, diag_colors=None, ylim=None, legend=True):
    """Diagonal elements (coloured) against all off-diagonal ones (grey).

    Parameters
    ----------
    H : ndarray, complex, shape (N, n, n) or control.StateSpace
        Frequency response (or the system, evaluated at ``2 pi f``).
    f : array_like, shape (N,)
        Frequencies [Hz].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure).
    labels : list of str, optional
        Names of the ``min(p, m)`` diagonal elements, e.g.
        ``["$G_x(1,1)$", ...]``.
    ylabel : str
        Magnitude label, with units.
    title : str, optional
    diag_colors : list of colours, optional
        One matplotlib colour per diagonal element.
    ylim : (float, float), optional
        Magnitude limits, ``0 < lo < hi``.
    legend : bool
        Draw the legend.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If ``f`` or ``H`` is not numeric (``f`` complex), ``ax`` is not an
        Axes, a label is not a string, ``diag_colors`` is not a list,
        ``ylim`` is not a pair or ``legend`` not a bool.
    ValueError
        If ``f`` is empty, not 1-D, negative or not finite, ``H`` is not 3-D
        or not finite, its number of frequencies differs from ``f``'s,
        ``labels`` or ``diag_colors`` do not have one entry per diagonal
        element, ``ylim`` is not ``0 < lo < hi``, or ``2 pi f`` hits a pole
        of the system (see :func:`decoupling.freqresp`); matplotlib raises
        ``ValueError`` for an invalid colour.
    """
    f = as_frequencies(f, "f", unit="Hz")
    if hasattr(H, "A"):
        H = freqresp(H, 2 * np.pi * f)
    H = _as_response(H)
    _check_n(f, H)
    N, p, m = H.shape
    n = min(p, m)
    labels = as_names(labels, n, "labels")
    if diag_colors is not None:
        if isinstance(diag_colors, (str, bytes)) or not isinstance(
                diag_colors, (list, tuple)):
            raise TypeError(f"diag_colors must be a list of {n} colours, got "
                            f"{type(diag_colors).__name__}")
        if len(diag_colors) != n:
            raise ValueError(f"diag_colors must have {n} colours (one per "
                             f"diagonal element), got {len(diag_colors)}")
    ylim = _as_lim(ylim, "ylim")
    legend = as_bool(legend, "legend")
    fig, ax = _fig_ax(ax)
    first = True
    for i in range(p):
        for j in range(m):
            if i != j:
                ax.loglog(f, np.abs(H[:, i, j]), color=(0.5, 0.5, 0.5),
                          alpha=0.35, lw=0.9,
                          label="off-diagonal terms" if first else None)
                first = False
    for i in range(n):
        lab = labels[i] if labels else f"$G({i + 1},{i + 1})$"
        kw = {"color": diag_colors[i]} if diag_colors else {}
        ax.loglog(f, np.abs(H[:, i, i]), label=lab, **kw)
    ax.set_xlabel(LABELS["freq"])
    ax.set_ylabel(ylabel)
    ax.set_xlim(f[0], f[-1])
    if ylim:
        ax.set_ylim(*ylim)
    if title:
        ax.set_title(title)
    if legend:
        ax.legend(loc="best", ncol=2)
    return fig


def gershgorin(f, radii, *, ax=None, ylim=(1e-4, 1e2)):
    """Gershgorin radii of several plants over frequency.

    Parameters
    ----------
    f : array_like, shape (N,)
        Frequencies [Hz].
    radii : dict of str -> ndarray, shape (N, n)
        Radii of each plant [-] (e.g. ``{"Coupled": ..., "SVD": ...,
        "Jacobian": ...}``), from :func:`decoupling.metrics.gershgorin_radii`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure).
    ylim : (float, float)
        Limits of the radius axis, ``0 < lo < hi``.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If ``f`` or a radius array is not real and numeric, ``radii`` is not
        a dict, ``ax`` is not an Axes or ``ylim`` not a pair.
    ValueError
        If ``f`` is empty, not 1-D, negative or not finite, a radius array
        is not 2-D, not finite or has not one row per frequency, or
        ``ylim`` is not ``0 < lo < hi``.
    """
    f = as_frequencies(f, "f", unit="Hz")
    radii = _as_dict(radii, "radii")
    arrays = {}
    for name, r in radii.items():
        r = as_array(r, f"radii[{name!r}]", ndim=2)
        if r.shape[0] != f.size:
            raise ValueError(f"radii[{name!r}] must have {f.size} rows, got {r.shape}")
        arrays[name] = r
    ylim = _as_lim(ylim, "ylim")
    fig, ax = _fig_ax(ax)
    for k, (name, r) in enumerate(arrays.items()):
        for i in range(r.shape[1]):
            ax.loglog(f, r[:, i], color=f"C{k}", alpha=0.8,
                      label=name if i == 0 else None)
    ax.axhline(1.0, color="k", ls="--", lw=0.8, label="radius = 1")
    ax.set_xlabel(LABELS["freq"])
    ax.set_ylabel(LABELS["gershgorin"])
    ax.set_xlim(f[0], f[-1])
    ax.set_ylim(*ylim)
    ax.legend(loc="best")
    return fig


def rga_elements(f, plants, *, fig=None, ylim=(1e-5, 1e1)):
    """Magnitude of the RGA elements, one panel per plant.

    Parameters
    ----------
    f : array_like, shape (N,)
        Frequencies [Hz].
    plants : dict of str -> ndarray, shape (N, n, n)
        RGA of each plant [-] (from :func:`decoupling.metrics.rga`), one
        panel each.
    fig : matplotlib.figure.Figure, optional
        Figure to draw in (default: a new one).
    ylim : (float, float)
        Limits of the magnitude axis, ``0 < lo < hi``.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If ``f`` or an RGA is not numeric (``f`` complex), ``plants`` is not
        a dict, ``fig`` is not a Figure or ``ylim`` not a pair.
    ValueError
        If ``f`` is empty, not 1-D, negative or not finite, ``plants`` is
        empty, an RGA is not ``(N, n, n)``, not finite or has not one
        matrix per frequency, or ``ylim`` is not ``0 < lo < hi``.
    """
    import matplotlib.pyplot as plt

    f = as_frequencies(f, "f", unit="Hz")
    plants = _as_dict(plants, "plants", empty=False)
    data = {}
    for name, L in plants.items():
        L = _square_response(L, f"plants[{name!r}]")
        _check_n(f, L, f"plants[{name!r}]")
        data[name] = np.abs(L)
    ylim = _as_lim(ylim, "ylim")
    fig = _check_fig(fig)
    if fig is None:
        fig = plt.figure(figsize=(4 * len(plants), 3.6))
    axes = fig.subplots(1, len(plants), sharey=True, squeeze=False)[0]
    for ax, (name, L) in zip(axes, data.items()):
        n = L.shape[1]
        first = True
        for i in range(n):
            for j in range(n):
                if i != j:
                    ax.loglog(f, L[:, i, j], color="0.5", alpha=0.4, lw=0.9,
                              label="off-diagonal" if first else None)
                    first = False
        for i in range(n):
            ax.loglog(f, L[:, i, i], label=f"$\\Lambda_{{{i + 1}{i + 1}}}$")
        ax.set_title(name)
        ax.set_xlabel(LABELS["freq"])
        ax.set_xlim(f[0], f[-1])
        ax.set_ylim(*ylim)
        ax.legend(loc="lower left", ncol=2)
    axes[0].set_ylabel(LABELS["rga"])
    fig.tight_layout()
    return fig


def rga_number(f, numbers, *, ax=None):
    """RGA-number of several plants over frequency.

    Parameters
    ----------
    f : array_like, shape (N,)
        Frequencies [Hz].
    numbers : dict of str -> ndarray, shape (N,)
        RGA-number of each plant [-] (from
        :func:`decoupling.metrics.rga_number`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If ``f`` or an RGA-number array is not real and numeric,
        ``numbers`` is not a dict or ``ax`` is not an Axes.
    ValueError
        If ``f`` is empty, not 1-D, negative or not finite, or an
        RGA-number array is not finite or not of shape ``(N,)``.
    """
    f = as_frequencies(f, "f", unit="Hz")
    numbers = {name: as_array(r, f"numbers[{name!r}]", shape=(f.size,))
               for name, r in _as_dict(numbers, "numbers").items()}
    fig, ax = _fig_ax(ax)
    for name, r in numbers.items():
        ax.loglog(f, r, label=name)
    ax.set_xlabel(LABELS["freq"])
    ax.set_ylabel(LABELS["rga_number"])
    ax.set_xlim(f[0], f[-1])
    ax.legend(loc="best")
    return fig


def loop_gains(f, gains, *, ax=None, fc=None):
    """Diagonal elements of loop gains (magnitude), with the crossover.

    Parameters
    ----------
    f : array_like, shape (N,)
        Frequencies [Hz].
    gains : dict of str -> ndarray, shape (N, n, n)
        Loop-gain frequency responses [-]; only the diagonal is drawn.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: a new figure).
    fc : float, optional
        Crossover frequency [Hz] to mark, > 0.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If ``f`` or a loop gain is not numeric (``f`` complex), ``gains`` is
        not a dict, ``ax`` is not an Axes or ``fc`` not a real number.
    ValueError
        If ``f`` is empty, not 1-D, negative or not finite, a loop gain is
        not ``(N, n, n)``, not finite or has not one matrix per frequency,
        or ``fc`` is not positive and finite.
    """
    f = as_frequencies(f, "f", unit="Hz")
    data = {}
    for name, L in _as_dict(gains, "gains").items():
        L = _square_response(L, f"gains[{name!r}]")
        _check_n(f, L, f"gains[{name!r}]")
        data[name] = L
    fc = None if fc is None else as_positive(fc, "fc")
    fig, ax = _fig_ax(ax)
    styles = ["-", "--", ":", "-."]
    for k, (name, L) in enumerate(data.items()):
        for i in range(L.shape[1]):
            ax.loglog(f, np.abs(L[:, i, i]), color=f"C{i}", ls=styles[k % 4],
                      label=f"{name} $L_{{{i + 1}{i + 1}}}$")
    ax.axhline(1.0, color="k", lw=0.8)
    if fc:
        ax.axvline(fc, color="k", ls="--", lw=0.8)
    ax.set_xlabel(LABELS["freq"])
    ax.set_ylabel(LABELS["loop"])
    ax.set_xlim(f[0], f[-1])
    ax.legend(loc="best", ncol=2)
    return fig


def _channel_responses(f, responses, channels):
    """Check a dict of responses ``(N, p, m)`` against ``f`` and the
    ``(output, input)`` channels; return it with arrays."""
    data = {}
    for name, H in _as_dict(responses, "responses").items():
        H = _as_response(H, f"responses[{name!r}]")
        _check_n(f, H, f"responses[{name!r}]")
        for i, j in channels:
            _check_channel(i, j, H, f"responses[{name!r}]")
        data[name] = H
    return data


def _draw_channels(axes, f, data, channels, labels):
    """One panel per channel: the magnitude of every response, log-log."""
    for a, (ax, (i, j)) in enumerate(zip(axes, channels)):
        for k, (name, H) in enumerate(data.items()):
            ax.loglog(f, np.abs(H[:, i, j]), color=f"C{k}", label=name)
        ax.set_xlabel(LABELS["freq"])
        ax.set_xlim(f[0], f[-1])
        if labels:
            ax.set_title(labels[a])


def transmissibility(f, responses, *, channels, labels=None, fig=None,
                     ylim=(1e-4, 1e2)):
    """Transmissibility (absolute payload motion / ground motion) panels.

    Parameters
    ----------
    f : array_like, shape (N,)
        Frequencies [Hz].
    responses : dict of str -> ndarray, shape (N, p, m)
        Frequency responses from ground accelerations to absolute payload
        accelerations [-], e.g. open loop and closed loops.
    channels : list of (int, int)
        ``(output, input)`` pairs (0-based) to draw, one panel each.
    labels : list of str, optional
        Panel titles, one per channel.
    fig : matplotlib.figure.Figure, optional
        Figure to draw in (default: a new one).
    ylim : (float, float)
        Limits of the transmissibility axis, ``0 < lo < hi``.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If ``f`` or a response is not numeric (``f`` complex),
        ``responses`` is not a dict, ``channels`` is not a list of integer
        pairs, a label is not a string, ``fig`` is not a Figure or ``ylim``
        not a pair.
    ValueError
        If ``f`` is empty, not 1-D, negative or not finite, a response is
        not 3-D, not finite or has not one matrix per frequency,
        ``channels`` is empty or has a pair out of range, ``labels`` does
        not have one entry per channel, or ``ylim`` is not
        ``0 < lo < hi``.
    """
    import matplotlib.pyplot as plt

    f = as_frequencies(f, "f", unit="Hz")
    channels = _as_channels(channels)
    data = _channel_responses(f, responses, channels)
    labels = as_names(labels, len(channels), "labels")
    ylim = _as_lim(ylim, "ylim")
    fig = _check_fig(fig)
    if fig is None:
        fig = plt.figure(figsize=(3.3 * len(channels), 3.4))
    axes = fig.subplots(1, len(channels), sharey=True, squeeze=False)[0]
    _draw_channels(axes, f, data, channels, labels)
    for ax in axes:
        ax.set_ylim(*ylim)
    axes[0].set_ylabel(LABELS["transmissibility"])
    axes[0].legend(loc="lower left")
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------
# Manipulators: joints, struts and frames (chapters 3 to 5)
# ----------------------------------------------------------------------
def _as_view(view):
    """``(elevation, azimuth)`` [deg], two finite real numbers."""
    if isinstance(view, (str, bytes)) or not hasattr(view, "__len__") \
            or len(view) != 2:
        raise TypeError(f"view must be a pair (elevation, azimuth) in deg, "
                        f"got {view!r}")
    return as_real(view[0], "view"), as_real(view[1], "view")


def _frames_arg(frames, d):
    """Normalise ``frames`` to a list of (label, origin (d,), axes (d, d))."""
    out = []
    for label, val in _as_dict(frames or {}, "frames").items():
        if isinstance(val, tuple) and len(val) == 2:
            o, R = val
            R = as_array(R, f"frames[{label!r}] rotation", shape=(d, d))
        else:
            o, R = val, np.eye(d)
        o = as_array(o, f"frames[{label!r}]", shape=(d,))
        out.append((label, o, R))
    return out


def _struts_arg(b, s, a, d_allowed):
    b = as_array(b, "b", ndim=2)
    if b.shape[1] not in d_allowed:
        raise ValueError(f"b must have shape (n, {' or '.join(map(str, d_allowed))}), "
                         f"got {b.shape}")
    if s is not None:
        s = as_array(s, "s", shape=b.shape)
        norms = np.linalg.norm(s, axis=1)
        if np.any(norms == 0):
            raise ValueError("s has a zero-length direction")
        s = s / norms[:, None]
    if a is not None:
        a = as_array(a, "a", shape=b.shape)
    return b, s, a


def _extent(*arrays):
    pts = np.vstack([np.atleast_2d(x) for x in arrays if x is not None])
    span = float(np.max(np.ptp(pts, axis=0))) if len(pts) > 1 else 1.0
    return pts, span if span > 0 else 1.0


def manipulator_2d(b, s=None, *, a=None, frames=None, k=None, length=None,
                   lines=False, labels=True, ax=None, title=None):
    """Planar manipulator: joints, struts, lines of action and frames.

    Parameters
    ----------
    b : array_like, shape (n, 2)
        Body-side joint points [m].
    s : array_like, shape (n, 2), optional
        Strut directions [-], drawn as arrows of ``length`` from ``b``.
    a : array_like, shape (n, 2), optional
        Ground-side joint points [m]; the strut is drawn as a segment
        ``a -> b`` (with or without ``s``).
    frames : dict of str -> origin (2,) or (origin, rotation (2, 2)), optional
        Frames to draw as axis pairs, e.g. ``{"{M}": [0, 0], "{K}": O_K}``;
        the labels go next to the origins.
    k : array_like, shape (n,), optional
        Strut stiffnesses [N/m], written next to the joints.
    length : float, optional
        Arrow and frame-axis length [m] (default: a fifth of the drawing).
    lines : bool
        Also draw each strut's line of action (dashed), whose distances to
        an origin give the lever arms ``b x s``.
    labels : bool
        Number the struts (1-based).
    ax : matplotlib.axes.Axes, optional
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        On arrays of the wrong shape or non-finite values, a zero-length
        direction in ``s``, or a ``length`` that is not positive.
    TypeError
        If an array is not real and numeric, ``frames`` is not a dict,
        ``length`` is not a real number, ``lines`` or ``labels`` is not a
        bool, or ``ax`` is not an Axes.
    """
    b, s, a = _struts_arg(b, s, a, (2,))
    fr = _frames_arg(frames, 2)
    n = b.shape[0]
    if k is not None:
        k = as_array(k, "k", shape=(n,))
    lines = as_bool(lines, "lines")
    labels = as_bool(labels, "labels")
    pts, span = _extent(b, a, *[o for _, o, _ in fr])
    L = 0.2 * span if length is None else as_positive(length, "length")
    fig, ax = _fig_ax(ax, figsize=(5.5, 4.5))
    for i in range(n):
        c = f"C{i % 10}"
        if a is not None:
            ax.plot(*np.c_[a[i], b[i]], color=c, lw=2.5, alpha=0.6)
            ax.plot(*a[i], "s", color=c, ms=5)
        if s is not None:
            ax.annotate("", xy=b[i] + L * s[i], xytext=b[i],
                        arrowprops=dict(arrowstyle="-|>", color=c, lw=1.5))
            if lines:
                t = np.array([-3.0, 3.0]) * span
                ax.plot(b[i, 0] + t * s[i, 0], b[i, 1] + t * s[i, 1], ls=":",
                        color=c, lw=0.9)
        ax.plot(*b[i], "o", color=c, ms=6, label=f"$b_{{{i + 1}}}$" if labels else None)
        if labels or k is not None:
            txt = (f"{i + 1}" if labels else "") + \
                  (f" (k={k[i]:g})" if k is not None else "")
            ax.annotate(txt, b[i], xytext=(5, -11), textcoords="offset points",
                        fontsize=8, color=c)
    for j, (label, o, R) in enumerate(fr):
        c = "k" if j == 0 else ("C3" if j == 1 else f"C{(j + 4) % 10}")
        for axis in range(2):
            ax.annotate("", xy=o + 0.8 * L * R[:, axis], xytext=o,
                        arrowprops=dict(arrowstyle="->", color=c, lw=1.4))
        ax.plot(*o, "o", color=c, ms=4, mfc="white")
        ax.annotate(label, o, xytext=(-14, -13), textcoords="offset points",
                    color=c, fontsize=9)
    lo, hi = pts.min(0) - 0.35 * span, pts.max(0) + 0.35 * span
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel(LABELS["x"])
    ax.set_ylabel(LABELS["y"])
    if title:
        ax.set_title(title)
    return fig


def manipulator_3d(b, s=None, *, a=None, frames=None, points=None,
                   length=None, labels=True, ax=None, title=None,
                   view=(22, -60)):
    """Spatial manipulator: joints, struts (segments or arrows) and frames.

    Parameters
    ----------
    b : array_like, shape (n, 3)
        Body-side joint points [m].
    s : array_like, shape (n, 3), optional
        Strut directions [-], drawn as arrows of ``length`` from ``b``.
    a : array_like, shape (n, 3), optional
        Ground-side joint points [m]; struts drawn as segments ``a -> b``
        (e.g. the legs of a Stewart platform).
    frames : dict of str -> origin (3,) or (origin, rotation (3, 3)), optional
        Frames drawn as labelled x (red), y (green), z (blue) triads.
    points : dict of str -> array_like (m, 3), optional
        Other labelled points [m] (e.g. spring attachment points).
    length : float, optional
        Arrow and triad length [m] (default: a fifth of the drawing).
    labels : bool
        Number the struts (1-based).
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        A 3-D axes (``projection="3d"``).
    title : str, optional
    view : (float, float)
        Elevation and azimuth [deg].

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        On arrays of the wrong shape or non-finite values, a zero-length
        direction in ``s``, a ``length`` that is not positive, a ``view``
        that is not finite, or an ``ax`` that is not a 3-D axes.
    TypeError
        If an array is not real and numeric, ``frames`` or ``points`` is
        not a dict, ``length`` is not a real number, ``labels`` is not a
        bool, or ``view`` is not a pair of real numbers.
    """
    import matplotlib.pyplot as plt

    b, s, a = _struts_arg(b, s, a, (3,))
    fr = _frames_arg(frames, 3)
    pts_extra = {lab: as_array(p, f"points[{lab!r}]", ndim=2, shape=(None, 3))
                 for lab, p in _as_dict(points or {}, "points").items()}
    n = b.shape[0]
    labels = as_bool(labels, "labels")
    view = _as_view(view)
    if ax is None:
        fig = plt.figure(figsize=(6, 5))
        ax = fig.add_subplot(projection="3d")
    else:
        if getattr(ax, "name", "") != "3d":
            raise ValueError("ax must be a 3-D axes (projection='3d')")
        fig = ax.figure
    pts, span = _extent(b, a, *[o for _, o, _ in fr], *pts_extra.values())
    L = 0.2 * span if length is None else as_positive(length, "length")
    for i in range(n):
        c = f"C{i % 10}"
        if a is not None:
            ax.plot(*np.c_[a[i], b[i]], color=c, lw=2.2, alpha=0.75)
            ax.scatter(*a[i], color=c, marker="s", s=14)
        if s is not None:
            ax.quiver(*b[i], *(L * s[i]), color=c, lw=1.4,
                      arrow_length_ratio=0.25)
        ax.scatter(*b[i], color=c, s=20, depthshade=False)
        if labels:
            ax.text(*(b[i] + 0.03 * span), f"{i + 1}", color=c, fontsize=7)
    for j, (lab, p) in enumerate(pts_extra.items()):
        ax.scatter(*p.T, marker="^", s=30, color=f"C{(j + 6) % 10}", label=lab,
                   depthshade=False)
    for label, o, R in fr:
        for axis, c in enumerate(("tab:red", "tab:green", "tab:blue")):
            ax.quiver(*o, *(0.8 * L * R[:, axis]), color=c, lw=1.6,
                      arrow_length_ratio=0.2)
        ax.scatter(*o, color="k", s=10)
        ax.text(*(o - 0.06 * span), label, fontsize=9)
    mid = 0.5 * (pts.min(0) + pts.max(0))
    half = 0.5 * span + 0.5 * L
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel(LABELS["x"])
    ax.set_ylabel(LABELS["y"])
    ax.set_zlabel(LABELS["z"])
    ax.locator_params(nbins=4)
    ax.view_init(*view)
    if pts_extra:
        ax.legend(loc="upper left")
    if title:
        ax.set_title(title)
    return fig


def response_panels(f, responses, *, channels, ylabels, labels=None, fig=None,
                    ylim=None):
    """Magnitude of chosen elements of several responses, one panel each.

    Like :func:`transmissibility`, but every panel has its own y label, for
    elements that carry units (e.g. the coupling from a ground rotation to a
    payload translation, [m/rad]).

    Parameters
    ----------
    f : array_like, shape (N,)
        Frequencies [Hz].
    responses : dict of str -> ndarray, shape (N, p, m)
        Frequency responses to compare (e.g. open and closed loops).
    channels : list of (int, int)
        ``(output, input)`` pairs (0-based), one panel each.
    ylabels : list of str
        One y label (with units) per panel.
    labels : list of str, optional
        Panel titles.
    fig : matplotlib.figure.Figure, optional
        Figure to draw in (default: a new one).
    ylim : (float, float), optional
        Magnitude limits, ``0 < lo < hi``.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If ``f`` or a response is not numeric (``f`` complex),
        ``responses`` is not a dict, ``channels`` is not a list of integer
        pairs, a label is not a string, ``fig`` is not a Figure or ``ylim``
        not a pair.
    ValueError
        If ``f`` is empty, not 1-D, negative or not finite, a response is
        not 3-D, not finite or has not one matrix per frequency,
        ``channels`` is empty or has a pair out of range, ``ylabels`` (or
        ``labels``) does not have one entry per channel, or ``ylim`` is not
        ``0 < lo < hi``.
    """
    import matplotlib.pyplot as plt

    f = as_frequencies(f, "f", unit="Hz")
    channels = _as_channels(channels)
    ylabels = as_names(ylabels, len(channels), "ylabels")
    if ylabels is None:
        raise TypeError("ylabels must be a list of str (one y label per "
                        "channel), got None")
    labels = as_names(labels, len(channels), "labels")
    data = _channel_responses(f, responses, channels)
    ylim = _as_lim(ylim, "ylim")
    fig = _check_fig(fig)
    if fig is None:
        fig = plt.figure(figsize=(3.5 * len(channels), 3.4))
    axes = fig.subplots(1, len(channels), squeeze=False)[0]
    _draw_channels(axes, f, data, channels, labels)
    for ax, yl in zip(axes, ylabels):
        ax.set_ylabel(yl)
        if ylim:
            ax.set_ylim(*ylim)
    axes[0].legend(loc="best")
    fig.tight_layout()
    return fig


def diag_offdiag_bode(H, f, *, labels=None, ylabel=LABELS["acc_force"],
                      fig=None, ylim=None):
    """Magnitude of diagonal vs off-diagonal elements, and the diagonal phase.

    Parameters
    ----------
    H : ndarray, complex, shape (N, n, n) or control.StateSpace
        Frequency response (or the system, evaluated at ``2 pi f``).
    f : array_like, shape (N,)
        Frequencies [Hz].
    labels : list of str, optional
        Names of the ``min(p, m)`` diagonal elements.
    ylabel : str
        Magnitude label with units.
    fig : matplotlib.figure.Figure, optional
        Figure to draw in (default: a new one).
    ylim : (float, float), optional
        Magnitude limits, ``0 < lo < hi``.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: magnitude (as :func:`diag_offdiag`) and phase [deg].

    Raises
    ------
    TypeError
        If ``f`` or ``H`` is not numeric (``f`` complex), a label is not a
        string, ``fig`` is not a Figure or ``ylim`` not a pair.
    ValueError
        If ``f`` is empty, not 1-D, negative or not finite, ``H`` is not 3-D
        or not finite, its number of frequencies differs from ``f``'s,
        ``labels`` does not have one entry per diagonal element, ``ylim``
        is not ``0 < lo < hi``, or ``2 pi f`` hits a pole of the system
        (see :func:`decoupling.freqresp`).
    """
    import matplotlib.pyplot as plt

    f = as_frequencies(f, "f", unit="Hz")
    if hasattr(H, "A"):
        H = freqresp(H, 2 * np.pi * f)
    H = _as_response(H)
    _check_n(f, H)
    labels = as_names(labels, min(H.shape[1], H.shape[2]), "labels")
    ylim = _as_lim(ylim, "ylim")
    fig = _check_fig(fig)
    if fig is None:
        fig = plt.figure(figsize=(7, 5.2))
    ax_m, ax_p = fig.subplots(2, 1, sharex=True,
                              gridspec_kw={"height_ratios": [2, 1]})
    diag_offdiag(H, f, ax=ax_m, labels=labels, ylabel=ylabel, ylim=ylim)
    ax_m.set_xlabel("")
    n = min(H.shape[1], H.shape[2])
    for i in range(n):
        ax_p.semilogx(f, np.degrees(np.angle(H[:, i, i])))
    ax_p.set_ylim(-200, 200)
    ax_p.set_yticks([-180, -90, 0, 90, 180])
    ax_p.set_xlabel(LABELS["freq"])
    ax_p.set_ylabel(LABELS["phase"])
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------
# Stewart platform geometry (chapter 5)
# ----------------------------------------------------------------------
def stewart_geometry(model=None, *, spring_bottom_z=None, ax=None,
                     view=(18, -62), title=None):
    """3-D drawing of the Stewart platform from its model's parameters.

    Draws, with :func:`manipulator_3d`, the legs between the bottom joints
    ``a_i`` (squares) and the top joints ``b_i`` (dots), the centre of mass
    {M} of the top platform with its axes (where the 6-axis inertial sensor
    sits), and adds the outlines of the two platforms (through the joints)
    and the three 3-axis springs (zig-zag lines from their bottom to their
    top ends).

    Parameters
    ----------
    model : RigidBodyModel, optional
        From :func:`decoupling.plants.stewart_model` (default: the report's
        parameters). Its actuator points and directions give ``b_i`` and
        ``s_i``; ``a_i = b_i - l s_i`` with ``l`` the leg length of
        :data:`decoupling.plants.STEWART_PARAMETERS` scaled to the model.
    spring_bottom_z : float, optional
        Height of the springs' bottom ends [m] relative to {M} (default
        ``STEWART_PARAMETERS["spring_bottom_z"]``); the top ends are the
        model's spring points.
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        A 3-D axes (``projection="3d"``).
    view : (float, float)
        Elevation and azimuth [deg].
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If ``model`` is not a 6-DoF (spatial)
        :class:`decoupling.plants.RigidBodyModel`, ``spring_bottom_z`` is
        not a real number, or ``view`` is not a pair of real numbers.
    ValueError
        If ``spring_bottom_z`` is not finite or is not below the spring top
        ends, ``view`` is not finite, or ``ax`` is not a 3-D axes.
    """
    from . import plants

    if model is None:
        model = plants.stewart_model()
    if not isinstance(model, plants.RigidBodyModel) or model.ndof != 6:
        raise TypeError(f"model must be a 6-DoF plants.RigidBodyModel (e.g. "
                        f"plants.stewart_model()), got {type(model).__name__}")
    P = plants.STEWART_PARAMETERS
    zb = P["spring_bottom_z"] if spring_bottom_z is None else spring_bottom_z
    zb = float(as_array(zb, "spring_bottom_z", ndim=0))
    b = model.actuator_points
    s = model.actuator_dirs
    # leg length: the report's legs all have the same length; recover it
    # from the default geometry's joint pairs
    leg = float(np.linalg.norm(P["b"] - P["a"], axis=1).mean())
    a = b - leg * s
    tops = np.unique(np.round(model.spring_points, 12), axis=0)
    if np.any(tops[:, 2] <= zb):
        raise ValueError(f"spring_bottom_z must be below the spring top ends "
                         f"(z = {tops[:, 2].min():.4g} m), got {zb:.4g}")
    bottoms = tops.copy()
    bottoms[:, 2] = zb
    fig = manipulator_3d(b, a=a, frames={"{M}": np.zeros(3)},
                         points={"sensor at {M}": np.zeros((1, 3))},
                         ax=ax, view=view, title=title)
    ax = fig.axes[0] if ax is None else ax
    for pts, c in ((a, "0.45"), (b, "0.15")):
        ang = np.arctan2(pts[:, 1], pts[:, 0])
        ring = pts[np.argsort(ang)]
        ring = np.vstack([ring, ring[:1]])
        ax.plot(*ring.T, color=c, lw=0.8, ls="--")
    for k, (p0, p1) in enumerate(zip(bottoms, tops)):
        t = np.linspace(0.0, 1.0, 41)
        wig = np.where((t > 0.15) & (t < 0.85),
                       np.sin(2 * np.pi * 6 * (t - 0.15) / 0.7), 0.0)
        r = 0.004 * wig
        line = p0[None] + t[:, None] * (p1 - p0)[None]
        line[:, 0] += r
        ax.plot(*line.T, color="C7", lw=1.1,
                label="3-axis springs" if k == 0 else None)
    ax.legend(loc="upper left", fontsize=7)
    return fig


def placement_map(pmap, *, fig=None, floor=1e-10, points=None):
    """Heat maps of the decoupling quality over the actuator positions.

    Two rows (RGA-number at the crossover; largest Gershgorin radius over
    the band) by two columns (Jacobian; SVD decoupling), logarithmic colour
    scales shared along each row. The Gershgorin maps carry the contour
    ``radius = 1`` (diagonal dominance over the whole band inside it); the
    Jacobian maps the dashed locus ``pmap.tuning = 1`` where the uncoupled
    rotation and x modes have the same frequency; the dotted line is the
    body's edge ``la = l/2``; masked (degenerate) geometries are hatched.

    Parameters
    ----------
    pmap : decoupling.sweep.PlacementMap
        From :func:`decoupling.sweep.placement_map`.
    fig : matplotlib.figure.Figure, optional
        Figure to draw in (default: a new one).
    floor : float
        Values below ``floor`` [-] (perfect decoupling, round-off) are drawn
        in the lowest colour; the colour bar says so.
    points : dict of str -> (la, ha), optional
        Geometries to mark [m]; default the report's nominal, "moved
        actuators" (section 1.11) and combined-decoupling (1.12.3) points.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If ``pmap`` is not a :class:`decoupling.sweep.PlacementMap`,
        ``floor`` is not a real number, ``points`` is not a dict of real
        pairs, or ``fig`` is not a Figure.
    ValueError
        If ``floor`` is not positive and finite, or a point is not a
        finite pair ``(la, ha)``.
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    from . import sweep

    if not isinstance(pmap, sweep.PlacementMap):
        raise TypeError(f"pmap must be a sweep.PlacementMap (from "
                        f"sweep.placement_map), got {type(pmap).__name__}")
    floor = as_positive(floor, "floor")
    if points is None:
        points = {"nominal (1.2)": sweep.NOMINAL,
                  "moved actuators (1.11)": sweep.MOVED,
                  "combined decoupling (1.12.3)": sweep.COMBINED}
    points = {lab: tuple(as_array(v, f"points[{lab!r}]", shape=(2,)))
              for lab, v in _as_dict(points, "points").items()}
    fig = _check_fig(fig)
    if fig is None:
        fig = plt.figure(figsize=(9.5, 7.4))
    axes = fig.subplots(2, 2, sharex=True, sharey=True)
    rows = [("rga", f"RGA-number at {pmap.fc:g} Hz [-]"),
            ("gershgorin", f"max Gershgorin radius, {pmap.f[0]:g}-"
                           f"{pmap.f[-1]:g} Hz [-]")]
    cols = [("jacobian", "Jacobian decoupling"), ("svd", "SVD decoupling")]
    markers = ["*", "D", "o", "s", "^"]
    l_half = pmap.parameters.get("l", 1.0) / 2
    for r, (metric, label) in enumerate(rows):
        data = [np.ma.masked_invalid(getattr(pmap, f"{metric}_{c}"))
                for c, _ in cols]
        vmax = max(float(d.max()) for d in data)
        norm = LogNorm(vmin=floor, vmax=max(vmax, 10 * floor))
        for c, ((name, title), Z) in enumerate(zip(cols, data)):
            ax = axes[r, c]
            cmap = plt.get_cmap("viridis").with_extremes(bad="0.85")
            mesh = ax.pcolormesh(pmap.la, pmap.ha, np.ma.maximum(Z, floor),
                                 norm=norm, cmap=cmap, shading="nearest",
                                 rasterized=True)
            if np.any(np.ma.getmaskarray(Z)):
                ax.contourf(pmap.la, pmap.ha,
                            np.ma.getmaskarray(Z).astype(float), levels=[0.5, 1.5],
                            colors="none", hatches=["//"])
            if metric == "gershgorin" and Z.min() < 1 < Z.max():
                ax.contour(pmap.la, pmap.ha, Z.filled(np.nan), levels=[1.0],
                           colors="w", linewidths=1.2)
            ax.axvline(l_half, color="w", ls=":", lw=0.9)
            if name == "jacobian" and pmap.tuning is not None:
                ax.contour(pmap.la, pmap.ha, pmap.tuning, levels=[1.0],
                           colors="C1", linestyles="--", linewidths=1.0)
            for k, (lab, (x, y)) in enumerate(points.items()):
                ax.plot(x, y, markers[k % len(markers)], color="C3", mec="w",
                        ms=9 if k == 0 else 7, label=lab)
            if r == 0:
                ax.set_title(title)
            if r == 1:
                ax.set_xlabel(r"$l_a$, vertical struts at $x = \pm l_a$ [m]")
            if c == 0:
                ax.set_ylabel(r"$h_a$, horizontal strut at $y = -h_a$ [m]")
            ax.grid(False)
        cb = fig.colorbar(mesh, ax=list(axes[r]), extend="min", shrink=0.9)
        cb.set_label(label + f"\n(values < {floor:g} at the floor)", fontsize=8)
    axes[0, 0].legend(loc="lower right", fontsize=7, framealpha=0.9)
    return fig


def placement_detail(detail, *, pmap=None, fig=None):
    """One actuator geometry: its drawing and the Gershgorin radii.

    Parameters
    ----------
    detail : dict
        From :func:`decoupling.sweep.geometry_detail` (keys ``"la"``,
        ``"ha"`` [m], ``"f"``, ``"fc"`` [Hz], ``"radii"``,
        ``"rga_number"`` are used).
    pmap : decoupling.sweep.PlacementMap, optional
        If given, a third panel shows its SVD Gershgorin map with the
        geometry marked.
    fig : matplotlib.figure.Figure, optional
        Figure to draw in (default: a new one).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    TypeError
        If ``detail`` is not a dict, ``pmap`` is neither ``None`` nor a
        :class:`decoupling.sweep.PlacementMap`, ``fig`` is not a Figure, or
        an entry of ``detail`` has the wrong type (``la``, ``ha``, ``fc`` and
        the RGA-numbers must be real numbers; ``f`` and ``radii`` as for
        :func:`gershgorin`).
    ValueError
        If ``detail`` lacks one of the keys above, or an entry has a bad
        value (non-finite ``la``/``ha``, ``fc`` not positive; ``f`` and
        ``radii`` as for :func:`gershgorin`).
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
    from matplotlib.patches import Rectangle

    from . import plants, sweep

    if not isinstance(detail, Mapping):
        raise TypeError(f"detail must be a dict (from sweep.geometry_detail), "
                        f"got {type(detail).__name__}")
    missing = [k for k in ("la", "ha", "f", "fc", "radii", "rga_number")
               if k not in detail]
    if missing:
        raise ValueError(f"detail must be a dict from sweep.geometry_detail; "
                         f"it lacks the key(s) {missing}")
    if pmap is not None and not isinstance(pmap, sweep.PlacementMap):
        raise TypeError(f"pmap must be a sweep.PlacementMap or None, got "
                        f"{type(pmap).__name__}")
    la = as_real(detail["la"], "detail['la']")
    ha = as_real(detail["ha"], "detail['ha']")
    fc = as_positive(detail["fc"], "detail['fc']")
    rga_n = _as_dict(detail["rga_number"], "detail['rga_number']")
    missing = [k for k in ("Jacobian", "SVD") if k not in rga_n]
    if missing:
        raise ValueError(f"detail['rga_number'] lacks the key(s) {missing}")
    rga_j = as_real(rga_n["Jacobian"], "detail['rga_number']['Jacobian']")
    rga_s = as_real(rga_n["SVD"], "detail['rga_number']['SVD']")
    fig = _check_fig(fig)
    ncol = 3 if pmap is not None else 2
    if fig is None:
        fig = plt.figure(figsize=(3.6 * ncol + 1, 3.8))
    axes = fig.subplots(1, ncol, gridspec_kw={"width_ratios": [1, 1.6] +
                                              ([1.3] if pmap is not None else [])})
    p = plants.gravimeter_parameters(la=la, ha=ha)
    model = plants.gravimeter_model(la=la, ha=ha)
    b, s = model.actuator_points, model.actuator_dirs
    ax = axes[0]
    ax.add_patch(Rectangle((-p["l"] / 2, -p["h"] / 2), p["l"], p["h"],
                           fc="0.9", ec="k", lw=1))
    manipulator_2d(b, a=b - p["deq"] * s, frames={"{M}": [0.0, 0.0]}, ax=ax)
    sp = model.sensor_points
    ax.plot(sp[:, 0], sp[:, 1], "^", color="k", ms=7, label="accelerometers")
    ax.legend(loc="upper center", fontsize=6, ncol=2)
    ax.set_aspect("equal")
    ax.set_xlim(-p["l"] / 2 - p["deq"] - 0.15, max(p["l"] / 2, la) + 0.15)
    ax.set_ylim(-p["h"] / 2 - p["deq"] - 0.15, p["h"] / 2 + 0.6)
    ax.set_title(f"$l_a$ = {la:.3g} m, $h_a$ = {ha:.3g} m",
                 fontsize=8)
    ax.set_xlabel(LABELS["x"])
    ax.set_ylabel(LABELS["y"])
    gershgorin(detail["f"], detail["radii"], ax=axes[1], ylim=(1e-6, 1e3))
    axes[1].set_title("RGA-number at {:g} Hz: Jacobian {:.2g}, SVD {:.2g}".format(
        fc, rga_j, rga_s), fontsize=8)
    if pmap is not None:
        ax = axes[2]
        Z = np.ma.maximum(pmap.gershgorin_svd, 1e-6)
        mesh = ax.pcolormesh(pmap.la, pmap.ha, Z, norm=LogNorm(), shading="nearest",
                             rasterized=True)
        fig.colorbar(mesh, ax=ax, label="max Gershgorin radius [-]")
        ax.plot(la, ha, "*", color="C3", mec="w", ms=11)
        ax.set_title("SVD: max Gershgorin radius", fontsize=8)
        ax.set_xlabel(r"$l_a$ [m]")
        ax.set_ylabel(r"$h_a$ [m]")
        ax.grid(False)
    fig.tight_layout()
    return fig
