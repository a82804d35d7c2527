"""Measures of diagonal dominance, vectorised over frequency.

All functions take frequency responses of shape ``(..., n, n)`` (for
instance ``(N, n, n)`` from :func:`decoupling.freqresp`) and work on the last
two axes.
"""
from __future__ import annotations

import numpy as np

from ._validate import as_square

__all__ = ["gershgorin_radii", "rga", "rga_number"]


def _where(mask):
    idx = np.argwhere(mask)
    return tuple(int(v) for v in idx[0]) if idx.size else ()


def gershgorin_radii(H) -> np.ndarray:
    """Gershgorin radii of each row, relative to the diagonal element.

    ``zeta_i = sum_{j != i} |H_ij| / |H_ii|`` (report, section 1.6): below 1,
    row ``i`` is diagonally dominant.

    Parameters
    ----------
    H : array_like, shape (..., n, n)
        Square matrices (real or complex).

    Returns
    -------
    ndarray, float, shape (..., n)

    Raises
    ------
    ValueError
        If ``H`` is not square, has NaN/inf, or a diagonal element is zero
        (the message gives its index, e.g. the frequency).
    TypeError
        If ``H`` is not numeric.
    """
    H = as_square(H, "H")
    A = np.abs(H)
    diag = np.diagonal(A, axis1=-2, axis2=-1)
    if np.any(diag == 0):
        raise ValueError(f"H has a zero diagonal element at index "
                         f"{_where(diag == 0)} (leading axes, then row): the "
                         "Gershgorin radius is undefined there")
    # divide first: no overflow of the row sums for huge entries
    n = A.shape[-1]
    with np.errstate(over="ignore", invalid="ignore"):
        R = A / diag[..., :, None]
        R[..., np.arange(n), np.arange(n)] = 0.0
        z = R.sum(axis=-1)
    if not np.all(np.isfinite(z)):
        raise ValueError(f"the Gershgorin radius of H overflows at index "
                         f"{_where(~np.isfinite(z))}: off-diagonal terms over "
                         "1e308 times the diagonal one")
    return z


def rga(H) -> np.ndarray:
    """Relative gain array ``Lambda = H * (H^-1)^T`` (element-wise product).

    Parameters
    ----------
    H : array_like, shape (..., n, n)

    Returns
    -------
    ndarray, complex (or float for real ``H``), shape (..., n, n)
        Its rows and columns each sum to 1.

    Raises
    ------
    ValueError
        If ``H`` is not square, has NaN/inf, or is singular (Frobenius
        condition number ``||H||_F ||H^-1||_F > 1e14``, from the inverse
        that the RGA needs anyway) at some index, which the message names.
    TypeError
        If ``H`` is not numeric.
    """
    H = as_square(H, "H")
    with np.errstate(all="ignore"):
        try:
            Hinv = np.linalg.inv(H)
        except np.linalg.LinAlgError:          # exactly singular somewhere
            Hinv = None
        if Hinv is None:
            cond = np.linalg.cond(H)
        else:                                   # Frobenius condition number
            cond = (np.linalg.norm(H, axis=(-2, -1))
                    * np.linalg.norm(Hinv, axis=(-2, -1)))
    bad = ~np.isfinite(cond) | (cond > 1e14)
    if np.any(bad):
        where = _where(bad) if H.ndim > 2 else "(single matrix)"
        raise ValueError(f"H is singular at index {where}: the RGA is undefined")
    return H * np.swapaxes(Hinv, -1, -2)


def rga_number(H) -> np.ndarray:
    """RGA-number ``sum_ij |Lambda_ij - I_ij|`` (report, eq. 1.6).

    Parameters
    ----------
    H : array_like, shape (..., n, n)

    Returns
    -------
    ndarray, float, shape (...)
        0 for a diagonal matrix.

    Raises
    ------
    ValueError, TypeError
        As :func:`rga`.
    """
    L = rga(H)
    n = L.shape[-1]
    return np.abs(L - np.eye(n)).sum(axis=(-2, -1))
