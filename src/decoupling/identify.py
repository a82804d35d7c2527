"""Frequency responses measured from time records.

:func:`frf` turns the records of a multi-input identification (every input
excited at once by uncorrelated noise, every output measured) into the H1
estimate of the plant's frequency response, a
:class:`control.FrequencyResponseData` in rad/s, and the multiple coherence
of each output.
"""
from __future__ import annotations

import numpy as np

from ._validate import as_array, as_int, as_names, as_positive

__all__ = ["frf"]

#: Segment length when ``nperseg`` is not given (scipy.signal.csd's default).
DEFAULT_NPERSEG = 256

#: ``S_uu`` counts as singular at a frequency where the smallest eigenvalue of
#: the inputs' coherence matrix ``D S_uu D`` (``D = diag(S_uu)^-1/2``, ones on
#: its diagonal, eigenvalues between 0 and m) is at most this.
SINGULAR_TOL = 1e-10

#: An input has no power at a frequency where its auto-spectrum is at most
#: this fraction of its largest value over frequency (240 dB below: the level
#: of rounding errors, not of a real excitation).
NO_POWER_TOL = 1e-24

#: Segments of at most this many samples x channels are transformed at once
#: (bounds the memory of long records; about 32 MB of float64).
_BLOCK = 1 << 22


def _records(x, name: str) -> np.ndarray:
    """``x`` as a finite real (T, channels) float array, with clear errors."""
    if isinstance(x, (str, bytes)) or x is None:
        raise TypeError(f"{name} must be a numeric array of time records, "
                        f"got {type(x).__name__}")
    arr = np.asarray(x) if not isinstance(x, np.ndarray) else x
    if np.iscomplexobj(arr):
        raise TypeError(f"{name} must be real time records, got complex "
                        "values")
    arr = as_array(arr, name, ndim=(1, 2), finite=False)
    if arr.ndim == 1:
        arr = arr[:, None]
    T, c = arr.shape
    if T < c:
        raise ValueError(
            f"{name} has shape {arr.shape}: fewer samples (rows) than "
            f"channels (columns). Time runs along axis 0, shape (T, "
            f"channels); pass {name}.T if the records are (channels, T), as "
            "python-control's forced_response returns them")
    bad = ~np.isfinite(arr)
    if bad.any():
        k, j = (int(v) for v in np.argwhere(bad)[0])
        raise ValueError(
            f"{name} contains {int(bad.sum())} NaN or inf value(s), the first "
            f"at sample {k}, channel {j}: remove or fill the gaps (dropouts) "
            "before estimating a frequency response")
    return arr


def _window(window, nperseg, T: int):
    """The window weights and the segment length."""
    from scipy.signal import get_window

    if isinstance(window, (str, tuple)):
        if nperseg is None:
            nperseg = min(DEFAULT_NPERSEG, T)
        nperseg = as_int(nperseg, "nperseg", minimum=2)
        try:
            win = get_window(window, nperseg)
        except (ValueError, TypeError) as exc:
            raise ValueError(f"window={window!r} is not a window that "
                             f"scipy.signal.get_window knows ({exc})") from None
        return np.asarray(win, dtype=float), nperseg
    if window is None or np.ndim(window) == 0:
        raise TypeError("window must be a window name (str), a (name, "
                        "parameter) tuple or a 1-D array of nperseg weights, "
                        f"got {type(window).__name__}")
    win = as_array(window, "window", ndim=1)
    if nperseg is None:
        nperseg = win.size
    nperseg = as_int(nperseg, "nperseg", minimum=2)
    if win.size != nperseg:
        raise ValueError(f"window has {win.size} weights but nperseg is "
                         f"{nperseg}: give one weight per sample of a segment")
    if not np.any(win):
        raise ValueError("window must not be all zeros")
    return win, nperseg


def _ranges(f: np.ndarray, mask: np.ndarray) -> str:
    """The frequencies where ``mask`` holds, as ranges in Hz."""
    idx = np.flatnonzero(mask)
    runs = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
    parts = [f"{f[r[0]]:.4g} Hz" if r.size == 1 else
             f"{f[r[0]]:.4g}-{f[r[-1]]:.4g} Hz" for r in runs[:3]]
    if len(runs) > 3:
        parts.append(f"{len(runs) - 3} more range(s)")
    return ", ".join(parts)


def _spectra(x: np.ndarray, m: int, win: np.ndarray, nperseg: int):
    """Welch sums ``sum_k X_a conj(X_b)`` over the segments.

    Segments of ``nperseg`` samples overlapping by ``nperseg // 2``, each
    detrended (mean removed) and windowed, as scipy.signal.csd. Returns
    ``A`` (F, c, m) with ``A[f, a, j] = sum_k X_a conj(X_j)`` for every
    channel ``a`` and input ``j``, and ``P`` (F, c), the auto-spectra sums
    ``sum_k |X_a|^2``. The density scaling and the one-sided doubling are
    left out: they are the same for every entry at a frequency and cancel
    in the estimate and the coherence.
    """
    T, c = x.shape
    step = nperseg - nperseg // 2
    K = (T - nperseg) // step + 1
    seg = np.lib.stride_tricks.sliding_window_view(x, nperseg, axis=0)[::step]
    F = nperseg // 2 + 1
    A = np.zeros((F, c, m), dtype=complex)
    P = np.zeros((F, c))
    B = max(1, _BLOCK // (nperseg * c))
    for k0 in range(0, K, B):
        s = seg[k0:k0 + B]                        # (b, c, nperseg), a view
        s = (s - s.mean(axis=-1, keepdims=True)) * win
        X = np.fft.rfft(s, axis=-1).transpose(2, 1, 0)   # (F, c, b)
        A += X @ X[:, :m, :].conj().transpose(0, 2, 1)
        P += (X.real ** 2 + X.imag ** 2).sum(axis=-1)
    return A, P


def frf(u, y, fs, *, nperseg=None, window="hann", inputs=None, outputs=None):
    """H1 estimate of a MIMO frequency response from time records.

    Welch's method (as :func:`scipy.signal.csd`) gives, at each frequency,
    the cross-spectral matrices ``S_uu`` (m, m) and ``S_yu`` (p, m), with
    ``S_ab = E[a b^H]``; the estimate is ``G = S_yu S_uu^-1``, one batched
    solve for all frequencies. The multiple coherence of output ``i`` is
    ``gamma_i^2 = S_yu,i S_uu^-1 S_uy,i / S_yy,ii`` (``S_yu,i``: row ``i``
    of ``S_yu``), the fraction of the output's power that is linearly
    explained by all the inputs together.

    Parameters
    ----------
    u : array_like, shape (T, m) or (T,)
        Input records [any units], time along axis 0, one column per input,
        sampled at ``fs``. A 1-D array is one input.
    y : array_like, shape (T, p) or (T,)
        Output records [any units], same samples as ``u``. A 1-D array is
        one output.
    fs : float
        Sampling frequency [Hz].
    nperseg : int, optional
        Samples per segment (``>= 2``). Default: the length of ``window``
        if it is an array, else ``min(256, T)`` (scipy's default). Segments
        overlap by ``nperseg // 2`` samples.
    window : str, tuple or array_like, optional
        Window of each segment: a name or ``(name, parameter)`` tuple for
        :func:`scipy.signal.get_window` (``"hann"``, ``"boxcar"``,
        ``("tukey", 0.25)``, ...), or ``nperseg`` weights.
    inputs, outputs : list of str, optional
        Names of the m inputs and the p outputs, given to ``G`` (e.g. the
        plant's ``input_labels`` and ``output_labels``, so that the estimate
        is indexed as the model). Default: python-control's ``u[j]`` and
        ``y[i]``.

    Returns
    -------
    G : control.FrequencyResponseData
        The estimate, p outputs x m inputs, at the ``N = nperseg // 2``
        frequencies ``omega = 2 pi f`` [rad/s] of the segments' DFT,
        ``f = k fs / nperseg`` for ``k = 1 .. N`` (DC is dropped: the mean
        of each segment is removed; for even ``nperseg`` the last one is
        the Nyquist frequency ``fs / 2``). Its ``frdata`` is python-control's
        ``(p, m, N)``.
    coherence : ndarray, float, shape (N, p)
        Multiple coherence ``gamma_i^2`` of each output at the frequencies
        of ``G``, between 0 and 1.

    Raises
    ------
    TypeError
        If ``u`` or ``y`` is not a real numeric array, ``fs`` is not a real
        number, ``nperseg`` is not an integer, ``window`` is neither a name,
        a tuple nor an array, or the names are not strings.
    ValueError
        If a record is not 1-D or 2-D, has fewer samples than channels (a
        record passed as (channels, T)), contains NaN or inf, or is
        constant (an input not excited, a dead sensor); if ``u`` and ``y``
        have different lengths; if ``fs`` is not positive; if ``nperseg``
        is below 2 or above the number of samples, or gives no more
        segments than there are inputs; if the window is unknown, all
        zeros or not ``nperseg`` long; if the names are not m and p distinct
        names; if the gains overflow (outputs over 1e308 times the inputs); if
        ``S_uu`` is singular at some frequency (inputs correlated there, or
        an input without power there: a missing excitation), the message
        giving the frequencies [Hz] and the inputs.

    See Also
    --------
    scipy.signal.csd : the cross spectra.

    Notes
    -----
    *Noise.* With noise ``n`` on the measured outputs, uncorrelated with the
    inputs, ``S_yu`` is unchanged on average, so H1 is unbiased (its
    variance falls as the number of segments grows) and the coherence falls
    to ``gamma^2 = S_yy,clean / (S_yy,clean + S_nn)``. Noise on the measured
    inputs is not removed by averaging: it adds to ``S_uu`` and biases the
    estimate (for one input, towards zero by the factor
    ``S_uu / (S_uu + S_nn)``); excite through a reference signal measured
    without noise where it matters.

    *Segment length.* A record of T samples gives ``K ~ 2 T / nperseg``
    segments. A longer ``nperseg`` resolves finer frequencies
    (``fs / nperseg`` [Hz] apart) and cuts the leakage bias at lightly
    damped resonances (a segment should last many times the decay time
    ``1 / (zeta omega_n)``), but leaves fewer segments to average, so a
    larger variance; a shorter one the other way round. The coherence is
    biased upwards when K is small (it is exactly 1 with K = m segments,
    hence ``K > m`` is required); aim for K of tens at least.

    *Windows.* The default Hann window lowers the leakage of the
    periodogram at the cost of a wider main lobe; ``"boxcar"`` (no window)
    suits periodic excitations with an integer number of periods per
    segment. The estimate does not depend on the window's scaling. Each
    segment's mean is removed before windowing (scipy's
    ``detrend="constant"``); with a Hann window this also touches the first
    frequency, which shares the window's main lobe with DC.

    The inputs should be excited together by uncorrelated broadband signals
    (e.g. independent white noise): ``S_uu`` must be invertible at every
    frequency. It counts as singular where the smallest eigenvalue of the
    inputs' coherence matrix ``D S_uu D``, ``D = diag(S_uu)^-1/2``, is at
    most :data:`SINGULAR_TOL`, or where an input's auto-spectrum is at most
    :data:`NO_POWER_TOL` of its peak.

    Examples
    --------
    A two-tap filter ``y[k] = u[k] + u[k-1] / 2`` sampled at 100 Hz:

    >>> import numpy as np
    >>> from decoupling import identify
    >>> rng = np.random.default_rng(0)
    >>> u = rng.standard_normal(20_000)
    >>> y = u.copy()
    >>> y[1:] += 0.5 * u[:-1]
    >>> G, coh = identify.frf(u, y, fs=100.0)
    >>> G.ninputs, G.noutputs, coh.shape
    (1, 1, (128, 1))
    >>> exact = 1 + 0.5 * np.exp(-1j * G.omega / 100.0)
    >>> float(np.abs(G.frdata[0, 0] - exact).max()) < 1e-2
    True
    >>> float(coh.min()) > 0.99
    True
    """
    import control as ct

    u = _records(u, "u")
    y = _records(y, "y")
    if u.shape[0] != y.shape[0]:
        raise ValueError(f"u and y must have the same number of samples "
                         f"(rows), got {u.shape[0]} and {y.shape[0]}")
    fs = as_positive(fs, "fs")
    T, m = u.shape
    p = y.shape[1]
    inputs = as_names(inputs, m, "inputs")
    outputs = as_names(outputs, p, "outputs")
    for arg, names in (("inputs", inputs), ("outputs", outputs)):
        if names is not None and len(set(names)) < len(names):
            dup = sorted({v for v in names if names.count(v) > 1})
            raise ValueError(f"{arg} must be distinct names, got {dup} more "
                             "than once")
    win, nperseg = _window(window, nperseg, T)
    if nperseg > T:
        raise ValueError(f"the records have {T} samples, fewer than "
                         f"nperseg={nperseg}: give a smaller nperseg or "
                         "longer records")
    step = nperseg - nperseg // 2
    K = (T - nperseg) // step + 1
    if K <= m:
        raise ValueError(
            f"nperseg={nperseg} cuts the {T} samples into {K} segment(s) "
            f"(overlap {nperseg // 2}), not more than the {m} input(s): the "
            f"estimate needs more than m segments to average (aim for tens "
            f"at least); give a smaller nperseg or longer records")

    # each channel scaled by its largest magnitude: no overflow of the
    # products, and the units drop out of the checks below
    x = np.concatenate([u, y], axis=1)
    scale = np.abs(x).max(axis=0)
    const = np.ptp(x, axis=0) == 0
    if const.any():
        a = int(np.flatnonzero(const)[0])
        name, j, what = (("u", a, "input") if a < m else ("y", a - m, "output"))
        label = ((inputs[j] if inputs else f"u[{j}]") if a < m
                 else (outputs[j] if outputs else f"y[{j}]"))
        hint = ("is not excited (missing excitation): the H1 estimate "
                "needs every input excited" if a < m else
                "carries no signal (a dead sensor?)")
        raise ValueError(f"{name}[:, {j}] is constant: {what} {label!r} "
                         f"{hint}")
    x = x / scale
    A, P = _spectra(x, m, win, nperseg)
    A, P = A[1:], P[1:]                               # drop DC
    f = np.arange(1, nperseg // 2 + 1) * (fs / nperseg)
    Suu, Syu, Pu, Py = A[:, :m], A[:, m:], P[:, :m], P[:, m:]

    # singular S_uu: an input without power, or dependent inputs
    names_u = inputs or [f"u[{j}]" for j in range(m)]
    nopow = Pu <= NO_POWER_TOL * Pu.max(axis=0)
    if nopow.any():
        j = int(np.flatnonzero(nopow.any(axis=0))[0])
        raise ValueError(
            f"S_uu is singular: input {names_u[j]!r} has no power at "
            f"{int(nopow[:, j].sum())} of {f.size} frequencies "
            f"({_ranges(f, nopow[:, j])}), a missing excitation there; the "
            "H1 estimate needs every input excited at every frequency")
    d = 1.0 / np.sqrt(Pu)
    R = Suu * d[:, :, None] * d[:, None, :]
    lam, vec = np.linalg.eigh(R)
    sing = lam[:, 0] <= SINGULAR_TOL
    if sing.any():
        k = int(np.argmin(lam[:, 0]))
        v = np.abs(vec[k, :, 0])
        dep = [names_u[j] for j in np.flatnonzero(v > 0.1 * v.max())]
        raise ValueError(
            f"S_uu is singular at {int(sing.sum())} of {f.size} frequencies "
            f"({_ranges(f, sing)}): the inputs {dep} are linearly dependent "
            f"there (smallest eigenvalue of their coherence matrix "
            f"{max(lam[k, 0], 0.0):.2g} at {f[k]:.4g} Hz; correlated inputs, "
            "e.g. one signal sent to several actuators); the H1 estimate needs "
            "uncorrelated excitation of the inputs")

    # G^T = S_uu^-T S_yu^T, batched over frequency
    Gs = np.linalg.solve(Suu.transpose(0, 2, 1),
                         Syu.transpose(0, 2, 1)).transpose(0, 2, 1)
    num = np.einsum("fij,fij->fi", Gs, Syu.conj()).real
    with np.errstate(invalid="ignore", divide="ignore"):
        coh = np.where(Py > 0, num / np.where(Py > 0, Py, 1.0), 0.0)
    coh = np.clip(coh, 0.0, 1.0)
    with np.errstate(over="ignore", invalid="ignore"):
        H = Gs * (scale[m:][None, :, None] / scale[:m][None, None, :])
    if not np.all(np.isfinite(H)):
        raise ValueError("the estimate overflows: the outputs are over 1e308 "
                         "times the inputs; rescale the records (change "
                         "their units)")
    kw = {}
    if inputs is not None:
        kw["inputs"] = inputs
    if outputs is not None:
        kw["outputs"] = outputs
    G = ct.frd(np.moveaxis(H, 0, -1), 2 * np.pi * f, **kw)
    return G, coh
