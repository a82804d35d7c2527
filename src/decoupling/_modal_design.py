"""The modal controller, and a diagonal lead controller for position sensors.

Re-exported by :mod:`decoupling.design`.
"""
from __future__ import annotations

import numpy as np

from ._freqresp import freqresp
from ._lti import transform
from ._validate import as_array, as_names, as_positive, as_statespace

__all__ = ["modal_controller", "lead_controller"]


def modal_controller(K, Tin, Tout, *, inputs, outputs):
    """Full controller ``Tin K Tout`` (``Bm^-1 K Cm^-1``), sensors to actuators.

    Parameters
    ----------
    K : control.StateSpace, k x k
        Diagonal controller of the modal plant (from
        :func:`decoupling.decouple.modal_decoupled_plant`).
    Tin : array_like, shape (m, k)
        ``Bm^-1`` from :func:`decoupling.decouple.modal_decoupling`.
    Tout : array_like, shape (k, p)
        ``Cm^-1`` from :func:`decoupling.decouple.modal_decoupling`.
    inputs, outputs : list of str
        Sensor names (p) and actuator names (m).

    Returns
    -------
    control.StateSpace, m outputs, p inputs
        To be closed as ``u = -K_full y`` (:func:`decoupling.design.close_loop`).

    Raises
    ------
    ValueError
        If ``K`` is discrete-time, has NaN/inf or is not ``k x k`` for the
        ``k`` columns of ``Tin``, ``Tin`` or ``Tout`` has NaN/inf or
        ``Tout`` does not have ``k`` rows, or the names do not match their
        numbers.
    TypeError
        If ``K`` is not an LTI system, ``Tin``/``Tout`` are not real arrays,
        or ``inputs``/``outputs`` is not given (required keywords), is a
        single string or holds non-strings.
    """
    K = as_statespace(K, "K")
    Tin = as_array(Tin, "Tin", ndim=2)
    Tout = as_array(Tout, "Tout", ndim=2)
    k = Tin.shape[1]
    if K.ninputs != k or K.noutputs != k:
        raise ValueError(f"K must be {k} x {k} to match Tin {Tin.shape}, got "
                         f"{K.noutputs} x {K.ninputs}")
    if Tout.shape[0] != k:
        raise ValueError(f"Tout must have {k} rows (one per mode), got shape "
                         f"{Tout.shape}")
    inputs = as_names(inputs, Tout.shape[1], "inputs")
    outputs = as_names(outputs, Tin.shape[0], "outputs")
    return transform(K, Tin, Tout, inputs=inputs, outputs=outputs)


def lead_controller(G, wc, *, phase=50.0, rolloff=10.0):
    """Diagonal lead controller with unit loop gain at ``wc``.

    ``K_i(s) = g_i (1 + s/wz) / ((1 + s/wp) (1 + s/wr))`` with
    ``wz = wc / sqrt(a)``, ``wp = wc sqrt(a)``,
    ``a = (1 + sin phase) / (1 - sin phase)`` (the lead's largest phase,
    at ``wc``), a roll-off pole ``wr = rolloff wc`` (the controller is
    strictly proper) and ``g_i`` such that ``|K_i(j wc) G_ii(j wc)| = 1``,
    of the sign that makes the real part of ``g_i G_ii(j wc)`` negative.
    The design assumes the crossover on the mass line, above the modes,
    where a position plant's phase is near -180 degrees; a channel whose
    sign a decoupling flipped (the SVD's sign convention makes
    ``Gsvd(j wc)`` positive) gets a negative gain. For plants whose sensors
    measure positions (``G_ii ~ 1/s^2`` above the modes), where the
    report's low-pass controller (:func:`decoupling.design.diagonal_controller`)
    would leave a loop phase near -270 degrees at the crossover.

    Parameters
    ----------
    G : control.StateSpace
        Square (decoupled) plant, ``n x n``.
    wc : float
        Crossover frequency [rad/s], > 0.
    phase : float
        Phase lead of the lead part at ``wc`` [deg], in ``(0, 90)``; the
        roll-off pole takes ``atan(1/rolloff)`` of it back.
    rolloff : float
        Roll-off pole as a multiple of ``wc`` [-], > 1.

    Returns
    -------
    control.StateSpace
        ``2 n`` states; inputs named after ``G``'s outputs, outputs after
        ``G``'s inputs.

    Raises
    ------
    ValueError
        If ``G`` is discrete-time, has NaN/inf or is not square, ``wc`` is
        not positive and finite, ``phase`` is not in ``(0, 90)``,
        ``rolloff`` is not above 1, ``j wc`` is a pole of ``G``, or a
        diagonal element of ``G(j wc)`` is zero.
    TypeError
        If ``G`` is not an LTI system, or ``wc``, ``phase`` or ``rolloff``
        is not a real number.

    Examples
    --------
    >>> import control as ct
    >>> K = lead_controller(ct.ss(ct.tf([-1.0], [1.0, 0.0, 0.0])), 10.0)
    >>> round(float(abs(K(10j) * -1 / (10j) ** 2)), 12)
    1.0
    """
    import control as ct

    G = as_statespace(G)
    if G.ninputs != G.noutputs:
        raise ValueError(f"G must be square, got {G.noutputs} outputs and "
                         f"{G.ninputs} inputs")
    wc = as_positive(wc, "wc")
    phase = as_positive(phase, "phase")
    if phase >= 90:
        raise ValueError(f"phase must be in (0, 90) degrees, got {phase:g}")
    rolloff = as_positive(rolloff, "rolloff")
    if rolloff <= 1:
        raise ValueError(f"rolloff must be > 1 (a multiple of wc), got "
                         f"{rolloff:g}")
    h = np.diagonal(freqresp(G, wc)[0])
    d = np.abs(h)
    if np.any(d == 0):
        raise ValueError(f"G has a zero diagonal element at wc: "
                         f"{np.flatnonzero(d == 0).tolist()}")
    sp = np.sin(np.deg2rad(phase))
    a = (1 + sp) / (1 - sp)
    wz, wp, wr = wc / np.sqrt(a), wc * np.sqrt(a), rolloff * wc
    # |lead(j wc)| = sqrt(a), |roll-off(j wc)| = 1 / sqrt(1 + 1/rolloff^2)
    g = np.where(h.real > 0, -1.0, 1.0) * np.sqrt(1 + rolloff ** -2) / (
        np.sqrt(a) * d)
    n = G.ninputs
    A = np.zeros((2 * n, 2 * n))
    B = np.zeros((2 * n, n))
    C = np.zeros((n, 2 * n))
    for i in range(n):
        # lead: x1' = -wp x1 + e, v = c1 x1 + d1 e; roll-off: x2' = wr (v - x2)
        c1, d1 = g[i] * (1 - wp / wz) * wp, g[i] * wp / wz
        A[2 * i:2 * i + 2, 2 * i:2 * i + 2] = [[-wp, 0.0], [wr * c1, -wr]]
        B[2 * i:2 * i + 2, i] = [1.0, wr * d1]
        C[i, 2 * i + 1] = 1.0
    return ct.ss(A, B, C, np.zeros((n, n)), inputs=list(G.output_labels),
                 outputs=list(G.input_labels), name="K")
