"""Measured plants: python-control's ``FrequencyResponseData`` (FRD).

An FRD holds a plant's response at measured angular frequencies
``G.omega`` [rad/s] only. The package accepts one wherever it accepts a
plant; these helpers read, check, evaluate and build FRDs.

Evaluation between measured frequencies
---------------------------------------
At a measured frequency (within a relative ``1e-9``, :data:`SNAP_RTOL`)
the measured value is returned as it is. Between two measured frequencies
the response is interpolated, entry by entry, by the cubic through the
four nearest measured points (two on each side where there are; the
abscissa is ``log(omega)``, or ``omega`` when a window holds 0 rad/s), but
only where the data are smooth there: the cubic must agree with the
quadratic through the three points nearest to the frequency to within
:data:`SMOOTH_RTOL` (``1e-3``) of the largest entry of the two bracketing
measurements. The difference between the two is an estimate of the
quadratic's interpolation error, so the cubic is accurate to better than
that. Elsewhere, for instance across a lightly damped resonance sampled a
few points per half-power bandwidth, a :class:`ValueError` names the
measured frequencies around the requested one. An FRD is never
extrapolated beyond its first or last frequency.
"""
from __future__ import annotations

import sys

import numpy as np

from ._validate import _check_frd as check
from ._validate import as_frequencies

__all__ = ["is_frd", "check", "data", "response", "make", "SNAP_RTOL",
           "SMOOTH_RTOL"]

#: Relative distance [-] within which a frequency counts as a measured one.
SNAP_RTOL = 1e-9

#: Largest estimated interpolation error, relative to the largest entry of
#: the two bracketing measurements, for which the data count as smooth.
SMOOTH_RTOL = 1e-3


def is_frd(G) -> bool:
    """True if ``G`` is a :class:`control.FrequencyResponseData`.

    Cheap: it does not import python-control (an FRD cannot exist unless
    python-control is imported already).
    """
    ct = sys.modules.get("control")
    return ct is not None and isinstance(G, ct.FrequencyResponseData)


def data(G, name: str = "G"):
    """Frequencies and response of an FRD, frequency first.

    Returns
    -------
    omega : ndarray, shape (N,)
        Measured angular frequencies [rad/s], in ``G.omega``'s order.
    H : ndarray, complex, shape (N, p, m)
    """
    check(G, name)
    return (np.array(G.omega, dtype=float),
            np.moveaxis(np.asarray(G.frdata, dtype=complex), -1, 0).copy())


def make(H, omega, *, inputs=None, outputs=None, dt=0, name=None):
    """Build an FRD from a response ``(N, p, m)`` at ``omega`` [rad/s]."""
    import control as ct

    H = np.asarray(H, dtype=complex)
    kw = {} if name is None else {"name": name}
    if inputs is not None:
        kw["inputs"] = list(inputs)
    if outputs is not None:
        kw["outputs"] = list(outputs)
    return ct.FrequencyResponseData(np.moveaxis(H, 0, -1),
                                    np.asarray(omega, dtype=float), dt=dt, **kw)


def _lagrange(X, x):
    """Lagrange weights (M, k) of the nodes X (M, k) at the points x (M,)."""
    k = X.shape[1]
    W = np.ones_like(X)
    for j in range(k):
        for i in range(k):
            if i != j:
                W[:, j] *= (x - X[:, i]) / (X[:, j] - X[:, i])
    return W


def response(G, omega, name: str = "G") -> np.ndarray:
    """Response of an FRD at ``omega`` [rad/s], shape (N, p, m).

    Measured values at measured frequencies, smooth interpolation between
    them (see the module notes).

    Raises
    ------
    ValueError
        If a frequency lies outside the measured range, or between two
        measured frequencies where the data are not smooth enough to
        interpolate (the message names those frequencies).
    """
    w = as_frequencies(omega)
    wm, Hm = data(G, name)
    order = np.argsort(wm, kind="stable")
    ws, Hs = wm[order], Hm[order]
    N = ws.size
    j = np.clip(np.searchsorted(ws, w), 0, N - 1)
    jl = np.clip(j - 1, 0, N - 1)
    near = np.where(np.abs(ws[jl] - w) < np.abs(ws[j] - w), jl, j)
    snap = np.abs(ws[near] - w) <= SNAP_RTOL * ws[near]
    snap |= ws[near] == w
    out = np.empty((w.size,) + Hs.shape[1:], dtype=complex)
    out[snap] = Hs[near[snap]]
    todo = np.flatnonzero(~snap)
    if todo.size == 0:
        return out
    wt = w[todo]
    outside = (wt < ws[0]) | (wt > ws[-1])
    if np.any(outside):
        raise ValueError(f"omega = {wt[outside][0]:.6g} rad/s is outside the "
                         f"measured frequencies of {name} ({ws[0]:.6g} to "
                         f"{ws[-1]:.6g} rad/s): an FRD is not extrapolated")
    k = np.searchsorted(ws, wt)                 # ws[k-1] < wt < ws[k]
    if N < 3:
        raise ValueError(f"omega = {wt[0]:.6g} rad/s lies between the measured "
                         f"frequencies {ws[k[0] - 1]:.6g} and {ws[k[0]]:.6g} "
                         f"rad/s of {name}, which has too few points ({N}) to "
                         "interpolate: evaluate at a measured frequency")
    npts = min(4, N)
    start = np.clip(k - npts // 2, 0, N - npts)
    idx = start[:, None] + np.arange(npts)
    Xw = ws[idx]
    use_log = Xw[:, 0] > 0
    X = np.where(use_log[:, None], np.log(np.where(Xw > 0, Xw, 1.0)), Xw)
    x = np.where(use_log, np.log(wt), wt)
    Wfull = _lagrange(X, x)
    # the lower-degree interpolant drops the node farthest from x
    far = np.where(np.abs(x - X[:, 0]) > np.abs(x - X[:, -1]), 0, npts - 1)
    keep = np.ones_like(X, dtype=bool)
    keep[np.arange(x.size), far] = False
    Xk = X[keep].reshape(x.size, npts - 1)
    Wlow = np.zeros_like(X)
    Wlow[keep] = _lagrange(Xk, x).ravel()
    Hwin = Hs[idx]                                      # (M, npts, p, m)
    val = np.einsum("kj,kjpm->kpm", Wfull, Hwin)
    err = np.abs(np.einsum("kj,kjpm->kpm", Wfull - Wlow, Hwin)).max(axis=(1, 2))
    scale = np.maximum(np.abs(Hs[k - 1]).max(axis=(1, 2)),
                       np.abs(Hs[k]).max(axis=(1, 2)))
    rough = ~(err <= SMOOTH_RTOL * scale)
    if np.any(rough):
        i = int(np.argmax(rough))
        rel = err[i] / scale[i] if scale[i] > 0 else np.inf
        raise ValueError(
            f"{name} is not smooth enough to interpolate at omega = "
            f"{wt[i]:.6g} rad/s, between the measured frequencies "
            f"{ws[k[i] - 1]:.6g} and {ws[k[i]]:.6g} rad/s (estimated "
            f"interpolation error {rel:.2g} of the largest entry, limit "
            f"{SMOOTH_RTOL:g}): use a measured frequency or measure more "
            "densely there")
    out[todo] = val
    return out
