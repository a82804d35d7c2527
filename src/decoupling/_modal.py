"""Modal decoupling of a plant in second-order form.

The plant is ``M q'' + C q' + K q = Bq u`` with sensors ``y = Cq q^(r)``
(``r = 0``: positions, ``r = 1``: velocities, ``r = 2``: accelerations).
With ``q = Phi x_m`` and ``Phi^T M Phi = I``,
``x_m'' + (Phi^T C Phi) x_m' + Omega^2 x_m = Phi^T Bq u``: if the damping is
classical (``Phi^T C Phi`` diagonal, e.g. ``C = a M + b K``), each modal
coordinate is a second-order system of its own, and
``Tout G Tin = diag(s^r / (s^2 + 2 zeta_i w_i s + w_i^2))`` with
``Tin = Bm^-1`` and ``Tout = Cm^-1``.

Normalisation of the mode shapes
--------------------------------
:func:`mode_shapes` returns ``Phi`` mass-normalised (``Phi^T M Phi = I``,
so the modal masses ``mu_i`` are 1 and ``Phi^T K Phi = diag(w_i^2)``),
columns ordered by increasing natural frequency, and signed so that in each
column the entry of largest magnitude is positive (the first such entry on a
tie within ``1e-9``: the rule of :func:`decoupling.decouple.fix_svd_signs`).
The decoupled plant does not depend on this choice (a column scaling of
``Phi`` scales ``Tin`` and ``Tout`` the opposite way); ``Tin`` and ``Tout``
do. The modal matrices are written for any normalisation,
``Bm = mu^-1 Phi^T Bq``, ``Cm = Cq Phi``, and are the same with ``mu = I``.
"""
from __future__ import annotations

import numpy as np

from ._lti import transform
from ._validate import as_array, as_int, as_names, as_statespace

__all__ = ["mode_shapes", "modal_decoupling", "modal_decoupled_plant",
           "modal_damping", "modal_plant"]

#: Condition number above which Bm or Cm counts as rank deficient.
RANK_COND = 1e12


def _square_symmetric(A, name, n=None):
    A = as_array(A, name, ndim=2)
    if A.shape[0] != A.shape[1]:
        raise ValueError(f"{name} must be square, got shape {A.shape}")
    if n is not None and A.shape[0] != n:
        raise ValueError(f"{name} must be {n} x {n} to match M, got shape "
                         f"{A.shape}")
    scale = float(np.max(np.abs(A)))
    with np.errstate(over="ignore", invalid="ignore"):
        asym = float(np.max(np.abs(A - A.T)))
    if not asym <= 1e-10 * scale:
        raise ValueError(f"{name} must be symmetric, got max |{name} - "
                         f"{name}^T| = {asym:.3g} (max |{name}| = {scale:.3g})")
    return A / 2 + A.T / 2


def mode_shapes(M, K):
    """Natural frequencies and mass-normalised mode shapes of ``(K, M)``.

    Solves ``K phi = w^2 M phi`` with :func:`scipy.linalg.eigh`.

    Parameters
    ----------
    M : array_like, shape (n, n)
        Mass matrix [kg, kg m^2]; symmetric positive definite.
    K : array_like, shape (n, n)
        Stiffness matrix [N/m, N m/rad]; symmetric positive semi-definite
        (zero eigenvalues, rigid-body modes, give ``w = 0``).

    Returns
    -------
    wn : ndarray, shape (n,)
        Natural frequencies [rad/s], ascending.
    Phi : ndarray, shape (n, n)
        Mode shapes as columns, mass-normalised: ``Phi^T M Phi = I`` (the
        modal masses are 1) and ``Phi^T K Phi = diag(wn^2)``. Sign: in
        each column the entry of largest magnitude is positive (the first
        such entry on a tie within ``1e-9``), the rule of
        :func:`decoupling.decouple.fix_svd_signs`. For a repeated
        frequency, the columns are one ``M``-orthonormal basis of its
        eigenspace.

    Raises
    ------
    ValueError
        If ``M`` or ``K`` is not a finite square matrix, they differ in
        size, ``M`` is not symmetric positive definite, ``K`` is not
        symmetric, or ``K`` has a negative eigenvalue relative to ``M``
        (an unstable structure: no real natural frequency).
    TypeError
        If ``M`` or ``K`` is not a real numeric array.

    Examples
    --------
    >>> wn, Phi = mode_shapes([[2.0, 0.0], [0.0, 1.0]], [[8.0, 0.0], [0.0, 1.0]])
    >>> wn
    array([1., 2.])
    """
    import scipy.linalg

    M = _square_symmetric(M, "M")
    n = M.shape[0]
    K = _square_symmetric(K, "K", n)
    # work on M / max|M| and K / max|K|: eigh neither overflows nor
    # underflows for huge or tiny units; lam = (sK / sM) lam'
    sM = float(np.max(np.abs(M)))
    sK = float(np.max(np.abs(K)))
    Mn = M / sM if sM > 0 else M
    Kn = K / sK if sK > 0 else K
    try:
        scipy.linalg.cholesky(Mn)
        lam, Phi = scipy.linalg.eigh(Kn, Mn)
    except np.linalg.LinAlgError:
        raise ValueError("M must be positive definite (every mass and inertia "
                         "> 0); its smallest eigenvalue is "
                         f"{np.linalg.eigvalsh(Mn).min() * sM:.3g}") from None
    # K semi-definite: eigenvalues within rounding of 0 are rigid-body modes
    tol = 1e-10 * float(np.max(np.abs(lam)))
    if lam[0] < -tol:
        raise ValueError(f"K must be positive semi-definite: (K, M) has the "
                         f"negative eigenvalue {lam[0] * sK / sM:.3g} "
                         "[rad^2/s^2]")
    with np.errstate(over="ignore", invalid="ignore"):
        wn = np.sqrt(np.clip(lam, 0.0, None) * (sK / sM if sK > 0 else 0.0))
        Phi = Phi / np.sqrt(sM)                 # Phi^T M Phi = I
    if not (np.all(np.isfinite(wn)) and np.all(np.isfinite(Phi))):
        raise ValueError(f"the natural frequencies or mode shapes overflow "
                         f"float64 (max |K| = {sK:.3g}, max |M| = {sM:.3g}): "
                         "use other units")
    for i in range(n):
        col = Phi[:, i]
        mag = np.abs(col)
        idx = int(np.flatnonzero(mag >= mag.max() * (1 - 1e-9))[0])
        if col[idx] < 0:
            Phi[:, i] = -col
    return wn, Phi


def _full_row_rank(A, name, formula, who, verb, wn):
    """Raise ValueError unless ``A`` (one row per mode) has full row rank."""
    k, c = A.shape
    U, sv, _ = np.linalg.svd(A)
    if c >= k and sv[0] > 0 and sv[-1] > sv[0] / RANK_COND:
        return
    rank = int(np.sum(sv > sv[0] / RANK_COND)) if sv[0] > 0 else 0
    v = U[:, -1]                       # the modal combination A misses
    v = v * (1.0 if v[np.argmax(np.abs(v))] >= 0 else -1.0)
    modes = np.flatnonzero(np.abs(v) > 1e-6)
    hz = ", ".join(f"{w / (2 * np.pi):.4g}" for w in wn[modes])
    v = np.where(np.abs(v) < 5e-4, 0.0, v)          # no '-0.' in messages
    raise ValueError(
        f"{name} = {formula} does not have full rank {k} (rank {rank} with "
        f"{c} {who}s): "
        f"no {who} {verb} the combination "
        f"{np.array2string(v, precision=3, suppress_small=True)} of the modes "
        f"{modes.tolist()} (0-based; {hz} Hz); modal decoupling needs as many "
        f"independent {who}s as decoupled modes (select fewer with modes=)")


def _as_modes(modes, n):
    if modes is None:
        return np.arange(n)
    if isinstance(modes, (str, bytes)) or not hasattr(modes, "__len__"):
        raise TypeError(f"modes must be a sequence of mode indices, got "
                        f"{type(modes).__name__}")
    idx = [as_int(i, "modes") for i in modes]
    if not idx:
        raise ValueError("modes must not be empty")
    if any(i < 0 or i >= n for i in idx) or len(set(idx)) != len(idx):
        raise ValueError(f"modes must be distinct indices in [0, {n}), got "
                         f"{idx}")
    return np.array(idx)


def modal_decoupling(M, K, Bq, Cq, *, modes=None):
    """Input and output matrices that decouple a plant into its modes.

    Parameters
    ----------
    M : array_like, shape (n, n)
        Mass matrix [kg, kg m^2]; symmetric positive definite.
    K : array_like, shape (n, n)
        Stiffness matrix [N/m, N m/rad]; symmetric positive semi-definite.
    Bq : array_like, shape (n, m)
        Generalised forces of the ``m`` actuators [-, m] (for struts,
        ``J_actuators^T``).
    Cq : array_like, shape (p, n)
        Sensor matrix [-, m]: the sensors measure ``Cq q``, ``Cq q'`` or
        ``Cq q''`` (for struts or accelerometers, their Jacobian). Which
        derivative does not change ``Tin`` and ``Tout``, only the diagonal
        that results (see :func:`modal_plant`).
    modes : sequence of int, optional
        Indices (0-based, in ascending frequency) of the modes to decouple;
        default all ``n``. With fewer modes than coordinates the modes left
        out still act through ``G`` and couple the decoupled plant.

    Returns
    -------
    Tin : ndarray, shape (m, k)
        ``Bm^-1`` (the pseudo-inverse if ``m > k``: ``Bm Tin = I``), with
        the modal input matrix ``Bm = mu^-1 Phi^T Bq``, shape (k, m);
        ``Phi`` from :func:`mode_shapes` (mass-normalised, so ``mu = I``;
        its sign convention fixes the signs of ``Tin`` and ``Tout``).
    Tout : ndarray, shape (k, p)
        ``Cm^-1`` (the pseudo-inverse if ``p > k``: ``Tout Cm = I``), with
        the modal output matrix ``Cm = Cq Phi``, shape (p, k).
    wn : ndarray, shape (k,)
        Natural frequencies of the decoupled modes [rad/s], ascending.

    Raises
    ------
    ValueError
        If a matrix is not finite or has the wrong shape (``M``, ``K``
        square of one size ``n``, ``Bq`` with ``n`` rows, ``Cq`` with ``n``
        columns), ``M`` is not symmetric positive definite, ``K`` is not
        symmetric (or has a negative eigenvalue, see :func:`mode_shapes`),
        ``modes`` holds repeated or out-of-range indices, or ``Bm`` or
        ``Cm`` has no full rank ``k`` (fewer actuators or sensors than
        modes, or a mode no actuator excites or no sensor sees: the message
        names the modes).
    TypeError
        If a matrix is not a real numeric array or ``modes`` does not hold
        integers.

    Notes
    -----
    With classical damping (``Phi^T C Phi`` diagonal) and sensors measuring
    the ``r``-th derivative, ``Tout G(s) Tin`` is exactly
    ``diag(s^r / (s^2 + 2 zeta_i w_i s + w_i^2))`` (:func:`modal_plant`),
    ``zeta`` from :func:`modal_damping`.

    Examples
    --------
    >>> Tin, Tout, wn = modal_decoupling(np.diag([2.0, 1.0]),
    ...                                  np.diag([8.0, 1.0]), np.eye(2), np.eye(2))
    >>> wn
    array([1., 2.])
    """
    wn, Phi = mode_shapes(M, K)
    n = Phi.shape[0]
    Bq = as_array(Bq, "Bq", ndim=2)
    if Bq.shape[0] != n:
        raise ValueError(f"Bq must have {n} rows (one per coordinate of M), "
                         f"got shape {Bq.shape}")
    Cq = as_array(Cq, "Cq", ndim=2)
    if Cq.shape[1] != n:
        raise ValueError(f"Cq must have {n} columns (one per coordinate of M), "
                         f"got shape {Cq.shape}")
    sel = _as_modes(modes, n)
    Phi, wn = Phi[:, sel], wn[sel]
    mu = np.einsum("ik,ij,jk->k", Phi, as_array(M, "M"), Phi)    # 1 here
    Bm = (Phi.T @ Bq) / mu[:, None]
    Cm = Cq @ Phi
    _full_row_rank(Bm, "Bm", "mu^-1 Phi^T Bq", "actuator", "excites", wn)
    _full_row_rank(Cm.T, "Cm", "Cq Phi", "sensor", "sees", wn)
    return np.linalg.pinv(Bm), np.linalg.pinv(Cm), wn


def modal_damping(M, K, C):
    """Modal damping ratios, and how far ``C`` is from classical damping.

    Parameters
    ----------
    M, K : array_like, shape (n, n)
        Mass [kg, kg m^2] and stiffness [N/m, N m/rad] matrices (see
        :func:`mode_shapes`).
    C : array_like, shape (n, n)
        Damping matrix [N/(m/s), N m/(rad/s)].

    Returns
    -------
    zeta : ndarray, shape (n,)
        ``(Phi^T C Phi)_ii / (2 w_i)`` [-] (``inf`` for a rigid-body mode
        with damping, ``w_i = 0``), ascending frequency.
    coupling : float
        ``max_{i != j} |D_ij| / sqrt(D_ii D_jj)`` [-] with ``D = Phi^T C
        Phi``: 0 for classical damping (e.g. ``C = a M + b K``), where the
        modal plant is exactly diagonal. ``inf`` if a coupled mode has no
        damping of its own; 0 for ``n = 1``.

    Raises
    ------
    ValueError
        If ``C`` is not a finite ``n x n`` matrix, or as
        :func:`mode_shapes`.
    TypeError
        If a matrix is not a real numeric array.
    """
    wn, Phi = mode_shapes(M, K)
    n = Phi.shape[0]
    C = as_array(C, "C", shape=(n, n))
    D = Phi.T @ C @ Phi
    d = np.diag(D).copy()
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = np.where(wn > 0, d / (2 * np.where(wn > 0, wn, 1.0)),
                        np.where(d == 0, 0.0, np.inf))
        den = np.sqrt(np.abs(np.outer(d, d)))
        off = np.abs(D - np.diag(d))
        ratio = np.where(off == 0, 0.0, off / den)
    np.fill_diagonal(ratio, 0.0)
    return zeta, float(ratio.max()) if n > 1 else 0.0


def modal_plant(wn, zeta, *, derivative=0, inputs=None, outputs=None):
    """The diagonal plant ``diag(s^r / (s^2 + 2 zeta_i w_i s + w_i^2))``.

    What :func:`modal_decoupled_plant` gives for a plant with classical
    damping; the reference to compare it with.

    Parameters
    ----------
    wn : array_like, shape (k,)
        Natural frequencies [rad/s], >= 0.
    zeta : array_like, shape (k,) or float
        Damping ratios [-], >= 0 and finite.
    derivative : int
        ``r``: 0 (positions), 1 (velocities) or 2 (accelerations).
    inputs, outputs : list of str, optional
        Names of the ``k`` signals (default ``um1..``, ``ym1..``).

    Returns
    -------
    control.StateSpace
        ``2 k`` states, ``k x k``, diagonal.

    Raises
    ------
    ValueError
        If ``wn`` is empty, not 1-D, not finite or negative, ``zeta`` does
        not broadcast to it or is negative or not finite, ``derivative`` is
        not 0, 1 or 2, or a name list does not hold ``k`` names.
    TypeError
        If ``wn`` or ``zeta`` is not real and numeric, ``derivative`` is not
        an integer, or a name list is a string or holds non-strings.

    Examples
    --------
    >>> P = modal_plant([2.0], 0.1)
    >>> round(float(P.dcgain()), 12)                 # 1 / w^2
    0.25
    """
    import control as ct

    wn = as_array(wn, "wn", ndim=1)
    if np.any(wn < 0):
        raise ValueError(f"wn must be >= 0 [rad/s], got min {wn.min():g}")
    zeta = as_array(zeta, "zeta", ndim=(0, 1))
    if zeta.ndim == 1 and zeta.shape != wn.shape:
        raise ValueError(f"zeta must be a scalar or have shape {wn.shape}, got "
                         f"{zeta.shape}")
    if np.any(zeta < 0):
        raise ValueError("zeta must be >= 0")
    zeta = np.broadcast_to(zeta, wn.shape)
    r = as_int(derivative, "derivative")
    if r not in (0, 1, 2):
        raise ValueError(f"derivative must be 0, 1 or 2, got {r}")
    k = wn.size
    inputs = as_names(inputs, k, "inputs") or [f"um{i + 1}" for i in range(k)]
    outputs = as_names(outputs, k, "outputs") or [f"ym{i + 1}" for i in range(k)]
    A = np.zeros((2 * k, 2 * k))
    B = np.zeros((2 * k, k))
    Cmat = np.zeros((k, 2 * k))
    D = np.zeros((k, k))
    for i, (w, z) in enumerate(zip(wn, zeta)):
        a = np.array([[0.0, 1.0], [-w * w, -2 * z * w]])
        A[2 * i:2 * i + 2, 2 * i:2 * i + 2] = a
        B[2 * i + 1, i] = 1.0
        # states [x, x']: x'' = -w^2 x - 2 z w x' + u
        row = {0: [1.0, 0.0], 1: [0.0, 1.0], 2: list(a[1])}[r]
        Cmat[i, 2 * i:2 * i + 2] = row
        D[i, i] = 1.0 if r == 2 else 0.0
    return ct.ss(A, B, Cmat, D, inputs=inputs, outputs=outputs, name="modal")


def modal_decoupled_plant(G, Tin, Tout, *, inputs=None, outputs=None):
    """Modally decoupled plant ``Gm = Tout G Tin`` (``Cm^-1 G Bm^-1``).

    Parameters
    ----------
    G : control.StateSpace, p outputs, m inputs
        Plant from the actuators to the sensors.
    Tin : array_like, shape (m, k)
        ``Bm^-1`` from :func:`modal_decoupling`.
    Tout : array_like, shape (k, p)
        ``Cm^-1`` from :func:`modal_decoupling`.
    inputs, outputs : list of str, optional
        Names of the ``k`` modal inputs and outputs (default ``um1..``,
        ``ym1..``).

    Returns
    -------
    control.StateSpace
        ``k x k`` plant from the modal inputs to the modal coordinates (or
        their derivative, as the sensors), same states as ``G``.

    Raises
    ------
    ValueError
        If ``G`` is discrete-time or has NaN/inf, ``Tin`` or ``Tout`` has
        NaN/inf or a shape that does not match ``G`` and each other, or
        ``inputs``/``outputs`` do not hold ``k`` names.
    TypeError
        If ``G`` is not an LTI system, ``Tin``/``Tout`` are not real arrays,
        or ``inputs``/``outputs`` is a single string or holds non-strings.
    """
    G = as_statespace(G)
    Tin = as_array(Tin, "Tin", ndim=2)
    Tout = as_array(Tout, "Tout", ndim=2)
    if Tin.shape[0] != G.ninputs:
        raise ValueError(f"Tin must have {G.ninputs} rows (one per input of "
                         f"G), got shape {Tin.shape}")
    if Tout.shape[1] != G.noutputs:
        raise ValueError(f"Tout must have {G.noutputs} columns (one per output "
                         f"of G), got shape {Tout.shape}")
    k = Tin.shape[1]
    if Tout.shape[0] != k:
        raise ValueError(f"Tout must have {k} rows (one per column of Tin), got "
                         f"shape {Tout.shape}")
    inputs = as_names(inputs, k, "inputs") or [f"um{i + 1}" for i in range(k)]
    outputs = as_names(outputs, k, "outputs") or [f"ym{i + 1}" for i in range(k)]
    return transform(G, Tout, Tin, inputs=inputs, outputs=outputs)
