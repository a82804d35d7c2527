"""Figures of the book: compute first, then draw.

Every function takes data (frequency responses ``(N, p, m)``, frequencies)
or systems, accepts ``ax=None`` (or ``fig=None`` for multi-axes figures),
never calls ``plt.show()`` and returns the :class:`matplotlib.figure.Figure`.
Axis labels carry units, from :data:`LABELS`.
"""
from __future__ import annotations

import numpy as np

from ._freqresp import freqresp
from ._validate import as_array, as_frequencies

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
    """Apply the book's matplotlib style (a context-free rcParams update)."""
    import matplotlib as mpl

    mpl.rcParams.update({
        "figure.dpi": 100, "savefig.dpi": 120, "figure.figsize": (7, 4.2),
        "axes.grid": True, "grid.alpha": 0.35, "axes.grid.which": "both",
        "axes.spines.top": False, "axes.spines.right": False,
        "legend.fontsize": 8, "legend.framealpha": 0.85,
        "font.size": 9, "lines.linewidth": 1.3,
    })


def hz(omega):
    """Angular frequency [rad/s] to frequency [Hz]."""
    return np.asarray(omega) / (2 * np.pi)


def _fig_ax(ax, figsize=None):
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    else:
        fig = ax.figure
    return fig, ax


def _as_response(H, name="H"):
    return as_array(H, name, ndim=3, allow_complex=True)


def _check_n(f, H):
    f = as_frequencies(f, "f")
    if f.shape[0] != H.shape[0]:
        raise ValueError(f"f has {f.shape[0]} frequencies but the response has "
                         f"{H.shape[0]}")
    return f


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
        Add a phase row under each magnitude row.
    inputs, outputs : list of str, optional
        Signal names for the titles (default: the system's names).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    f = as_frequencies(f, "f")
    if hasattr(G, "A"):
        inputs = inputs or list(G.input_labels)
        outputs = outputs or list(G.output_labels)
        H = freqresp(G, 2 * np.pi * f)
    else:
        H = _as_response(G, "G")
    _check_n(f, H)
    N, p, m = H.shape
    inputs = inputs or [f"u{j + 1}" for j in range(m)]
    outputs = outputs or [f"y{i + 1}" for i in range(p)]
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
    f : array_like, shape (N,)
        Frequencies [Hz].
    labels : list of str, optional
        Names of the diagonal elements, e.g. ``["$G_x(1,1)$", ...]``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    f = as_frequencies(f, "f")
    if hasattr(H, "A"):
        H = freqresp(H, 2 * np.pi * f)
    H = _as_response(H)
    _check_n(f, H)
    fig, ax = _fig_ax(ax)
    N, p, m = H.shape
    n = min(p, m)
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
        Radii of each plant (e.g. ``{"Coupled": ..., "SVD": ..., "Jacobian":
        ...}``), from :func:`decoupling.metrics.gershgorin_radii`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    f = as_frequencies(f, "f")
    fig, ax = _fig_ax(ax)
    for k, (name, r) in enumerate(radii.items()):
        r = as_array(r, f"radii[{name!r}]", ndim=2)
        if r.shape[0] != f.size:
            raise ValueError(f"radii[{name!r}] must have {f.size} rows, got {r.shape}")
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
        RGA of each plant (from :func:`decoupling.metrics.rga`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    f = as_frequencies(f, "f")
    if fig is None:
        fig = plt.figure(figsize=(4 * len(plants), 3.6))
    axes = fig.subplots(1, len(plants), sharey=True, squeeze=False)[0]
    for ax, (name, L) in zip(axes, plants.items()):
        L = np.abs(_as_response(L, f"plants[{name!r}]"))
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

    Returns
    -------
    matplotlib.figure.Figure
    """
    f = as_frequencies(f, "f")
    fig, ax = _fig_ax(ax)
    for name, r in numbers.items():
        ax.loglog(f, as_array(r, f"numbers[{name!r}]", shape=(f.size,)), label=name)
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
        Loop-gain frequency responses; only the diagonal is drawn.
    fc : float, optional
        Crossover frequency [Hz] to mark.

    Returns
    -------
    matplotlib.figure.Figure
    """
    f = as_frequencies(f, "f")
    fig, ax = _fig_ax(ax)
    styles = ["-", "--", ":", "-."]
    for k, (name, L) in enumerate(gains.items()):
        L = _as_response(L, f"gains[{name!r}]")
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


def transmissibility(f, responses, *, channels, labels=None, fig=None,
                     ylim=(1e-4, 1e2)):
    """Transmissibility (absolute payload motion / ground motion) panels.

    Parameters
    ----------
    f : array_like, shape (N,)
        Frequencies [Hz].
    responses : dict of str -> ndarray, shape (N, p, m)
        Frequency responses from ground accelerations to absolute payload
        accelerations (dimensionless), e.g. open loop and closed loops.
    channels : list of (int, int)
        ``(output, input)`` pairs to draw, one panel each.
    labels : list of str, optional
        Panel titles.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    f = as_frequencies(f, "f")
    if fig is None:
        fig = plt.figure(figsize=(3.3 * len(channels), 3.4))
    axes = fig.subplots(1, len(channels), sharey=True, squeeze=False)[0]
    for a, (ax, (i, j)) in enumerate(zip(axes, channels)):
        for k, (name, H) in enumerate(responses.items()):
            H = _as_response(H, f"responses[{name!r}]")
            ax.loglog(f, np.abs(H[:, i, j]), color=f"C{k}", label=name)
        ax.set_xlabel(LABELS["freq"])
        ax.set_xlim(f[0], f[-1])
        ax.set_ylim(*ylim)
        if labels:
            ax.set_title(labels[a])
    axes[0].set_ylabel(LABELS["transmissibility"])
    axes[0].legend(loc="lower left")
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------
# Manipulators: joints, struts and frames (chapters 3 to 5)
# ----------------------------------------------------------------------
def _frames_arg(frames, d):
    """Normalise ``frames`` to a list of (label, origin (d,), axes (d, d))."""
    out = []
    for label, val in (frames or {}).items():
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
        Strut directions, drawn as arrows of ``length`` from ``b``.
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
    ValueError, TypeError
        On arrays of the wrong shape or non-finite values.
    """
    b, s, a = _struts_arg(b, s, a, (2,))
    fr = _frames_arg(frames, 2)
    n = b.shape[0]
    if k is not None:
        k = as_array(k, "k", shape=(n,))
    pts, span = _extent(b, a, *[o for _, o, _ in fr])
    L = float(length) if length else 0.2 * span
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
        Strut directions, drawn as arrows of ``length`` from ``b``.
    a : array_like, shape (n, 3), optional
        Ground-side joint points [m]; struts drawn as segments ``a -> b``
        (e.g. the legs of a Stewart platform).
    frames : dict of str -> origin (3,) or (origin, rotation (3, 3)), optional
        Frames drawn as labelled x (red), y (green), z (blue) triads.
    points : dict of str -> array_like (m, 3), optional
        Other labelled points (e.g. spring attachment points).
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
    ValueError, TypeError
        On arrays of the wrong shape, non-finite values, or a 2-D ``ax``.
    """
    import matplotlib.pyplot as plt

    b, s, a = _struts_arg(b, s, a, (3,))
    fr = _frames_arg(frames, 3)
    pts_extra = {lab: as_array(p, f"points[{lab!r}]", ndim=2, shape=(None, 3))
                 for lab, p in (points or {}).items()}
    n = b.shape[0]
    if ax is None:
        fig = plt.figure(figsize=(6, 5))
        ax = fig.add_subplot(projection="3d")
    else:
        if getattr(ax, "name", "") != "3d":
            raise ValueError("ax must be a 3-D axes (projection='3d')")
        fig = ax.figure
    pts, span = _extent(b, a, *[o for _, o, _ in fr], *pts_extra.values())
    L = float(length) if length else 0.2 * span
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
        ``(output, input)`` pairs, one panel each.
    ylabels : list of str
        One y label (with units) per panel.
    labels : list of str, optional
        Panel titles.
    ylim : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        If ``ylabels`` (or ``labels``) does not have one entry per channel,
        or a channel is out of range.
    """
    import matplotlib.pyplot as plt

    f = as_frequencies(f, "f")
    channels = list(channels)
    if len(ylabels) != len(channels):
        raise ValueError(f"ylabels must have {len(channels)} entries (one per "
                         f"channel), got {len(ylabels)}")
    if labels is not None and len(labels) != len(channels):
        raise ValueError(f"labels must have {len(channels)} entries, got "
                         f"{len(labels)}")
    if fig is None:
        fig = plt.figure(figsize=(3.5 * len(channels), 3.4))
    axes = fig.subplots(1, len(channels), squeeze=False)[0]
    for a, (ax, (i, j)) in enumerate(zip(axes, channels)):
        for k, (name, H) in enumerate(responses.items()):
            H = _as_response(H, f"responses[{name!r}]")
            _check_n(f, H)
            if not (0 <= i < H.shape[1] and 0 <= j < H.shape[2]):
                raise ValueError(f"channel {(i, j)} is out of range for "
                                 f"responses[{name!r}] of shape {H.shape}")
            ax.loglog(f, np.abs(H[:, i, j]), color=f"C{k}", label=name)
        ax.set_xlabel(LABELS["freq"])
        ax.set_ylabel(ylabels[a])
        ax.set_xlim(f[0], f[-1])
        if ylim:
            ax.set_ylim(*ylim)
        if labels:
            ax.set_title(labels[a])
    axes[0].legend(loc="best")
    fig.tight_layout()
    return fig


def diag_offdiag_bode(H, f, *, labels=None, ylabel=LABELS["acc_force"],
                      fig=None, ylim=None):
    """Magnitude of diagonal vs off-diagonal elements, and the diagonal phase.

    Parameters
    ----------
    H : ndarray, complex, shape (N, n, n) or control.StateSpace
    f : array_like, shape (N,)
        Frequencies [Hz].
    labels : list of str, optional
        Names of the diagonal elements.
    ylabel : str
        Magnitude label with units.
    ylim : (float, float), optional
        Magnitude limits.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes: magnitude (as :func:`diag_offdiag`) and phase [deg].
    """
    import matplotlib.pyplot as plt

    f = as_frequencies(f, "f")
    if hasattr(H, "A"):
        H = freqresp(H, 2 * np.pi * f)
    H = _as_response(H)
    _check_n(f, H)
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
        If ``model`` is not a 3-D :class:`decoupling.plants.RigidBodyModel`.
    ValueError
        If ``spring_bottom_z`` is not finite, is not below the spring top
        ends, or ``ax`` is not a 3-D axes.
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
    floor : float
        Values below ``floor`` (perfect decoupling, round-off) are drawn in
        the lowest colour; the colour bar says so.
    points : dict of str -> (la, ha), optional
        Geometries to mark [m]; default the report's nominal, "moved
        actuators" (section 1.11) and combined-decoupling (1.12.3) points.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    from . import sweep

    floor = float(floor)
    if not floor > 0:
        raise ValueError(f"floor must be > 0, got {floor}")
    if points is None:
        points = {"nominal (1.2)": sweep.NOMINAL,
                  "moved actuators (1.11)": sweep.MOVED,
                  "combined decoupling (1.12.3)": sweep.COMBINED}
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
        From :func:`decoupling.sweep.geometry_detail`.
    pmap : decoupling.sweep.PlacementMap, optional
        If given, a third panel shows its SVD Gershgorin map with the
        geometry marked.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
    from matplotlib.patches import Rectangle

    from . import plants

    ncol = 3 if pmap is not None else 2
    if fig is None:
        fig = plt.figure(figsize=(3.6 * ncol + 1, 3.8))
    axes = fig.subplots(1, ncol, gridspec_kw={"width_ratios": [1, 1.6] +
                                              ([1.3] if pmap is not None else [])})
    p = plants.gravimeter_parameters(la=detail["la"], ha=detail["ha"])
    model = plants.gravimeter_model(la=detail["la"], ha=detail["ha"])
    b, s = model.actuator_points, model.actuator_dirs
    ax = axes[0]
    ax.add_patch(Rectangle((-p["l"] / 2, -p["h"] / 2), p["l"], p["h"],
                           fc="0.9", ec="k", lw=1))
    manipulator_2d(b, a=b - p["deq"] * s, frames={"{M}": [0.0, 0.0]}, ax=ax)
    sp = model.sensor_points
    ax.plot(sp[:, 0], sp[:, 1], "^", color="k", ms=7, label="accelerometers")
    ax.legend(loc="upper center", fontsize=6, ncol=2)
    ax.set_aspect("equal")
    ax.set_xlim(-p["l"] / 2 - p["deq"] - 0.15, max(p["l"] / 2, detail["la"]) + 0.15)
    ax.set_ylim(-p["h"] / 2 - p["deq"] - 0.15, p["h"] / 2 + 0.6)
    ax.set_title(f"$l_a$ = {detail['la']:.3g} m, $h_a$ = {detail['ha']:.3g} m",
                 fontsize=8)
    ax.set_xlabel(LABELS["x"])
    ax.set_ylabel(LABELS["y"])
    gershgorin(detail["f"], detail["radii"], ax=axes[1], ylim=(1e-6, 1e3))
    axes[1].set_title("RGA-number at {:g} Hz: Jacobian {:.2g}, SVD {:.2g}".format(
        detail["fc"], detail["rga_number"]["Jacobian"],
        detail["rga_number"]["SVD"]), fontsize=8)
    if pmap is not None:
        ax = axes[2]
        Z = np.ma.maximum(pmap.gershgorin_svd, 1e-6)
        mesh = ax.pcolormesh(pmap.la, pmap.ha, Z, norm=LogNorm(), shading="nearest",
                             rasterized=True)
        fig.colorbar(mesh, ax=ax, label="max Gershgorin radius [-]")
        ax.plot(detail["la"], detail["ha"], "*", color="C3", mec="w", ms=11)
        ax.set_title("SVD: max Gershgorin radius", fontsize=8)
        ax.set_xlabel(r"$l_a$ [m]")
        ax.set_ylabel(r"$h_a$ [m]")
        ax.grid(False)
    fig.tight_layout()
    return fig
