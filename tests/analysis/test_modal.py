import numpy as np
import pytest
import scipy.sparse as sp

from fusevib.analysis.modal import characteristic_polynomial, modal_analysis
from fusevib.core.exceptions import ModelError
from fusevib.core.structural import StructuralModel
from fusevib.structure import GROUND, Dashpot, Spring, lumped_model
from tests.conftest import symmetric_3dof_eigenvalues, symmetric_mode_ratio


def test_frequencies_match_closed_form(preset):
    modal = modal_analysis(preset.model)
    np.testing.assert_allclose(
        modal.natural_frequencies_rad_s**2, symmetric_3dof_eigenvalues(), rtol=1e-12
    )
    np.testing.assert_allclose(
        modal.natural_frequencies_hz, modal.natural_frequencies_rad_s / (2 * np.pi)
    )


def test_frequencies_are_roots_of_independently_built_polynomial(preset):
    # det(K - lambda M) sampled at 4 points and interpolated by a cubic: an independent
    # construction of the characteristic polynomial.
    M, K = preset.model.M, preset.model.K
    lam = np.array([0.0, 5000.0, 15000.0, 30000.0])
    det = [np.linalg.det(K - x * M) for x in lam]
    coefficients = np.polyfit(lam, det, 3)
    roots = np.sort(np.roots(coefficients).real)
    modal = modal_analysis(preset.model)
    np.testing.assert_allclose(modal.natural_frequencies_rad_s, np.sqrt(roots), rtol=1e-9)


def test_characteristic_polynomial_equals_thesis_eq_2_5(preset):
    # Thesis Eq. 2.5: -40 w^3 + 1166796 w^2 - 9155651998.5 w + 9330513554565 (w standing for
    # omega^2). Exact rational values from Table 1, so the comparison is to round-off.
    thesis = np.array([-40.0, 1166796.0, -9155651998.5, 9330513554565.0])
    np.testing.assert_allclose(characteristic_polynomial(preset.model), thesis, rtol=1e-12)


def test_mode_shapes_mass_normalised_and_shaped(preset):
    modal = modal_analysis(preset.model)
    X = modal.mode_shapes
    np.testing.assert_allclose(X.T @ preset.model.M @ X, np.eye(3), atol=1e-12)
    lam = symmetric_3dof_eigenvalues()
    # Mode 1 and 3 symmetric (x1 = x3) with x2/x1 from the equation of motion; mode 2 antisymmetric.
    for r in (0, 2):
        assert X[0, r] == pytest.approx(X[2, r], rel=1e-12)
        assert X[1, r] / X[0, r] == pytest.approx(symmetric_mode_ratio(lam[r]), rel=1e-10)
    assert X[0, 1] == pytest.approx(-X[2, 1], rel=1e-12)
    assert abs(X[1, 1]) < 1e-12
    # The thesis's reference README: actual shapes [1, 2.478, 1], [1, 0, -1], [1, -0.161, 1].
    assert X[1, 0] / X[0, 0] == pytest.approx(2.478, abs=5e-4)
    assert X[1, 2] / X[0, 2] == pytest.approx(-0.161, abs=5e-4)
    assert np.all(X[np.argmax(np.abs(X), axis=0), range(3)] > 0)


def test_modal_damping_ratios_and_damped_frequencies(preset):
    modal = modal_analysis(preset.model)
    assert modal.classically_damped
    np.testing.assert_allclose(modal.damping_ratios, 0.05, rtol=1e-10)
    np.testing.assert_allclose(
        modal.damped_frequencies_rad_s, modal.natural_frequencies_rad_s * np.sqrt(1 - 0.05**2)
    )


def test_non_classical_damping_from_complex_poles():
    # One DOF with a dashpot: zeta = c / (2 sqrt(k m)) exactly.
    k, m, c = 400.0, 4.0, 8.0
    one = lumped_model(
        masses={"a": m}, springs=[Spring("a", GROUND, k)], dashpots=[Dashpot("a", GROUND, c)]
    )
    modal = modal_analysis(one)
    assert modal.damping_ratios[0] == pytest.approx(c / (2 * np.sqrt(k * m)), rel=1e-12)
    # A dashpot on one mass of a two-mass chain is not proportional damping.
    two = lumped_model(
        masses={"a": 1.0, "b": 1.0},
        springs=[Spring("a", GROUND, 100.0), Spring("a", "b", 100.0)],
        dashpots=[Dashpot("b", GROUND, 1.0)],
    )
    modal2 = modal_analysis(two)
    assert not modal2.classically_damped
    assert np.all((modal2.damping_ratios > 0) & (modal2.damping_ratios < 0.1))


def test_free_free_chain_has_a_rigid_mode_and_sparse_path_agrees():
    n = 30
    K = sp.diags([-np.ones(n - 1), 2 * np.ones(n), -np.ones(n - 1)], [-1, 0, 1]).tolil()
    K[0, 0] = K[n - 1, n - 1] = 1.0
    model_sparse = StructuralModel(M=sp.eye(n), K=sp.csr_array(K))
    model_dense = StructuralModel(M=np.eye(n), K=K.toarray())
    sparse_modes = modal_analysis(model_sparse, n_modes=5)
    dense_modes = modal_analysis(model_dense)
    # Closed form for a free-free unit chain: omega_j^2 = 4 sin^2(j pi / (2 n)).
    exact = 2 * np.sin(np.arange(5) * np.pi / (2 * n))
    np.testing.assert_allclose(sparse_modes.natural_frequencies_rad_s, exact, atol=1e-7)
    np.testing.assert_allclose(dense_modes.natural_frequencies_rad_s[:5], exact, atol=1e-7)


def test_overdamped_mode_is_reported():
    heavy = lumped_model(
        masses={"a": 1.0}, springs=[Spring("a", GROUND, 1.0)], dashpots=[Dashpot("a", GROUND, 5.0)]
    )
    with pytest.raises(ModelError, match="mode 1 is critically or over-damped"):
        modal_analysis(heavy)
    non_classical = lumped_model(
        masses={"a": 1.0, "b": 1.0},
        springs=[Spring("a", GROUND, 1.0), Spring("a", "b", 1.0)],
        dashpots=[Dashpot("b", GROUND, 50.0)],
    )
    with pytest.raises(ModelError, match="modes overdamped"):
        modal_analysis(non_classical)


def test_sparse_solver_non_convergence_is_a_model_error(monkeypatch):
    """ARPACK giving up (as on a 1e9 m wing) is reported as the model's scaling, not a crash."""
    import scipy.sparse.linalg

    def no_convergence(*args, **kwargs):
        raise scipy.sparse.linalg.ArpackNoConvergence(
            "No convergence", np.zeros(0), np.zeros((0, 0))
        )

    monkeypatch.setattr(scipy.sparse.linalg, "eigsh", no_convergence)
    n = 6
    K = sp.diags_array([2.0] * n) - sp.diags_array([1.0] * (n - 1), offsets=1)
    K = sp.csr_array(K + K.T - sp.diags_array([2.0] * n))
    model = StructuralModel(M=sp.eye_array(n, format="csr"), K=K, C=sp.csr_array((n, n)))
    with pytest.raises(
        ModelError, match=r"model: the sparse eigen-solver \(ARPACK\) did not converge"
    ):
        modal_analysis(model, n_modes=2)
