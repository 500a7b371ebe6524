"""pLSCF poles and LSFD shapes against a mass-spring system solved independently."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from fusevib.analysis.frequency import FrfQuantity
from fusevib.core.exceptions import ValidationError
from fusevib.gvt.lscf import (
    RESIDUAL_POWERS,
    damping_ratio,
    lscf_poles,
    lsfd,
    natural_frequency_hz,
    physical,
    sampling_time,
)
from fusevib.gvt.modeset import mac

# Three masses in a chain, proportional damping C = a M + b K.
M = np.diag([2.0, 1.5, 1.0])
K = 1.0e5 * np.array([[3.0, -1.5, 0.0], [-1.5, 2.5, -1.0], [0.0, -1.0, 1.0]])
C = 1.0 * M + 2.0e-4 * K
F = np.linspace(1.0, 150.0, 300)


def exact_poles() -> tuple[np.ndarray, np.ndarray]:
    """Upper-half-plane poles (rad/s) and displacement shapes from the first-order eig."""
    n = M.shape[0]
    state = np.block(
        [[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]]
    )
    lam, vec = scipy.linalg.eig(state)
    keep = lam.imag > 0
    order = np.argsort(np.abs(lam[keep]))
    return lam[keep][order], vec[:n, keep][:, order]


def receptance(columns: list[int]) -> np.ndarray:
    """(K - w^2 M + i w C)^-1 at F, the given force columns: shape (n_f, 3, len(columns))."""
    return np.stack(
        [np.linalg.solve(K - w**2 * M + 1j * w * C, np.eye(3)[:, columns]) for w in 2 * np.pi * F]
    )


def test_poles_converge_to_the_exact_ones():
    lam, _ = exact_poles()
    (result,) = lscf_poles(F, receptance([0]), [20])
    found = result.poles[physical(result.poles, F[0], F[-1])]
    nearest = found[np.argmin(np.abs(found[:, None] - lam[None, :]), axis=0)]
    assert np.max(np.abs(nearest - lam) / np.abs(lam)) < 1e-6
    fn = natural_frequency_hz(nearest)
    np.testing.assert_allclose(fn, np.abs(lam) / (2 * np.pi), rtol=1e-6)
    np.testing.assert_allclose(damping_ratio(nearest), -lam.real / np.abs(lam), rtol=1e-5)


def test_poly_reference_participation_factors_are_the_mode_shape_at_the_references():
    # With references at DOFs 0 and 2, H = sum psi l^T / (iw - lambda) + c.c. and, by
    # reciprocity, l_r is proportional to the mode shape at DOFs 0 and 2.
    lam, shapes = exact_poles()
    (result,) = lscf_poles(F, receptance([0, 2]), [12])
    keep = physical(result.poles, F[0], F[-1])
    poles, participation = result.poles[keep], result.participation[:, keep]
    for r in range(3):
        k = int(np.argmin(np.abs(poles - lam[r])))
        assert abs(poles[k] - lam[r]) / abs(lam[r]) < 1e-6
        assert mac(participation[:, k], shapes[[0, 2], r])[0, 0] > 0.999999


def test_lsfd_recovers_the_residues_from_exact_poles():
    lam, shapes = exact_poles()
    H = receptance([0])
    fit = lsfd(F, H, lam, np.ones((1, 3)))
    # Residue of mode r in H[:, :, 0]: x_r x_r[0] / (2 i omega_d a_r) in modal scaling; the
    # independent check is the MAC with the eigenvectors and the reconstruction of H.
    assert np.all(np.diag(mac(fit.shapes, shapes)) > 0.999999)
    iw = 2j * np.pi * F[:, None]
    model = (fit.shapes[None] / (iw - lam)[:, None, :]).sum(axis=2)
    model += (fit.shapes.conj()[None] / (iw - lam.conj())[:, None, :]).sum(axis=2)
    model += fit.residuals[0, :, 0] / (iw) ** 2 + fit.residuals[1, :, 0]
    np.testing.assert_allclose(model, H[:, :, 0], rtol=0, atol=1e-9 * np.abs(H).max())
    np.testing.assert_allclose(fit.residuals, 0.0, atol=1e-9 * np.abs(H).max())


def test_physical_rule():
    poles = np.array([-1 + 10j, -1 - 10j, 1 + 10j, -1 + 1e4j, -1 + 0j, np.nan + 1j])
    assert physical(poles, 0.5, 100.0).tolist() == [True, False, False, False, False, False]


def test_residual_powers_follow_the_quantity():
    assert RESIDUAL_POWERS[FrfQuantity.RECEPTANCE] == (-2, 0)
    assert RESIDUAL_POWERS[FrfQuantity.ACCELERANCE] == (0, 2)
    assert sampling_time(500.0) == 1.0e-3


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"orders": [0]}, "orders: expected orders >= 1"),
        ({"orders": [500]}, "orders: order 500 needs more frequencies"),
    ],
)
def test_bad_orders(kwargs, match):
    with pytest.raises(ValidationError, match=match):
        lscf_poles(F, receptance([0]), **kwargs)


def test_bad_shapes():
    with pytest.raises(ValidationError, match="H: expected shape"):
        lscf_poles(F, np.ones((3, 2, 1)), [4])
    with pytest.raises(ValidationError, match="frequencies_hz: expected at least 2"):
        lscf_poles(F[::-1], receptance([0]), [4])
    with pytest.raises(ValidationError, match="fmax_hz: expected a positive"):
        sampling_time(0.0)
