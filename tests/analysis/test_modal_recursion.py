"""The block-diagonal modal recursion kernel against ``scipy.signal.dlsim`` and ``simulate``.

``dlsim`` (a per-sample loop on ``scipy.signal.cont2discrete``'s exact discretisation) is the
independent reference; ``simulate`` is today's per-record kernel. Both must agree with the
stacked-records kernel to 1e-12 of each output's peak.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.signal

from fusevib.analysis.modal_recursion import (
    BLOCK_SAMPLES,
    ModalRecursion,
    block_structure,
)
from fusevib.analysis.transient import Hold, simulate
from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.statespace import StateSpaceModel

DT_S = 1e-3


def _relative(y: np.ndarray, reference: np.ndarray) -> float:
    """Largest difference relative to each output's peak."""
    return float((np.abs(y - reference).max(axis=0) / np.abs(reference).max(axis=0)).max())


def modal_system(
    rng: np.random.Generator, *, general_inputs: bool = False, free_body: bool = False
) -> StateSpaceModel:
    """Random stable modal model: a repeated pair (31.4 rad/s twice), a near-zero frequency
    (0.01 Hz), a rigid-body mode held only by damping (0 rad/s, 2 zeta omega = 0.3 /s), and
    others; states ``q`` then ``dq`` as :func:`fusevib.analysis.modal_reduction.modal_state_space`.
    Two inputs and three outputs reading displacements and velocities, a direct term.
    With ``free_body`` a free rigid-body mode (a defective double pole at 0) is added."""
    omega = np.array([31.4, 31.4, 2 * np.pi * 0.01, 0.0, 5.0, 90.0, 400.0])
    terms = 2 * 0.02 * omega
    terms[3] = 0.3
    if free_body:
        omega, terms = np.append(omega, 0.0), np.append(terms, 0.0)
    n = omega.size
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.diag(omega**2), -np.diag(terms)]])
    b = rng.standard_normal((n, 2))
    B = np.vstack([rng.standard_normal((n, 2)) if general_inputs else np.zeros((n, 2)), b])
    C = rng.standard_normal((3, 2 * n))
    return StateSpaceModel(A, B, C, rng.standard_normal((3, 2)))


def _dlsim(model: StateSpaceModel, hold: Hold, u: np.ndarray, x0: np.ndarray) -> np.ndarray:
    A, B, C, D, _ = scipy.signal.cont2discrete(
        (model.A, model.B, model.C, model.D), DT_S, method=hold.value
    )
    _, y, _ = scipy.signal.dlsim((A, B, C, D, DT_S), u, x0=x0)
    return np.asarray(y)


@pytest.mark.parametrize("general_inputs", [False, True])
@pytest.mark.parametrize("hold", [Hold.ZOH, Hold.FOH])
def test_kernel_equals_dlsim_and_simulate(hold: Hold, general_inputs: bool) -> None:
    """Three records from non-zero initial states, several time blocks, both holds, the
    one-modal-force-per-mode path and the general input path."""
    rng = np.random.default_rng(11)
    model = modal_system(rng, general_inputs=general_inputs)
    n_samples = 3 * BLOCK_SAMPLES + 17
    u = rng.standard_normal((3, n_samples, 2))
    u[:, 0] = 0.0  # the FOH discrete model's state is x - Gamma1 u: equal to x when u[0] = 0
    x0 = rng.standard_normal((3, model.n_states))
    kernel = ModalRecursion.from_continuous(model, DT_S, first_order=hold is Hold.FOH)
    assert (kernel.weights is None) is general_inputs
    y = kernel.run(u, x0)
    assert y.shape == (3, n_samples, 3)
    for r in range(3):
        assert _relative(y[r], _dlsim(model, hold, u[r], x0[r])) < 1e-12
        alone = simulate(model, u[r], dt=DT_S, hold=hold, x0=x0[r]).outputs.values
        assert _relative(y[r], alone) < 1e-12


def test_one_record_with_a_free_rigid_body() -> None:
    """A free rigid-body mode's double pole at z = 1 needs no eigenvectors here: exact."""
    rng = np.random.default_rng(12)
    model = modal_system(rng, free_body=True)
    u = rng.standard_normal((1, 500, 2))
    x0 = rng.standard_normal((1, model.n_states))
    y = ModalRecursion.from_continuous(model, DT_S).run(u, x0)
    assert y.shape == (1, 500, 3)
    assert _relative(y[0], _dlsim(model, Hold.ZOH, u[0], x0[0])) < 1e-12


def test_discrete_block_model_equals_dlsim() -> None:
    """A discrete model with random stable 2 x 2 blocks and two lone real poles (paired into
    one diagonal block), states interleaved, run as it is."""
    rng = np.random.default_rng(13)
    blocks = [0.95 * np.linalg.qr(rng.standard_normal((2, 2)))[0] for _ in range(3)]
    A = np.zeros((8, 8))
    order = rng.permutation(8)
    for k, block in enumerate(blocks):
        index = order[2 * k : 2 * k + 2]
        A[np.ix_(index, index)] = block
    A[order[6], order[6]], A[order[7], order[7]] = 0.5, -0.9
    structure = block_structure(A)
    assert structure is not None
    assert structure.n_blocks == 4
    model = StateSpaceModel(
        A, rng.standard_normal((8, 2)), rng.standard_normal((2, 8)), np.zeros((2, 2)), dt=0.01
    )
    u = rng.standard_normal((2, 300, 2))
    x0 = rng.standard_normal((2, 8))
    y = ModalRecursion.from_discrete(model).run(u, x0)
    for r in range(2):
        _, reference, _ = scipy.signal.dlsim((A, model.B, model.C, model.D, 0.01), u[r], x0=x0[r])
        assert _relative(y[r], reference) < 1e-12


def test_block_structure_and_cost() -> None:
    """Lone states pair with a dummy; a coupling of three states is not modal form."""
    structure = block_structure(np.diag([1.0, 2.0, 3.0]))
    assert structure is not None
    assert structure.first.tolist() == [0, 2]
    assert structure.second.tolist() == [1, 3]
    chain = np.array([[1.0, 1.0, 0.0], [0.0, 1.0, 1.0], [0.0, 0.0, 1.0]])
    assert block_structure(chain) is None
    rng = np.random.default_rng(14)
    model = modal_system(rng)  # 7 modes, 2 inputs, 3 outputs reading q and dq, a direct term
    kernel = ModalRecursion.from_continuous(model, DT_S)
    # 2 m n_b (forcing) + 2 n_b (scaling) + 8 n_b (recursion) + 2 p 2 n_b + 2 p m
    assert kernel.flops_per_sample() == 2 * 2 * 7 + 2 * 7 + 8 * 7 + 2 * 3 * 14 + 2 * 3 * 2


def test_errors(monkeypatch: pytest.MonkeyPatch) -> None:
    rng = np.random.default_rng(15)
    model = modal_system(rng)
    kernel = ModalRecursion.from_continuous(model, DT_S)
    with pytest.raises(ValidationError, match=r"inputs: expected shape \(n_records, n_samples"):
        kernel.run(np.zeros((10, 2)))
    with pytest.raises(ValidationError, match=r"inputs: expected .* got \(1, 10, 3\)"):
        kernel.run(np.zeros((1, 10, 3)))
    with pytest.raises(ValidationError, match=r"x0: expected shape \(2, 14\)"):
        kernel.run(np.zeros((2, 10, 2)), np.zeros((1, 14)))
    coupled = StateSpaceModel(-np.ones((3, 3)), np.ones((3, 1)), np.ones((1, 3)), np.zeros((1, 1)))
    with pytest.raises(ModelError, match="couples more than two states"):
        ModalRecursion.from_continuous(coupled, DT_S)
    with pytest.raises(ValidationError, match="expected a discrete-time model"):
        ModalRecursion.from_discrete(model)
    with pytest.raises(ValidationError, match="dt: expected a positive number"):
        ModalRecursion.from_continuous(model, -1.0)
    monkeypatch.setenv("FUSEVIB_MAX_MEMORY", "1M")
    with pytest.raises(ValidationError, match="fewer records per call"):
        kernel.run(np.zeros((100, 1000, 2)))
    unstable = StateSpaceModel([[0.0, 1.0], [100.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]])
    monkeypatch.delenv("FUSEVIB_MAX_MEMORY")
    with pytest.raises(ModelError, match="overflows"):
        ModalRecursion.from_continuous(unstable, 0.1).run(np.ones((1, 20000, 1)))


def test_records_beyond_one_pass(monkeypatch: pytest.MonkeyPatch) -> None:
    """Five records in passes of two (the last pass holds one): each from its own state."""
    import fusevib.analysis.modal_recursion as modal_recursion

    monkeypatch.setattr(modal_recursion, "RECORDS_PER_PASS", 2)
    rng = np.random.default_rng(16)
    model = modal_system(rng)
    u = rng.standard_normal((5, 100, 2))
    x0 = rng.standard_normal((5, model.n_states))
    y = ModalRecursion.from_continuous(model, DT_S).run(u, x0)
    for r in range(5):
        assert _relative(y[r], _dlsim(model, Hold.ZOH, u[r], x0[r])) < 1e-12
