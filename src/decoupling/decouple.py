"""Decoupling a MIMO plant with the Jacobian matrices or with the SVD.

Sign convention for the SVD
---------------------------
Singular vectors are defined up to a sign. :func:`svd_decoupling` fixes it
so that, in each column of ``V``, the entry of largest magnitude is positive
(the first such entry on a tie within ``1e-9``); the matching column of ``U``
follows (``u_i = H v_i / sigma_i``). Columns of ``U`` beyond ``min(p, m)``
(the left null space) get the same rule. The report's MATLAB tables come
from LAPACK's own signs, so they agree with ours up to column signs.
"""
from __future__ import annotations

import warnings

import numpy as np

from ._freqresp import _finite_response
from ._lti import transform
from ._validate import (as_array, as_full_rank, as_names, as_positive,
                        as_square, as_statespace)

__all__ = [
    "real_approximation",
    "svd_decoupling",
    "fix_svd_signs",
    "jacobian_decoupled_plant",
    "svd_decoupled_plant",
]


#: Largest Gershgorin radius of the SVD-decoupled plant at ``wc`` for which
#: :func:`svd_decoupling` does not warn.
WEAK_RADIUS = 0.3


def real_approximation(H) -> np.ndarray:
    """Real matrix that best aligns with a complex matrix ``H``.

    The report's (section 1.5) "real approximation", the ALIGN algorithm of
    Kouvaritakis as written in its MATLAB code::

        D  = pinv(real(H' * H));
        H1 = pinv(D * real(H' * diag(exp(j*angle(diag(H*D*H.'))/2))));

    ``H.'`` is the plain (non-conjugate) transpose.

    Parameters
    ----------
    H : array_like, complex, shape (p, m)
        Frequency response at one frequency, ``p >= m``.

    Returns
    -------
    ndarray, float, shape (p, m)

    Raises
    ------
    TypeError
        If ``H`` is not numeric.
    ValueError
        If ``H`` is not 2-D, has NaN/inf, has fewer rows than columns, or
        ``real(H^H H)`` is singular (``H`` has no full column rank up to a
        phase), in which case the approximation is not unique.

    Warns
    -----
    RuntimeWarning
        If ``real(H^H H)`` is ill-conditioned (condition number > 1e10).
    """
    H = as_array(H, "H", ndim=2, allow_complex=True).astype(complex)
    p, m = H.shape
    if p < m:
        raise ValueError(f"H must have at least as many rows as columns, got "
                         f"shape {H.shape}")
    # H1(a H) = a H1(H) for a > 0: work on H / max|H| so that huge or tiny
    # magnitudes neither overflow nor underflow in H^H H
    scale = float(np.max(np.abs(H)))
    if scale == 0:
        raise ValueError("H is zero: its real approximation is not unique")
    H = H / scale
    R = np.real(H.conj().T @ H)
    cond = np.linalg.cond(R)
    if not np.isfinite(cond) or cond > 1e14:
        raise ValueError(f"real(H^H H) is singular (condition number {cond:.3g}); "
                         "H has no full column rank and its real approximation "
                         "is not unique")
    if cond > 1e10:
        warnings.warn(f"real(H^H H) is ill-conditioned (condition number "
                      f"{cond:.3g}): the real approximation is inaccurate",
                      RuntimeWarning, stacklevel=2)
    D = np.linalg.pinv(R)
    phase = np.exp(1j * np.angle(np.diag(H @ D @ H.T)) / 2)
    return scale * np.linalg.pinv(D @ np.real(H.conj().T @ np.diag(phase)))


def _check_invertible(A, name):
    """Raise ValueError if the square matrix ``A`` is numerically singular."""
    c = np.linalg.cond(A)
    if not np.isfinite(c) or c > 1e12:
        raise ValueError(f"{name} is singular (condition number {c:.3g}); "
                         "it must be invertible (e.g. orthogonal singular "
                         "vectors)")


def fix_svd_signs(U, V):
    """Apply the package's sign convention to singular vectors.

    Parameters
    ----------
    U : ndarray, shape (p, p)
    V : ndarray, shape (m, m)
        Right singular vectors as columns (``H = U S V^T``).

    Returns
    -------
    U, V : ndarray
        Copies with flipped columns (see the module notes).

    Raises
    ------
    ValueError
        If ``U`` or ``V`` is not a finite square matrix.
    TypeError
        If they are not real numeric arrays.
    """
    U = np.array(as_square(U, "U", allow_complex=False, stacked=False),
                 dtype=float, copy=True)
    V = np.array(as_square(V, "V", allow_complex=False, stacked=False),
                 dtype=float, copy=True)

    def sign(col):
        mag = np.abs(col)
        idx = int(np.flatnonzero(mag >= mag.max() * (1 - 1e-9))[0])
        return 1.0 if col[idx] >= 0 else -1.0

    r = min(U.shape[0], V.shape[0])
    for i in range(V.shape[1]):
        sg = sign(V[:, i])
        V[:, i] *= sg
        if i < r:
            U[:, i] *= sg
    for i in range(r, U.shape[1]):
        U[:, i] *= sign(U[:, i])
    return U, V


def svd_decoupling(G, wc):
    """SVD of the real approximation of ``G(j wc)``.

    Parameters
    ----------
    G : control.StateSpace
        Plant with ``p >= m``.
    wc : float
        Decoupling frequency [rad/s] (> 0).

    Returns
    -------
    U : ndarray, shape (p, p)
        Left singular vectors (columns).
    S : ndarray, shape (m,)
        Singular values, decreasing.
    V : ndarray, shape (m, m)
        Right singular vectors (columns), ``H1 = U[:, :m] diag(S) V.T``.
        Signs follow the module's convention.

    Raises
    ------
    TypeError
        If ``G`` is not an LTI system or ``wc`` is not a real number.
    ValueError
        If ``G`` is discrete-time, has NaN/inf in its matrices or fewer
        outputs than inputs, ``wc`` is not positive and finite, ``j wc`` is
        a pole of ``G`` (see :func:`decoupling.freqresp`), or ``G(j wc)``
        has no unique real approximation (see :func:`real_approximation`).

    Warns
    -----
    RuntimeWarning
        If the real approximation is poor (relative error of
        ``|H1| - |G(j wc)|`` above 10%, as for a heavily damped plant whose
        response at ``wc`` is far from real up to a phase per output), or if
        the decoupled response ``U[:, :m]^T G(j wc) V`` is not diagonally
        dominant at ``wc`` itself (largest Gershgorin radius above
        :data:`WEAK_RADIUS`): this happens when ``G(j wc)`` is nearly
        singular, since the part of ``G(j wc)`` that the real approximation
        misses is then large against the smallest singular value. A
        ``real(H^H H)`` with condition number above ``1e10`` also warns (see
        :func:`real_approximation`); above ``1e14`` it raises.
    """
    G = as_statespace(G)
    wc = as_positive(wc, "wc")
    if G.noutputs < G.ninputs:
        raise ValueError(f"G must have at least as many outputs as inputs, "
                         f"got {G.noutputs} outputs and {G.ninputs} inputs")
    H = _finite_response(G, wc, "wc")[0]
    H1 = real_approximation(H)
    err = np.linalg.norm(np.abs(H1) - np.abs(H)) / np.linalg.norm(H)
    if err > 0.1:
        warnings.warn(f"the real approximation of G(j wc) is poor (relative "
                      f"error {err:.0%} in magnitude); SVD decoupling will be "
                      "weak", RuntimeWarning, stacklevel=2)
    U, S, Vh = np.linalg.svd(H1)
    U, V = fix_svd_signs(U, Vh.T)
    m = V.shape[0]
    Hd = np.abs(U[:, :m].T @ H @ V)
    dg = np.diag(Hd)
    radius = float(np.max((Hd.sum(axis=1) - dg) / np.maximum(dg, np.finfo(float).tiny)))
    if err <= 0.1 and radius > WEAK_RADIUS:
        warnings.warn(f"the SVD-decoupled plant is not diagonally dominant "
                      f"even at wc={wc:g} rad/s (largest Gershgorin radius "
                      f"{radius:.3g} > {WEAK_RADIUS:g}; singular values "
                      f"{np.array2string(S, precision=3)}): G(j wc) is close "
                      "to singular and the SVD decoupling is weak",
                      RuntimeWarning, stacklevel=2)
    return U, S, V


def jacobian_decoupled_plant(G, Ja, Jt, *, inputs=None, outputs=None):
    """Jacobian-decoupled plant ``Gx = pinv(Ja) G pinv(Jt^T)``.

    Parameters
    ----------
    G : control.StateSpace
        Plant from the ``na`` actuator forces [N] to the ``ns`` sensors
        (accelerations [m/s^2, rad/s^2]).
    Ja : array_like, shape (ns, n) or None
        Sensor Jacobian [-, m]: sensors = ``Ja @ X`` (``None``: the sensors
        already measure ``X``, as the Stewart platform's inertial unit).
    Jt : array_like, shape (na, n)
        Actuator Jacobian [-, m]: wrench = ``Jt^T @ tau``.
    inputs, outputs : list of str, optional
        Names of the new signals (cartesian forces, cartesian motions).

    Returns
    -------
    control.StateSpace
        ``n x n`` plant from cartesian forces/torques [N, N m] to cartesian
        accelerations.

    Raises
    ------
    ValueError
        If ``G`` is discrete-time or has NaN/inf, the shapes do not match
        ``G``, a Jacobian has NaN/inf, ``Jt`` or ``Ja`` has no full column
        rank (the message names the motion no strut or sensor sees and, for
        a square Jacobian, the dependent struts), or ``inputs``/``outputs``
        do not hold ``n`` names.
    TypeError
        If ``G`` is not an LTI system, a Jacobian is not a real array, or
        ``inputs``/``outputs`` is a single string or holds non-strings.
    """
    G = as_statespace(G)
    Jt = as_array(Jt, "Jt", ndim=2)
    if Jt.shape[0] != G.ninputs:
        raise ValueError(f"Jt must have {G.ninputs} rows (one per actuator), "
                         f"got shape {Jt.shape}")
    Jt = as_full_rank(Jt, "Jt", rows="strut")
    n = Jt.shape[1]
    Tout = None
    if Ja is not None:
        Ja = as_array(Ja, "Ja", ndim=2)
        if Ja.shape[0] != G.noutputs or Ja.shape[1] != n:
            raise ValueError(f"Ja must have shape ({G.noutputs}, {n}), "
                             f"got {Ja.shape}")
        Tout = np.linalg.pinv(as_full_rank(Ja, "Ja", rows="sensor"))
    elif G.noutputs != n:
        raise ValueError(f"Ja=None needs G to measure the {n} coordinates "
                         f"directly, but G has {G.noutputs} outputs")
    inputs = as_names(inputs, n, "inputs")
    outputs = as_names(outputs, n, "outputs")
    return transform(G, Tout, np.linalg.pinv(Jt.T), inputs=inputs, outputs=outputs)


def svd_decoupled_plant(G, U, V, *, inputs=None, outputs=None):
    """SVD-decoupled plant ``Gsvd = U^-1 G V^-H``, keeping ``m`` outputs.

    For real orthogonal ``U, V`` this is ``U^T G V``; the rows of ``U^T``
    beyond ``m`` (the left null space of the real approximation, the report's
    "4th output") are discarded.

    Parameters
    ----------
    G : control.StateSpace, p outputs, m inputs
    U : ndarray, shape (p, p)
        Left singular vectors (columns) [-], from :func:`svd_decoupling`.
    V : ndarray, shape (m, m)
        Right singular vectors (columns) [-].
    inputs, outputs : list of str, optional
        Names of the ``m`` new signals (default ``u1..``, ``y1..``).

    Returns
    -------
    control.StateSpace
        ``m x m`` plant.

    Raises
    ------
    ValueError
        If ``G`` is discrete-time, has NaN/inf or fewer outputs than inputs,
        ``U`` or ``V`` has the wrong shape, NaN/inf or is singular, or
        ``inputs``/``outputs`` do not hold ``m`` names.
    TypeError
        If ``G`` is not an LTI system, ``U``, ``V`` are not real arrays, or
        ``inputs``/``outputs`` is a single string or holds non-strings.
    """
    G = as_statespace(G)
    if G.noutputs < G.ninputs:
        raise ValueError(f"G must have at least as many outputs as inputs, "
                         f"got {G.noutputs} outputs and {G.ninputs} inputs")
    U = as_array(U, "U", shape=(G.noutputs, G.noutputs))
    V = as_array(V, "V", shape=(G.ninputs, G.ninputs))
    _check_invertible(U, "U")
    _check_invertible(V, "V")
    m = G.ninputs
    inputs = as_names(inputs, m, "inputs")
    outputs = as_names(outputs, m, "outputs")
    Uinv = np.linalg.inv(U)[:m, :]
    Vinv_h = np.linalg.inv(V.T)
    n_in = inputs or [f"u{i + 1}" for i in range(m)]
    n_out = outputs or [f"y{i + 1}" for i in range(m)]
    return transform(G, Uinv, Vinv_h, inputs=n_in, outputs=n_out)
