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

from ._lti import frequency_name, response_at, term_scale, transform
from ._modal import (modal_damping, modal_decoupled_plant, modal_decoupling,
                     modal_plant, mode_shapes)
from ._validate import (SINGULAR_COND, as_array, as_full_rank, as_names,
                        as_nonnegative, as_square, as_system)

__all__ = [
    "real_approximation",
    "svd_decoupling",
    "fix_svd_signs",
    "jacobian_decoupled_plant",
    "svd_decoupled_plant",
    "mode_shapes", "modal_decoupling", "modal_decoupled_plant", "modal_damping", "modal_plant",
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

    ``H.'`` is the plain (non-conjugate) transpose. Each output (row ``i``)
    is turned by the phase ``phi_i = angle((H D H.')_ii) / 2``, and ``H1``
    is the real part of the turned ``H`` plus a least-squares correction
    for its imaginary part.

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
        has no full column rank: its singular values ``sigma`` have
        ``sigma_min <= sigma_max / 1e12`` (the rank test of the Jacobians,
        :data:`decoupling._validate.SINGULAR_COND`), or its output-aligned
        real part has no full column rank (``H`` is then far from real up
        to a phase per output), in which case the approximation is not
        unique.

    Notes
    -----
    The MATLAB formula squares the condition number of ``H`` (it inverts
    ``real(H^H H)``): a plant with mixed-unit sensors, ``cond(H) = 1e8``,
    has ``cond(real(H^H H)) = 1e16`` and loses every digit. Here nothing is
    squared. With ``S = [Re H; Im H] = [Q_a; Q_b] R`` (QR, ``2p x m``) and
    its orthogonal complement ``[P_a; P_b]``:

    - ``(H D H.')_ii = sum_k Y_ik^2 = -sum_k Z_ik^2`` with
      ``Y = Q_a + j Q_b`` and ``Z = P_a + j P_b`` (the rows of the full
      orthogonal factor are orthonormal); the smaller of the two rows is
      used, so that a row of high leverage does not cancel ``1 - 1``;
    - with the turned ``H' = diag(exp(-j phi)) H`` and ``Y'`` likewise,
      ``H1 = Re H' + pinv(Re Y')^T (Im Y')^T Im H'``, the MATLAB formula
      rewritten; ``Re H'`` comes from the data row by row, and the
      correction is small when ``H`` is nearly real up to its phases.

    Columns are first scaled by powers of two (the result is
    column-scaling equivariant, and exactly so in floating point). Against
    a 60-digit mpmath evaluation of the MATLAB formula: ``H`` exactly real
    up to row phases gives ``H1`` to ``1e-16`` per row whatever the
    scaling; nearly real ``H`` (5% off) with rows scaled over 2 / 5 / 8
    decades gives ``1e-14`` / ``8e-12`` / ``2e-9`` per row, relative to the
    row (the MATLAB formula in float64: ``5e-11`` / ``6e-5`` / ``19``;
    ``tests/test_numerics.py``).
    """
    H = as_array(H, "H", ndim=2, allow_complex=True).astype(complex)
    p, m = H.shape
    if p < m:
        raise ValueError(f"H must have at least as many rows as columns, got "
                         f"shape {H.shape}")
    # H1(H E) = H1(H) E for a diagonal E > 0: equilibrate the columns by
    # powers of two (exact), which also keeps huge or tiny magnitudes
    # inside the float range
    colmax = np.abs(H).max(axis=0)
    if not np.any(colmax > 0):
        raise ValueError("H is zero: its real approximation is not unique")
    E = np.exp2(-np.round(np.log2(np.where(colmax > 0, colmax, 1.0))))
    Hs = H * E
    # rank: on the singular values of H itself (one power-of-two scale)
    sv = np.linalg.svd(H * np.exp2(-np.round(np.log2(colmax.max()))),
                       compute_uv=False)
    if not sv[-1] > sv[0] / SINGULAR_COND:
        raise ValueError(f"H is singular: it has no full column rank (its "
                         f"smallest singular value is {sv[-1] / sv[0]:.2g} "
                         f"of its largest, limit {1 / SINGULAR_COND:g}); its "
                         "real approximation is not unique")
    Qf, _ = np.linalg.qr(np.vstack([Hs.real, Hs.imag]), mode="complete")
    Y = Qf[:p, :m] + 1j * Qf[p:, :m]
    Z = Qf[:p, m:] + 1j * Qf[p:, m:]
    use_z = np.sum(np.abs(Z) ** 2, axis=1) < np.sum(np.abs(Y) ** 2, axis=1)
    q = np.where(use_z, -np.sum(Z * Z, axis=1), np.sum(Y * Y, axis=1))
    # phi_i = angle(q_i) / 2 is defined up to pi (the row's sign); for a
    # negative real q_i take angle = pi, whatever the sign of its round-off
    ang = np.where((q.real < 0) & (np.abs(q.imag) <= 1e-13 * np.abs(q)),
                   np.pi, np.angle(q))
    turn = np.exp(-0.5j * ang)[:, None]
    Ht, Yt = turn * Hs, turn * Y
    W, c, Vt = np.linalg.svd(Yt.real, full_matrices=False)
    if not c[-1] > 1e-8:
        raise ValueError(f"H is singular up to its output phases: the real part "
                         f"of H turned by its output phases has no full column "
                         f"rank (cosine {c[-1]:.2g} between Re and the "
                         f"column space); H is far from real up to a phase "
                         "per output and its real approximation is not unique")
    H1 = Ht.real + ((W / c) @ Vt) @ (Yt.imag.T @ Ht.imag)
    return H1 / E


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
    G : control.StateSpace, control.TransferFunction or control.FrequencyResponseData
        Plant with ``p >= m``: a model (continuous time, or discrete time
        with ``dt > 0`` [s], where ``G(e^{j wc dt})`` is used), or measured
        data (an FRD: its value at ``wc``, measured or interpolated where
        the data are smooth; see :mod:`decoupling.design`, *Measured
        plants*).
    wc : float
        Decoupling frequency [rad/s], >= 0. ``wc = 0`` (static decoupling,
        ``G(0)`` is real) needs a finite ``G(0)``.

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
        If ``G`` is not an LTI system or FRD, or ``wc`` is not a real
        number.
    ValueError
        If ``G`` has NaN/inf in its matrices (or data) or fewer outputs than
        inputs, ``wc`` is negative or not finite, ``wc`` is a pole of ``G``
        (``G(j wc)`` is not finite), lies past the Nyquist frequency of a
        discrete ``G`` (see :func:`decoupling.freqresp`) or between
        measured frequencies where an FRD is not smooth, or ``G(j wc)`` has
        no unique real approximation: it is zero (exactly, or up to
        round-off: its entries below ``1e-10`` of the terms that form them,
        as the DC gain of accelerometers), or singular (smallest
        singular value below ``1e-12`` of the largest; see
        :func:`real_approximation`).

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
        misses is then large against the smallest singular value.
    """
    G = as_system(G)
    wc = as_nonnegative(wc, "wc")
    if G.noutputs < G.ninputs:
        raise ValueError(f"G must have at least as many outputs as inputs, "
                         f"got {G.noutputs} outputs and {G.ninputs} inputs")
    H = response_at(G, wc)
    terms = term_scale(G, wc)
    if np.isfinite(terms) and np.abs(H).max() <= 1e-10 * terms:
        raise ValueError(f"{frequency_name(G)} at wc={wc:g} rad/s is zero up to "
                         f"round-off (largest entry {np.abs(H).max():.2g}, "
                         f"{np.abs(H).max() / terms:.1g} of the terms that "
                         "form it; e.g. the DC gain of accelerometers): its "
                         "real approximation is not unique; choose another wc")
    try:
        H1 = real_approximation(H)
    except ValueError as exc:
        msg = str(exc)
        msg = msg[2:] if msg.startswith("H ") else ": " + msg   # "H is ..."
        raise ValueError(f"{frequency_name(G)} at wc={wc:g} rad/s {msg}") from None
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
    with np.errstate(over="ignore"):
        radius = float(np.max((Hd.sum(axis=1) - dg)
                              / np.maximum(dg, np.finfo(float).tiny)))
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
    G : control.StateSpace, control.TransferFunction or control.FrequencyResponseData
        Plant from the ``na`` actuator forces [N] to the ``ns`` sensors
        (accelerations [m/s^2, rad/s^2]); continuous or discrete time, or
        measured (an FRD).
    Ja : array_like, shape (ns, n) or None
        Sensor Jacobian [-, m]: sensors = ``Ja @ X`` (``None``: the sensors
        already measure ``X``, as the Stewart platform's inertial unit).
    Jt : array_like, shape (na, n)
        Actuator Jacobian [-, m]: wrench = ``Jt^T @ tau``.
    inputs, outputs : list of str, optional
        Names of the new signals (cartesian forces, cartesian motions).

    Returns
    -------
    control.StateSpace or control.FrequencyResponseData
        ``n x n`` plant from cartesian forces/torques [N, N m] to cartesian
        accelerations: an FRD (at the frequencies of ``G``) for an FRD
        ``G``, else a state space with the states and ``dt`` of ``G``.

    Raises
    ------
    ValueError
        If ``G`` has NaN/inf (or an unspecified ``dt=True``), the shapes do not match
        ``G``, a Jacobian has NaN/inf, ``Jt`` or ``Ja`` has no full column
        rank (the message names the motion no strut or sensor sees and, for
        a square Jacobian, the dependent struts), or ``inputs``/``outputs``
        do not hold ``n`` names.
    TypeError
        If ``G`` is not an LTI system or FRD, a Jacobian is not a real array, or
        ``inputs``/``outputs`` is a single string or holds non-strings.
    """
    G = as_system(G)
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
    G : control.StateSpace, control.TransferFunction or control.FrequencyResponseData
        ``p`` outputs, ``m`` inputs; continuous or discrete time, or
        measured (an FRD).
    U : ndarray, shape (p, p)
        Left singular vectors (columns) [-], from :func:`svd_decoupling`.
    V : ndarray, shape (m, m)
        Right singular vectors (columns) [-].
    inputs, outputs : list of str, optional
        Names of the ``m`` new signals (default ``u1..``, ``y1..``).

    Returns
    -------
    control.StateSpace or control.FrequencyResponseData
        ``m x m`` plant: an FRD at the frequencies of an FRD ``G``, else a
        state space with the states and ``dt`` of ``G``.

    Raises
    ------
    ValueError
        If ``G`` has NaN/inf (or an unspecified ``dt=True``) or fewer
        outputs than inputs, ``U`` or ``V`` has the wrong shape, NaN/inf or is singular, or
        ``inputs``/``outputs`` do not hold ``m`` names.
    TypeError
        If ``G`` is not an LTI system or FRD, ``U``, ``V`` are not real
        arrays, or
        ``inputs``/``outputs`` is a single string or holds non-strings.
    """
    G = as_system(G)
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
