"""Frequency responses of MIMO state-space plants, frequency axis first.

Shapes
------
Every frequency response in this package is a complex array of shape
``(N, p, m)``: ``N`` frequencies, ``p`` outputs, ``m`` inputs. That is
python-control's ``(p, m, N)`` with the frequency axis moved to the front
(``np.moveaxis(resp.complex, -1, 0)``), so that numpy's batched linear
algebra (``np.linalg.inv``, ``svd``, ``@``) applies over frequency.

Algorithms
----------
python-control evaluates ``C (sI - A)^{-1} B + D`` one frequency at a time
(SLICOT's TB05AD: a Hessenberg form once, then one ``O(n^2 m)`` solve per
frequency, each a Python call). :func:`freqresp` factors ``A`` once per call
and then does the work for all frequencies at once:

``"modal"``
    ``A = T diag(lambda) T^{-1}``, so that
    ``G(jw) = sum_k (C t_k)(s_k B) / (jw - lambda_k) + D``: one complex
    matrix product ``R @ W`` with ``R[i, k] = 1 / (j w_i - lambda_k)``,
    shape (N, n), and ``W[k] = (C t_k) outer (s_k B)``, shape (n, p m).
    Cost ``O(N n p m)``, a single BLAS call per block of frequencies.
``"schur"``
    ``A = Z T Z^H`` (complex Schur form, ``Z`` unitary, ``T`` upper
    triangular), then the triangular systems ``(jw I - T) X = Z^H B`` are
    solved for all frequencies at once by blocked back substitution (the
    off-diagonal blocks are matrix products over all frequencies).
    Cost ``O(N n^2 m)``, like TB05AD, but backward stable without any
    condition on the eigenvectors (``Z`` is unitary): exact also for
    defective ``A`` (Jordan blocks).

``"auto"`` (the default) takes the modal path when it is as accurate as a
direct solve, and the Schur path otherwise. The modal result carries an
error of about ``eps * cond(T)`` relative to the size of its terms, so the
decision is made on the eigenvector matrix: the columns of ``T`` are unit
vectors (LAPACK's ``geev``), and the modal path is used only if its
1-norm condition number, estimated from the LU factors that also give
``T^{-1} B`` (LAPACK ``gecon``, ``O(n^2)``), is ``cond_1(T) <= 1e4``
(:data:`MODAL_COND_LIMIT`; error
about ``1e4 eps = 2e-12``, far below the ``1e-9`` target). This one test
also catches repeated and defective eigenvalues: a Jordan block of size
``k >= 2`` gives computed eigenvectors that are parallel to about
``eps^(1/k)`` (``cond(T) >~ 1/sqrt(eps) = 7e7``), and two eigenvalues
``2 delta`` apart with nearly parallel eigenvectors give
``cond(T) ~ 1/delta`` (a ``2x2`` block ``[[a, 1], [delta^2, a]]``); both
take the exact Schur path. Repeated eigenvalues with a full set of well
separated eigenvectors (a symmetric plant's twin modes) keep the fast path.
A non-finite ``T`` also selects the Schur path.
"""
from __future__ import annotations

import numpy as np

from . import _frd
from ._validate import as_frequencies, as_statespace

__all__ = ["freqresp", "evalfr", "MODAL_COND_LIMIT", "lightly_damped_system"]

#: Largest condition number of the (unit-column) eigenvector matrix for which
#: ``method="auto"`` uses the modal path.
MODAL_COND_LIMIT = 1e4

#: Target number of complex entries of the work arrays per block of
#: frequencies (64 MiB).
_BLOCK_ENTRIES = 1 << 22

#: Entries of ``1 / (j w - lambda)`` computed per block (cache sized).
_MODAL_BLOCK = 1 << 14

_METHODS = ("auto", "modal", "schur")


def freqresp(G, omega, *, method: str = "auto") -> np.ndarray:
    """Frequency response ``G(j omega)`` of a continuous-time system.

    Parameters
    ----------
    G : control.StateSpace or control.TransferFunction
        Continuous-time LTI system with ``p`` outputs and ``m`` inputs.
    omega : float or array_like, shape (N,)
        Angular frequencies [rad/s], >= 0 (multiply Hz by ``2*pi``).
    method : {"auto", "modal", "schur"}
        Algorithm (see the module notes). ``"auto"`` uses the eigenvector
        (modal) form when its eigenvector matrix has ``cond(T) <=``
        :data:`MODAL_COND_LIMIT` and the exact Schur form otherwise.

    Returns
    -------
    H : ndarray, complex, shape (N, p, m)
        ``H[k] = C (j omega_k I - A)^{-1} B + D``; python-control's
        ``(p, m, N)`` with the frequency axis first.

    Raises
    ------
    TypeError
        If ``G`` is not an LTI system, or ``omega`` is complex.
    ValueError
        If ``omega`` is empty, negative or not finite, if ``G`` is discrete
        time, if ``method`` is unknown, or if ``j omega`` is a pole of ``G``
        (an eigenvalue of ``A`` within ``100 eps ||A||`` of ``j omega``).

    Notes
    -----
    Against ``control.frequency_response`` (SLICOT TB05AD) the two agree to
    ``max|error| / max|G| < 1e-9`` on the book's plants, on dense
    lightly damped systems of 300 states and on defective ``A`` (tests in
    ``tests/test_freqresp.py``); ``benchmarks/bench_freqresp.py`` times
    both.

    Examples
    --------
    >>> import control as ct
    >>> freqresp(ct.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]), [0.0]).shape
    (1, 1, 1)
    """
    if _frd.is_frd(G):                     # measured data: see _frd.py
        return _frd.response(G, omega)
    G = as_statespace(G)
    w = as_frequencies(omega)
    if not isinstance(method, str) or method not in _METHODS:
        raise ValueError(f"method must be one of {_METHODS}, got {method!r}")
    A, B, C, D = (np.asarray(G.A, float), np.asarray(G.B, float),
                  np.asarray(G.C, float), np.asarray(G.D, float))
    n = A.shape[0]
    if n == 0:
        return np.broadcast_to(D.astype(complex), (w.size,) + D.shape).copy()
    H = None
    # huge omega: |j w - lambda|^2 overflows to inf and its terms to 0, the
    # right limit (D); anything non-finite left at the end is an error
    with np.errstate(over="ignore", invalid="ignore"):
        if method in ("auto", "modal"):
            lam, T = np.linalg.eig(A)
            lu = _factor(T)
            if method == "modal" or _cond_ok(T, lu):
                H = _modal(lam, T, lu, B, C, D, w, _pole_tol(A))
        if H is None:
            H = _schur(A, B, C, D, w)
    if not np.all(np.isfinite(H)):
        raise ValueError("G(j omega) overflows float64: omega or the matrices "
                         "of G are too large")
    return H


def evalfr(G, omega: float) -> np.ndarray:
    """``G(j omega)`` at one angular frequency [rad/s], shape (p, m).

    Parameters
    ----------
    G : control.StateSpace or control.TransferFunction
        Continuous-time LTI system with ``p`` outputs and ``m`` inputs.
    omega : float
        Angular frequency [rad/s], >= 0.

    Returns
    -------
    ndarray, complex, shape (p, m)

    Raises
    ------
    TypeError, ValueError
        As :func:`freqresp`; ``ValueError`` also if ``omega`` is not a
        single frequency.
    """
    if np.ndim(omega) != 0 and np.size(omega) != 1:
        raise ValueError(f"omega must be a single angular frequency [rad/s], "
                         f"got shape {np.shape(omega)}")
    return freqresp(G, omega)[0]


# ----------------------------------------------------------------------
def _factor(T):
    """LU factors of the eigenvector matrix (None if it is not finite)."""
    from scipy.linalg import lu_factor

    if not np.all(np.isfinite(T)):
        return None
    import warnings

    with warnings.catch_warnings():          # exactly singular T: rcond = 0
        warnings.simplefilter("ignore")
        return lu_factor(T, check_finite=False)


def _cond_ok(T, lu) -> bool:
    """True when ``cond_1(T) <= MODAL_COND_LIMIT`` (LAPACK ``zgecon``)."""
    from scipy.linalg.lapack import get_lapack_funcs

    if lu is None:
        return False
    gecon, = get_lapack_funcs(("gecon",), (lu[0],))
    rcond, info = gecon(lu[0], np.linalg.norm(T, 1), norm="1")
    return bool(info == 0 and rcond > 0 and 1.0 / rcond <= MODAL_COND_LIMIT)


def _modal_ok(T) -> bool:
    """True when the eigenvector matrix passes the modal-path test."""
    return _cond_ok(T, _factor(T))


def _pole_tol(A) -> float:
    return 100 * np.finfo(float).eps * max(np.linalg.norm(A, 1), 1.0)


def _pole_error():
    return ValueError("omega hits a pole of G on the imaginary axis "
                      "(j omega I - A is singular)")


def _block(N, per_frequency):
    """Number of frequencies per block so that work arrays stay small."""
    return int(max(1, min(N, _BLOCK_ENTRIES // max(per_frequency, 1))))


def _modal(lam, T, lu, B, C, D, w, tol):
    from scipy.linalg import lu_solve

    n, m = B.shape
    p = C.shape[0]
    if lu is None:
        raise ValueError("the eigenvectors of A are not finite: use "
                         "method='schur' (or 'auto')")
    Bt = lu_solve(lu, B.astype(complex), check_finite=False)  # T^-1 B, (n, m)
    Ct = C @ T                                               # (p, n)
    W = (Ct.T[:, :, None] * Bt[:, None, :]).reshape(n, p * m)
    H = np.empty((w.size, p * m), dtype=complex)
    Dr = D.reshape(1, p * m)
    # 1 / (j w - lambda) in real arithmetic, by cache-sized blocks
    a = -lam.real
    a2 = a * a
    step = max(16, _MODAL_BLOCK // n)
    R = np.empty((min(step, w.size), n), dtype=complex)
    for s in range(0, w.size, step):
        b = w[s:s + step, None] - lam.imag[None, :]          # (Nb, n)
        den = b * b
        den += a2                                            # |j w - lambda|^2
        if den.min() <= tol * tol:
            raise _pole_error()
        Rb = R[:b.shape[0]]
        np.divide(a, den, out=Rb.real)
        np.divide(b, den, out=Rb.imag)
        np.negative(Rb.imag, out=Rb.imag)
        Hb = H[s:s + step]
        np.matmul(Rb, W, out=Hb)
        Hb += Dr                                             # while in cache
    return H.reshape(w.size, p, m)


def _schur(A, B, C, D, w, nb: int = 48):
    from scipy.linalg import schur

    Tm, Z = schur(A, output="complex")                       # A = Z T Z^H
    n, m = B.shape
    p = C.shape[0]
    diag = np.diag(Tm).copy()
    if np.abs(1j * w[:, None] - diag[None, :]).min() <= _pole_tol(A):
        raise _pole_error()
    Bt = Z.conj().T @ B                                      # (n, m)
    Ct = C @ Z                                               # (p, n)
    H = np.empty((w.size, p, m), dtype=complex)
    step = _block(w.size, n * m)
    for s in range(0, w.size, step):
        jw = 1j * w[s:s + step]
        Nb = jw.size
        X = np.empty((n, Nb, m), dtype=complex)
        X2 = X.reshape(n, Nb * m)
        for e in range(n, 0, -nb):                           # block rows
            b0 = max(e - nb, 0)
            R = np.broadcast_to(Bt[b0:e, None, :], (e - b0, Nb, m)).copy()
            R2 = R.reshape(e - b0, Nb * m)
            if e < n:
                R2 += Tm[b0:e, e:] @ X2[e:]
            for k in range(e - 1, b0 - 1, -1):               # inside the block
                r = R[k - b0]
                if k + 1 < e:
                    r += (Tm[k, k + 1:e] @ X2[k + 1:e]).reshape(Nb, m)
                X[k] = r / (jw - diag[k])[:, None]
        H[s:s + Nb] = np.moveaxis((Ct @ X2).reshape(p, Nb, m), 0, 1)
    H += D[None]
    if not np.all(np.isfinite(H)):
        raise _pole_error()
    return H


def lightly_damped_system(n_states: int, p: int = 6, m: int = 6, *,
                          zeta: float = 0.005, f_min: float = 1.0,
                          f_max: float = 1e3, seed: int = 0):
    """A seeded, dense, lightly damped test system (benchmarks and tests).

    ``n_states / 2`` modes with natural frequencies log-spaced from
    ``f_min`` to ``f_max`` [Hz] and damping ratio ``zeta``, written as
    normal 2x2 blocks ``[[-zeta wn, wd], [-wd, -zeta wn]]`` and then hidden
    by a dense similarity ``S = Q1 diag(logspace(0, 1)) Q2`` (``Q1, Q2``
    random orthogonal, ``cond(S) = 10``), so that ``A`` is a full matrix
    but the problem stays well conditioned. ``B``, ``C``, ``D`` are
    standard normal.

    Parameters
    ----------
    n_states : int
        Number of states, even, >= 2.
    p, m : int
        Numbers of outputs and inputs, >= 1.
    zeta : float
        Modal damping ratio [-], in (0, 1).
    f_min, f_max : float
        Lowest and highest natural frequency [Hz], ``0 < f_min <= f_max``.
    seed : int
        Seed of ``np.random.default_rng``.

    Returns
    -------
    control.StateSpace

    Raises
    ------
    ValueError
        If ``n_states`` is odd or < 2, ``p`` or ``m`` < 1, ``zeta`` not in
        (0, 1), or the frequencies are not ordered positive numbers.
    TypeError
        If the sizes or the seed are not integers.
    """
    import control as ct

    from ._validate import as_positive

    for name, val in (("n_states", n_states), ("p", p), ("m", m), ("seed", seed)):
        if isinstance(val, bool) or not isinstance(val, (int, np.integer)):
            raise TypeError(f"{name} must be an integer, got {type(val).__name__}")
    if n_states < 2 or n_states % 2:
        raise ValueError(f"n_states must be even and >= 2, got {n_states}")
    if p < 1 or m < 1:
        raise ValueError(f"p and m must be >= 1, got p={p}, m={m}")
    zeta = as_positive(zeta, "zeta")
    if zeta >= 1:
        raise ValueError(f"zeta must be in (0, 1), got {zeta}")
    f_min, f_max = as_positive(f_min, "f_min"), as_positive(f_max, "f_max")
    if f_min > f_max:
        raise ValueError(f"f_min must be <= f_max, got {f_min} > {f_max}")
    rng = np.random.default_rng(seed)
    k = n_states // 2
    wn = 2 * np.pi * np.logspace(np.log10(f_min), np.log10(f_max), k)
    A = np.zeros((n_states, n_states))
    for i, wi in enumerate(wn):
        s, c = -zeta * wi, wi * np.sqrt(1 - zeta ** 2)
        A[2 * i:2 * i + 2, 2 * i:2 * i + 2] = [[s, c], [-c, s]]
    Q1 = np.linalg.qr(rng.standard_normal((n_states, n_states)))[0]
    Q2 = np.linalg.qr(rng.standard_normal((n_states, n_states)))[0]
    S = Q1 @ np.diag(np.logspace(0, 1, n_states)) @ Q2
    Si = np.linalg.inv(S)
    return ct.ss(S @ A @ Si, S @ rng.standard_normal((n_states, m)),
                 rng.standard_normal((p, n_states)) @ Si,
                 rng.standard_normal((p, m)))
