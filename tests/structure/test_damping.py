import numpy as np
import pytest
import scipy.linalg

from fusevib.core.exceptions import ValidationError
from fusevib.structure import ModalDamping, RayleighDamping, damping_matrix

M = np.diag([2.0, 10.0, 2.0])
K = np.array([[27169.5, -10002.0, 0.0], [-10002.0, 20004.0, -10002.0], [0.0, -10002.0, 27169.5]])


def _modes():
    w2, X = scipy.linalg.eigh(K, M)
    return np.sqrt(w2), X


def test_modal_damping_diagonalises_to_two_zeta_omega():
    omega, X = _modes()
    zeta = np.array([0.01, 0.05, 0.1])
    C = damping_matrix(M, K, ModalDamping(tuple(zeta)))
    np.testing.assert_allclose(C, C.T, atol=0)
    np.testing.assert_allclose(X.T @ C @ X, np.diag(2 * zeta * omega), atol=1e-9)


def test_rayleigh_from_two_modes_hits_both_targets():
    omega, X = _modes()
    spec = RayleighDamping.from_two_modes(omega[0], 0.02, omega[2], 0.05)
    C = damping_matrix(M, K, spec)
    np.testing.assert_allclose(C, spec.alpha * M + spec.beta * K)
    modal = np.diag(X.T @ C @ X) / (2 * omega)
    assert modal[0] == pytest.approx(0.02, rel=1e-12)
    assert modal[2] == pytest.approx(0.05, rel=1e-12)
    np.testing.assert_allclose(spec.ratio_at(omega), modal, rtol=1e-12)


def test_bad_damping_inputs():
    with pytest.raises(ValidationError, match=r"ratios: expected damping ratios in \[0, 1\)"):
        ModalDamping(1.5)
    with pytest.raises(ValidationError, match="expected one ratio for all modes or 3 ratios"):
        damping_matrix(M, K, ModalDamping((0.1, 0.2)))
    with pytest.raises(ValidationError, match="negative Rayleigh coefficient"):
        RayleighDamping.from_two_modes(10.0, 0.5, 100.0, 0.001)
    with pytest.raises(ValidationError, match="different from omega_1"):
        RayleighDamping.from_two_modes(10.0, 0.1, 10.0, 0.1)
