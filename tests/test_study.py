"""The whole Jacobian-vs-SVD study on both plants (decoupling.study)."""
import numpy as np
import pytest
from numpy.testing import assert_allclose

from decoupling import freqresp, study


@pytest.fixture(scope="module", params=["gravimeter", "stewart"])
def s(request):
    return study.gravimeter() if request.param == "gravimeter" else study.stewart_platform()


def test_closed_loops_are_stable_and_named(s):
    for T in (s.T_cen, s.T_svd):
        assert np.all(np.linalg.eigvals(T.A).real < 0)
        assert T.input_labels == s.T_ol.input_labels
        assert T.output_labels == s.T_ol.output_labels


def test_unit_loop_gain_at_crossover(s):
    wc = 2 * np.pi * s.fc
    for P, K in ((s.Gx, s.K_cen), (s.Gsvd, s.K_svd)):
        L = freqresp(K, wc)[0] @ freqresp(P, wc)[0]
        assert_allclose(np.abs(np.diag(L)), 1.0, rtol=1e-12)


def test_transmissibility_is_one_at_low_frequency_and_reduced_below_fc(s):
    w = 2 * np.pi * np.array([1e-4, s.fc / 4])
    for T in (s.T_ol, s.T_cen, s.T_svd):
        assert_allclose(np.abs(np.diagonal(freqresp(T, w[:1])[0])), 1.0, atol=2e-3)
    ol = np.abs(np.diagonal(freqresp(s.T_ol, w[1:])[0]))
    for T in (s.T_cen, s.T_svd):
        cl = np.abs(np.diagonal(freqresp(T, w[1:])[0]))
        assert np.all(cl < 0.6 * ol)


def test_findings_rank_svd_at_crossover_and_jacobian_far_above(s):
    F = study.findings(s)
    assert F["SVD"]["max Gershgorin radius"] < F["Jacobian"]["max Gershgorin radius"]
    assert (F["Jacobian"]["max Gershgorin radius at 10 fc"]
            < F["SVD"]["max Gershgorin radius at 10 fc"])
    for arch in F.values():
        assert 0 < arch["T reduction at 1 Hz"] < 1


def test_findings_bad_band():
    with pytest.raises(ValueError, match="band"):
        study.findings(study.gravimeter(), band=(2.0, 1.0))
