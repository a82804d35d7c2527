"""Diagonal controllers and closed loops.

Controllers are :class:`control.StateSpace` objects with named signals: a
controller's inputs are the plant's outputs it reads, its outputs the plant
inputs it drives.
"""
from __future__ import annotations

import numpy as np

from ._freqresp import _finite_response
from ._lti import transform
from ._validate import (as_array, as_full_rank, as_names, as_positive,
                        as_square, as_statespace)

__all__ = [
    "diagonal_controller",
    "loop_gain",
    "jacobian_controller",
    "svd_controller",
    "close_loop",
]


def diagonal_controller(G, wc, w0):
    """Diagonal low-pass controller with unit loop gain at ``wc``.

    ``K_i(s) = G0_i / (1 + s/w0)`` with ``G0_i`` such that
    ``|K_i(j wc) G_ii(j wc)| = 1`` (report, sections 1.9 and 5.8).

    Parameters
    ----------
    G : control.StateSpace
        Square (decoupled) plant, ``n x n``.
    wc : float
        Crossover frequency [rad/s], > 0.
    w0 : float
        Controller pole [rad/s], > 0.

    Returns
    -------
    control.StateSpace
        ``n`` states; inputs named after ``G``'s outputs, outputs after
        ``G``'s inputs.

    Raises
    ------
    ValueError
        If ``G`` is discrete-time, has NaN/inf or is not square, ``wc`` or
        ``w0`` is not positive and finite, ``j wc`` is a pole of ``G``, a
        diagonal element of ``G(j wc)`` is zero, or the gains overflow.
    TypeError
        If ``G`` is not an LTI system, or ``wc`` or ``w0`` is not a real
        number.
    """
    import control as ct

    G = as_statespace(G)
    if G.ninputs != G.noutputs:
        raise ValueError(f"G must be square, got {G.noutputs} outputs and "
                         f"{G.ninputs} inputs")
    wc = as_positive(wc, "wc")
    w0 = as_positive(w0, "w0")
    d = np.abs(np.diagonal(_finite_response(G, wc, "wc")[0]))
    if np.any(d == 0):
        raise ValueError(f"G has a zero diagonal element at wc: "
                         f"{np.flatnonzero(d == 0).tolist()}")
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        lp = float(np.hypot(1.0, wc / w0))      # 1 / |1 / (1 + j wc/w0)|
        G0 = lp / d
        gain = w0 * G0                          # largest entry of B C
    if not (np.all(np.isfinite(G0)) and np.all(np.isfinite(gain))):
        raise ValueError(f"the controller gains overflow float64: wc={wc:g} "
                         f"rad/s, w0={w0:g} rad/s and |G_ii(j wc)| = "
                         f"{d.min():.3g} give gains {G0.max():.3g}")
    n = G.ninputs
    return ct.ss(-w0 * np.eye(n), w0 * np.eye(n), np.diag(G0), np.zeros((n, n)),
                 inputs=list(G.output_labels), outputs=list(G.input_labels),
                 name="K")


def loop_gain(G, K):
    """Loop gain ``L = K G`` (plant first), inputs of ``G`` to outputs of ``K``.

    Parameters
    ----------
    G : control.StateSpace, p x m
    K : control.StateSpace, m x p
        Reads the ``p`` outputs of ``G``.

    Returns
    -------
    control.StateSpace, m x m

    Raises
    ------
    ValueError
        If ``K`` does not have one input per output of ``G``, or ``G`` or
        ``K`` is discrete-time or has NaN/inf.
    TypeError
        If ``G`` or ``K`` is not an LTI system.
    """
    import control as ct

    G = as_statespace(G)
    K = as_statespace(K, "K")
    if K.ninputs != G.noutputs:
        raise ValueError(f"K must have {G.noutputs} inputs (one per output of "
                         f"G), got {K.ninputs}")
    return ct.series(G, K)


def jacobian_controller(K, Ja, Jt, *, inputs, outputs):
    """Full controller ``pinv(Jt^T) K pinv(Ja)`` from sensors to actuators.

    Parameters
    ----------
    K : control.StateSpace, n x n
        Controller in the cartesian frame.
    Ja : array_like, shape (ns, n) or None
        Sensor Jacobian (``None``: identity).
    Jt : array_like, shape (na, n)
        Actuator Jacobian.
    inputs, outputs : list of str
        Sensor names (ns) and actuator names (na).

    Returns
    -------
    control.StateSpace, na outputs, ns inputs

    Raises
    ------
    ValueError
        If ``K`` is discrete-time, has NaN/inf or is not square, the
        Jacobians do not have ``n = K.ninputs`` columns, have NaN/inf or no
        full column rank (the message names the dependent struts), or the
        names do not match their numbers.
    TypeError
        If ``K`` is not an LTI system, a Jacobian is not a real array, or
        ``inputs``/``outputs`` is not given (required keywords), is a
        single string or holds non-strings.
    """
    K = as_statespace(K, "K")
    n = K.ninputs
    if K.noutputs != n:
        raise ValueError(f"K must be square, got {K.noutputs} outputs and "
                         f"{K.ninputs} inputs")
    Jt = as_array(Jt, "Jt", ndim=2)
    if Jt.shape[1] != n:
        raise ValueError(f"Jt must have {n} columns (one per channel of K), "
                         f"got shape {Jt.shape}")
    Jt = as_full_rank(Jt, "Jt", rows="strut")
    Tin = None
    if Ja is not None:
        Ja = as_array(Ja, "Ja", ndim=2)
        if Ja.shape[1] != n:
            raise ValueError(f"Ja must have {n} columns (one per channel of "
                             f"K), got shape {Ja.shape}")
        Tin = np.linalg.pinv(as_full_rank(Ja, "Ja", rows="sensor"))
    inputs = as_names(inputs, n if Ja is None else Ja.shape[0], "inputs")
    outputs = as_names(outputs, Jt.shape[0], "outputs")
    return transform(K, np.linalg.pinv(Jt.T), Tin, inputs=inputs, outputs=outputs)


def svd_controller(K, U, V, *, inputs, outputs):
    """Full controller ``V^-H K U^-1[:m]`` from sensors to actuators.

    Parameters
    ----------
    K : control.StateSpace, m x m
        Diagonal controller of the SVD plant.
    U : ndarray, shape (p, p)
    V : ndarray, shape (m, m)
    inputs, outputs : list of str
        Sensor names (p) and actuator names (m).

    Returns
    -------
    control.StateSpace, m outputs, p inputs

    Raises
    ------
    ValueError
        If ``K`` is discrete-time or has NaN/inf, ``U`` or ``V`` is not
        square, finite and invertible, ``V`` is not ``m x m`` for the
        ``m x m`` controller ``K``, ``U`` has fewer than ``m`` rows, or the
        names do not match their numbers.
    TypeError
        If ``K`` is not an LTI system, ``U``, ``V`` are not real arrays, or
        ``inputs``/``outputs`` is not given (required keywords), is a
        single string or holds non-strings.
    """
    from .decouple import _check_invertible

    K = as_statespace(K, "K")
    U = as_square(U, "U", allow_complex=False, stacked=False)
    V = as_square(V, "V", allow_complex=False, stacked=False)
    m = V.shape[0]
    if K.ninputs != m or K.noutputs != m:
        raise ValueError(f"K must be {m} x {m} to match V {V.shape}, got "
                         f"{K.noutputs} x {K.ninputs}")
    if U.shape[0] < m:
        raise ValueError(f"U must be at least {m} x {m}, got {U.shape}")
    _check_invertible(U, "U")
    _check_invertible(V, "V")
    inputs = as_names(inputs, U.shape[0], "inputs")
    outputs = as_names(outputs, m, "outputs")
    return transform(K, np.linalg.inv(V.T), np.linalg.inv(U)[:m, :],
                     inputs=inputs, outputs=outputs)


def close_loop(G, K):
    """Close ``u = -K y`` around the last inputs/outputs of ``G``.

    ``K`` reads the last ``K.ninputs`` outputs of ``G`` and drives its last
    ``K.noutputs`` inputs (negative feedback): the lower LFT ``G.lft(-K)``
    of the report's ``lft(G, -K)``.

    Parameters
    ----------
    G : control.StateSpace
        Plant with exogenous inputs/outputs first, then the control channels.
    K : control.StateSpace
        Controller.

    Returns
    -------
    control.StateSpace
        From the remaining inputs of ``G`` to its remaining outputs, names
        kept.

    Raises
    ------
    ValueError
        If ``K`` leaves no exogenous channel of ``G`` (as many or more
        inputs or outputs), its signal names do not match the channels of
        ``G`` they are connected to, or ``G`` or ``K`` is discrete-time or
        has NaN/inf.
    TypeError
        If ``G`` or ``K`` is not an LTI system.
    """
    G = as_statespace(G)
    K = as_statespace(K, "K")
    nu, ny = K.noutputs, K.ninputs
    if nu >= G.ninputs or ny >= G.noutputs:
        raise ValueError(f"K ({K.noutputs}x{K.ninputs}) leaves no exogenous "
                         f"channel of G ({G.noutputs}x{G.ninputs})")
    g_in, g_out = list(G.input_labels), list(G.output_labels)
    k_in, k_out = list(K.input_labels), list(K.output_labels)
    if k_in != g_out[-ny:] and not all(n.startswith("u[") for n in k_in):
        raise ValueError(f"K's inputs {k_in} do not match G's last outputs "
                         f"{g_out[-ny:]}")
    if k_out != g_in[-nu:] and not all(n.startswith("y[") for n in k_out):
        raise ValueError(f"K's outputs {k_out} do not match G's last inputs "
                         f"{g_in[-nu:]}")
    CL = G.lft(-K, nu=nu, ny=ny)
    return transform(CL, inputs=g_in[:-nu], outputs=g_out[:-ny])
