"""Decoupling and controller design on a user's plant (issue 15).

Each case is checked against an independent reference: a 60-digit mpmath
evaluation of the report's MATLAB formula, numpy's SVD and pseudo-inverse,
python-control's closed-loop poles, or a textbook value (the distillation
column LV model of Skogestad and Postlethwaite), or it gets its clear error.
"""
from __future__ import annotations

import warnings

import control as ct
import mpmath as mp
import numpy as np
import pytest
from numpy.testing import assert_allclose

from decoupling import decouple, design, freqresp, metrics, plants, study

WC = 2 * np.pi * 10


# ---------------------------------------------------------------- helpers
def align_mpmath(H, dps=60):
    """The report's MATLAB formula, in ``dps`` digits (the reference)::

        D  = pinv(real(H' * H));
        H1 = pinv(D * real(H' * diag(exp(j*angle(diag(H*D*H.'))/2))));

    written as ``H1 = Hr (Hr^T Hr)^-1 B`` (equal for full column rank).
    """
    with mp.workdps(dps):
        Hm = mp.matrix([[mp.mpc(complex(x)) for x in row] for row in H])
        p, m = H.shape
        B = mp.matrix(m, m)
        for i in range(m):
            for j in range(m):
                B[i, j] = mp.re(sum(mp.conj(Hm[k, i]) * Hm[k, j] for k in range(p)))
        D = B ** -1
        Hr = mp.matrix(p, m)
        for i in range(p):
            q = sum(Hm[i, k] * D[k, l] * Hm[i, l] for k in range(m) for l in range(m))
            turn = mp.exp(-1j * mp.arg(q) / 2)
            for k in range(m):
                Hr[i, k] = mp.re(turn * Hm[i, k])
        H1 = Hr * (Hr.T * Hr) ** -1 * B
        return np.array([[float(H1[i, j]) for j in range(m)] for i in range(p)])


def align_matlab_float(H):
    """The MATLAB formula in float64, as the package computed it before."""
    R = np.real(H.conj().T @ H)
    D = np.linalg.pinv(R)
    ph = np.exp(1j * np.angle(np.diag(H @ D @ H.T)) / 2)
    return np.linalg.pinv(D @ np.real(H.conj().T @ np.diag(ph)))


def row_error(X, ref):
    """Largest error per row relative to the row's size (rows up to sign)."""
    X = X * np.sign(np.sum(X * ref, axis=1))[:, None]
    return float((np.abs(X - ref).max(axis=1) / np.abs(ref).max(axis=1)).max())


def near_real(rng, p, m, spread):
    """Complex p x m, real up to a phase per row plus 5%, rows scaled."""
    base = (rng.standard_normal((p, m)) * np.exp(1j * rng.uniform(-1, 1, (p, 1)))
            + 0.05 * (rng.standard_normal((p, m)) + 1j * rng.standard_normal((p, m))))
    return np.logspace(0, -spread, p)[:, None] * base


def static_plant(C, pole=1.0):
    """``C / (s/pole + 1)``: a first-order lag times a constant matrix."""
    p, m = np.shape(C)
    return ct.ss(-pole * np.eye(m), pole * np.eye(m), np.asarray(C, float),
                 np.zeros((p, m)))


# ------------------------------------------------ real approximation accuracy
def test_real_approximation_equals_matlab_formula_on_well_conditioned_input():
    rng = np.random.default_rng(11)
    for shape in [(4, 3), (3, 3), (6, 6), (6, 2)]:
        H = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
        ref = align_mpmath(H)
        assert_allclose(decouple.real_approximation(H), ref, rtol=0,
                        atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("spread, tol", [(2, 1e-13), (5, 1e-11), (8, 1e-8)])
def test_real_approximation_rows_of_mixed_units(spread, tol):
    """Rows (sensors) scaled over `spread` decades: each row to `tol` of
    itself against 60 digits; the MATLAB formula in float64 loses
    cond(H)^2 eps."""
    rng = np.random.default_rng(spread)
    worst = 0.0
    for shape in [(4, 3), (3, 3), (6, 6), (5, 3), (2, 2)]:
        H = near_real(rng, *shape, spread)
        worst = max(worst, row_error(decouple.real_approximation(H),
                                     align_mpmath(H)))
    assert worst <= tol


def test_mixed_unit_sensors_issue_case():
    """C = [[1e-6, 1e-7], [10, 100]] / (s + 1): cond 1e8, real up to one phase.

    The real approximation is |c| C (row signs free), the SVD is numpy's
    SVD of |c| C, and the decoupled plant is diagonal at wc, all to
    round-off; the float64 MATLAB formula had the first row 98% wrong.
    """
    C = np.array([[1e-6, 1e-7], [10.0, 100.0]])
    G = static_plant(C)
    wc = 2.0
    c = 1 / (1j * wc + 1)
    H = freqresp(G, wc)[0]
    assert np.linalg.cond(H) > 1e8
    H1 = decouple.real_approximation(H)
    assert row_error(H1, abs(c) * C) < 1e-14
    assert row_error(align_matlab_float(H), abs(c) * C) > 0.5     # the old way
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        U, S, V = decouple.svd_decoupling(G, wc)
    assert_allclose(S, np.linalg.svd(abs(c) * C, compute_uv=False), rtol=1e-12)
    Hd = U.T @ H @ V
    # LAPACK's SVD is normwise accurate: the small channel's radius is
    # eps ||H|| / sigma_min = 2e-9 (the same in 50-digit arithmetic)
    assert metrics.gershgorin_radii(Hd).max() < 1e-8
    assert_allclose(np.abs(np.diag(Hd)), S, rtol=1e-8)      # idem: 6e-10


def test_cond_1e5_sensors_are_exact():
    """The issue's cond 1e5 case: was off by 2e-7, now round-off."""
    C = np.array([[1e-3, 1e-4], [10.0, 100.0]])
    c = 1 / (1j * 3.0 + 1)
    H = c * C
    assert row_error(align_matlab_float(H), abs(c) * C) > 1e-8
    assert row_error(decouple.real_approximation(H), abs(c) * C) < 1e-14


def test_rank_deficient_response_raises_although_its_real_stack_is_full_rank():
    """G(s) = [1, 1]^T [1/(s+1), 1/(s^2+s+1)]: complex rank 1 at every s
    (sigma_min / sigma_max ~ 1e-17), but [Re H; Im H] has full rank, so
    real(H^H H) was invertible and the old code passed with a warning."""
    num = [[[1.0], [1.0, 0.5]], [[1.0], [1.0, 0.5]]]
    den = [[[1.0, 1.0], [1.0, 1.0, 1.0]], [[1.0, 1.0], [1.0, 1.0, 1.0]]]
    G = ct.ss(ct.tf(num, den))
    H = freqresp(G, 1.0)[0]
    sv = np.linalg.svd(H, compute_uv=False)
    assert sv[1] < 1e-15 * sv[0]
    assert np.linalg.cond(np.vstack([H.real, H.imag])) < 10
    with pytest.raises(ValueError, match="singular.*smallest singular value"):
        decouple.real_approximation(H)
    with pytest.raises(ValueError, match=r"wc=1 rad/s.*singular"):
        decouple.svd_decoupling(G, 1.0)


def test_gravimeter_with_struts_on_one_line_raises():
    with pytest.raises(ValueError, match="singular"):
        decouple.svd_decoupling(plants.gravimeter(la=0.0), WC)


# -------------------------------------------------------------- wc = 0
def test_static_decoupling_at_zero_frequency():
    """G(0) is real: the SVD at wc = 0 is numpy's SVD of G(0)."""
    rng = np.random.default_rng(3)
    C = rng.standard_normal((3, 2))
    U, S, V = decouple.svd_decoupling(static_plant(C, pole=5.0), 0.0)
    assert_allclose(S, np.linalg.svd(C, compute_uv=False), rtol=1e-13)
    assert_allclose(U[:, :2] @ np.diag(S) @ V.T, C, atol=1e-13)


def test_zero_frequency_on_a_pole_or_a_round_off_dc_gain_raises():
    integrator = ct.ss(np.zeros((2, 2)), np.eye(2), np.eye(2), np.zeros((2, 2)))
    with pytest.raises(ValueError, match="omega|wc"):
        decouple.svd_decoupling(integrator, 0.0)
    # accelerometers on a suspended body: G(0) = 0 up to round-off (1e-18)
    with pytest.raises(ValueError, match=r"wc=0 rad/s is zero up to round-off"):
        decouple.svd_decoupling(plants.gravimeter(), 0.0)
    with pytest.raises(ValueError, match="wc"):
        decouple.svd_decoupling(plants.gravimeter(), -1.0)


# ------------------------------------------------- signs of the controller
def closed_loop_poles(G, K):
    """Poles of u = -K y around G, from python-control (the reference)."""
    return ct.feedback(ct.series(K, G), np.eye(G.noutputs)).poles()


def test_negative_plant_gets_a_negative_gain_and_a_stable_loop():
    G = ct.ss(ct.tf([-2.0], [1.0, 1.0]))
    wc, w0 = 0.5, 0.05                            # G(j wc): phase 153 deg
    K = design.diagonal_controller(G, wc, w0)
    assert K.C[0, 0] < 0
    L = freqresp(K, wc)[0] @ freqresp(G, wc)[0]
    assert_allclose(np.abs(L), 1.0, rtol=1e-12)
    assert np.all(closed_loop_poles(G, K).real < 0)
    # the gain of the wrong sign (what the package gave) is unstable
    K_wrong = ct.ss(K.A, K.B, -K.C, K.D)
    assert np.any(closed_loop_poles(G, K_wrong).real > 0)


DISTILLATION_G0 = np.array([[87.8, -86.4], [108.2, -109.6]])


def distillation_column():
    """LV model: G(s) = G0 / (75 s + 1) (Skogestad and Postlethwaite, 3.4)."""
    return static_plant(DISTILLATION_G0, pole=1 / 75)


def test_distillation_column_rga_is_the_textbook_value():
    lam = metrics.rga(DISTILLATION_G0)
    assert round(float(lam[0, 0]), 1) == 35.1
    # 2x2 identity: lambda_11 = 1 / (1 - g12 g21 / (g11 g22))
    g = DISTILLATION_G0
    assert_allclose(lam[0, 0], 1 / (1 - g[0, 1] * g[1, 0] / (g[0, 0] * g[1, 1])),
                    rtol=1e-13)
    assert_allclose(lam, [[lam[0, 0], 1 - lam[0, 0]], [1 - lam[0, 0], lam[0, 0]]],
                    rtol=1e-12)


def test_distillation_column_diagonal_control_is_stable():
    """G_22(j wc) = -109.6 / (75 j wc + 1): its loop gets a negative gain,
    and the diagonal loops on the full plant are stable (python-control)."""
    G = distillation_column()
    wc, w0 = 0.01, 0.001                          # [rad/min]; G_ii: -37 deg
    K = design.diagonal_controller(G, wc, w0)
    assert K.C[0, 0] > 0 and K.C[1, 1] < 0
    d = np.diagonal(freqresp(K, wc)[0] @ freqresp(G, wc)[0])
    assert_allclose(np.abs(d), 1.0, rtol=1e-12)
    assert np.all(closed_loop_poles(G, K).real < 0)
    K_old = ct.ss(K.A, K.B, np.abs(K.C), K.D)            # both gains positive
    assert np.any(closed_loop_poles(G, K_old).real > 0)


def test_phase_near_90_degrees_warns_that_the_sign_is_ambiguous():
    G = ct.ss(ct.tf([1.0], [1.0, 0.1]))          # phase -84 deg at 1 rad/s
    with pytest.warns(RuntimeWarning, match=r"sign of the gain is ambiguous.*\[0\]"):
        K = design.diagonal_controller(G, 1.0, 0.01)
    assert_allclose(abs(freqresp(K, 1.0)[0, 0, 0] * freqresp(G, 1.0)[0, 0, 0]),
                    1.0, rtol=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        design.diagonal_controller(G, 0.1, 0.01)        # phase -45 deg: clear


def test_channel_zero_up_to_round_off_gets_the_zero_channel_error():
    exact = ct.ss([], [], [], [[0.0, 1.0], [1.0, 1.0]])
    roundoff = ct.ss([], [], [], [[4e-17, 1.0], [1.0, 1.0]])
    msgs = []
    for G in (exact, roundoff):
        with pytest.raises(ValueError, match=r"zero diagonal element at wc.*\[0\]") as e:
            design.diagonal_controller(G, 1.0, 0.1)
        msgs.append(str(e.value))
    assert msgs[0] == msgs[1]
    # a weak but real channel (1e-6 of the largest entry) is kept
    K = design.diagonal_controller(ct.ss([], [], [], [[1e-6, 1.0], [1.0, 1.0]]),
                                   1.0, 0.1)
    assert_allclose(abs(K.C[0, 0]), np.hypot(1, 10) / 1e-6, rtol=1e-12)


# ---------------------------------------------------------------- metrics
def test_rga_of_non_square_plant_is_skogestads_pseudo_inverse_form():
    rng = np.random.default_rng(5)
    for shape in [(4, 3), (3, 5)]:
        H = rng.standard_normal((7,) + shape) + 1j * rng.standard_normal((7,) + shape)
        L = metrics.rga(H)
        ref = H * np.swapaxes(np.linalg.pinv(H), -1, -2)
        assert_allclose(L, ref, rtol=1e-11, atol=1e-12)
        axis = -2 if shape[0] > shape[1] else -1   # columns (tall) / rows (wide)
        assert_allclose(L.sum(axis=axis), 1.0, atol=1e-12)
        assert metrics.rga_number(H).shape == (7,)
    with pytest.raises(ValueError, match="singular"):
        metrics.rga(np.ones((4, 3)))                  # rank 1 < 3


def test_stack_with_one_singular_frequency_is_nan_there_and_exact_elsewhere():
    rng = np.random.default_rng(6)
    H = rng.standard_normal((5, 3, 3)) + 1j * rng.standard_normal((5, 3, 3))
    H[3] = np.array([[1.0, 2.0, 0.0], [2.0, 4.0, 0.0], [0.0, 0.0, 1.0]])  # rank 2
    with pytest.warns(RuntimeWarning, match=r"singular at index \(3,\)"):
        L = metrics.rga(H)
    assert np.all(np.isnan(L[3]))
    good = [0, 1, 2, 4]
    assert_allclose(L[good], H[good] * np.swapaxes(np.linalg.inv(H[good]), -1, -2),
                    rtol=1e-12)
    with pytest.warns(RuntimeWarning):
        r = metrics.rga_number(H)
    assert np.isnan(r[3]) and np.all(np.isfinite(r[good]))
    # Gershgorin: a zero diagonal element at frequency 2, row 1
    H[2, 1, 1] = 0.0
    with pytest.warns(RuntimeWarning, match=r"zero diagonal element at index \(2, 1\)"):
        z = metrics.gershgorin_radii(H)
    A = np.abs(H)
    ref = (A.sum(axis=-1) - np.diagonal(A, axis1=1, axis2=2)) \
        / np.where(np.diagonal(A, axis1=1, axis2=2) == 0, np.nan,
                   np.diagonal(A, axis1=1, axis2=2))
    assert_allclose(z, ref, rtol=1e-13)
    assert np.isnan(z[2, 1]) and np.isfinite(z).sum() == z.size - 1


def test_everything_singular_or_a_single_matrix_still_raises():
    with pytest.raises(ValueError, match="singular"):
        metrics.rga(np.ones((4, 2, 2)))
    with pytest.raises(ValueError, match="singular"):
        metrics.rga(np.ones((2, 2)))
    with pytest.raises(ValueError, match="zero diagonal"):
        metrics.gershgorin_radii(np.zeros((3, 2, 2)))


# ---------------------------------------------- study with default names
def _unnamed(G):
    return ct.ss(G.A, G.B, G.C, G.D)


def test_compare_architectures_matches_default_names_by_position():
    m = plants.gravimeter_model()
    G, Gd = m.statespace(), m.statespace(disturbances=True)
    ref = study.compare_architectures(G, Gd, m.J_sensors, m.J_actuators, fc=10.0)
    got = study.compare_architectures(_unnamed(G), _unnamed(Gd), m.J_sensors,
                                      m.J_actuators, fc=10.0)
    w = 2 * np.pi * np.array([1.0, 10.0, 50.0])
    for a, b in [(got.T_svd, ref.T_svd), (got.T_cen, ref.T_cen), (got.T_ol, ref.T_ol)]:
        assert_allclose(freqresp(a, w), freqresp(b, w), rtol=1e-12, atol=1e-15)
    assert_allclose(got.S, ref.S, rtol=1e-13)


def test_compare_architectures_says_signals_are_matched_by_name():
    m = plants.gravimeter_model()
    G = m.statespace()
    Gd = ct.ss(m.statespace(disturbances=True),
               inputs=["Dx", "Dy", "Rz", "a", "b", "c"])
    with pytest.raises(ValueError, match="matched by name.*default names"):
        study.compare_architectures(G, Gd, m.J_sensors, m.J_actuators, fc=10.0)
    # default names but the wrong number of outputs for a match by position
    Gd7 = _unnamed(m.statespace(disturbances=True))
    with pytest.raises(ValueError, match="matched by position"):
        study.compare_architectures(_unnamed(G), Gd7[:5, :], m.J_sensors,
                                    m.J_actuators, fc=10.0)
