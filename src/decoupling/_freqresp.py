"""Frequency responses of MIMO state-space plants, frequency axis first.

Shapes
------
Every frequency response in this package is a complex array of shape
``(N, p, m)``: ``N`` frequencies, ``p`` outputs, ``m`` inputs. That is
python-control's ``(p, m, N)`` with the frequency axis moved to the front
(``np.moveaxis(resp.complex, -1, 0)``), so that numpy's batched linear
algebra (``np.linalg.inv``, ``svd``, ``@``) applies over frequency.
"""
from __future__ import annotations

import numpy as np

from ._validate import as_frequencies, as_statespace

__all__ = ["freqresp", "evalfr"]


def freqresp(G, omega) -> np.ndarray:
    """Frequency response ``G(j omega)`` of a continuous-time system.

    Parameters
    ----------
    G : control.StateSpace or control.TransferFunction
        Continuous-time LTI system with ``p`` outputs and ``m`` inputs.
    omega : float or array_like, shape (N,)
        Angular frequencies [rad/s], >= 0 (multiply Hz by ``2*pi``).

    Returns
    -------
    H : ndarray, complex, shape (N, p, m)
        ``H[k] = C (j omega_k I - A)^{-1} B + D``.

    Raises
    ------
    TypeError
        If ``G`` is not an LTI system, or ``omega`` is complex.
    ValueError
        If ``omega`` is empty, negative or not finite, if ``G`` is discrete
        time, or if ``j omega`` is a pole of ``G``.

    Notes
    -----
    Evaluated as one batched linear solve over all frequencies.

    Examples
    --------
    >>> import control as ct
    >>> freqresp(ct.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]), [0.0]).shape
    (1, 1, 1)
    """
    G = as_statespace(G)
    w = as_frequencies(omega)
    A, B, C, D = (np.asarray(G.A, float), np.asarray(G.B, float),
                  np.asarray(G.C, float), np.asarray(G.D, float))
    n = A.shape[0]
    if n == 0:
        return np.broadcast_to(D.astype(complex), (w.size,) + D.shape).copy()
    Z = 1j * w[:, None, None] * np.eye(n)[None] - A[None]
    try:
        X = np.linalg.solve(Z, np.broadcast_to(B.astype(complex), (w.size,) + B.shape))
    except np.linalg.LinAlgError:
        raise ValueError("omega hits a pole of G on the imaginary axis "
                         "(j omega I - A is singular)") from None
    H = C[None] @ X + D[None]
    if not np.all(np.isfinite(H)):
        raise ValueError("omega hits a pole of G on the imaginary axis")
    return H


def evalfr(G, omega: float) -> np.ndarray:
    """``G(j omega)`` at one angular frequency [rad/s], shape (p, m)."""
    return freqresp(G, omega)[0]
