import warnings

import numpy as np
import pytest

from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.identification.estimator import SubspaceID
from fusevib.identification.metrics import compare
from fusevib.identification.pem import Criterion, keep_stable, refine

from .conftest import DT_3DOF_S, noisy, three_dof


@pytest.fixture(scope="module")
def poor_start() -> tuple[object, ...]:
    """A deliberately short horizon (20) gives a biased subspace estimate of the fuselage case."""
    rng = np.random.default_rng(3)
    system = three_dof(outputs=(1,))
    u, u_val = rng.standard_normal((8000, 2)), rng.standard_normal((8000, 2))
    y, y_val = noisy(system.simulate(u), 40, rng), noisy(system.simulate(u_val), 40, rng)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        est = SubspaceID(order=4, horizon=20).fit(u, y, dt=DT_3DOF_S)
    return est, u, y, u_val, y_val


@pytest.mark.parametrize("criterion", list(Criterion))
def test_refinement_reaches_the_noise_floor_from_a_biased_start(
    criterion: Criterion, poor_start: tuple[object, ...]
) -> None:
    est, u, y, u_val, y_val = poor_start
    start = compare(est.model_, u_val, y_val).fit_percent["y1"]  # type: ignore[attr-defined]
    result = refine(est.model_, u, y, criterion=criterion, x0=est.x0_[0])  # type: ignore[attr-defined]
    assert result.cost_after < result.cost_before
    assert np.all(np.abs(result.model.poles()) < 1.0)
    refined = compare(result.model, u_val, y_val).fit_percent["y1"]
    assert start < 97.0 < 98.8 < refined  # 40 dB noise caps the fit at 99 %
    if criterion is Criterion.PREDICTION:
        assert result.model.K is not None


def test_refine_rejects_continuous_models(poor_start: tuple[object, ...]) -> None:
    est, u, y, _, _ = poor_start
    with pytest.raises(ValidationError, match="expected a discrete-time model"):
        refine(est.model_.replace(dt=None), u, y)  # type: ignore[attr-defined]


def test_refinement_over_several_records_keeps_one_initial_state_each(
    poor_start: tuple[object, ...],
) -> None:
    est, u, y, _, _ = poor_start
    halves_u = [u[:4000], u[4000:]]  # type: ignore[index]
    halves_y = [y[:4000], y[4000:]]  # type: ignore[index]
    result = refine(est.model_, halves_u, halves_y, max_evaluations=40)  # type: ignore[attr-defined]
    assert len(result.x0) == 2
    assert result.cost_after < result.cost_before
    with pytest.raises(ValidationError, match="x0: expected 2 initial states, got 1"):
        refine(est.model_, halves_u, halves_y, x0=[np.zeros(4)])  # type: ignore[attr-defined]


def test_a_start_whose_normal_equations_overflow_is_refused_by_name() -> None:
    # A pole at 2 over 1,020 samples: the response 1e-3 2^k stays below 1.8e308 (the largest
    # is about 5.6e303), but the Gram of its derivative in the pole, the sum over k of
    # (1e-3 k 2^(k-1))^2, exceeds it, so no Gauss-Newton step exists.
    model = StateSpaceModel(
        np.array([[2.0]]), np.ones((1, 1)), np.ones((1, 1)), np.zeros((1, 1)), dt=1.0
    )
    u = np.zeros((1020, 1))
    u[0] = 1e-3
    with pytest.raises(ModelError, match="model: the normal equations of the starting model"):
        refine(model, u, np.zeros((1020, 1)), stable=False, estimate_x0=False)


def test_a_stable_start_is_refined_stable_under_the_simulation_criterion() -> None:
    inside = StateSpaceModel(
        np.diag([0.9, -0.5]), np.ones((2, 1)), np.ones((1, 2)), np.zeros((1, 1)), dt=1.0
    )
    on_circle = inside.replace(A=np.diag([1.0, 0.5]))  # an integrator
    outside = inside.replace(A=np.diag([1.2, 0.5]))
    assert keep_stable(inside, Criterion.SIMULATION, requested=False)
    assert not keep_stable(inside, Criterion.PREDICTION, requested=False)
    assert not keep_stable(on_circle, Criterion.SIMULATION, requested=False)
    assert not keep_stable(outside, Criterion.SIMULATION, requested=False)
    assert keep_stable(outside, Criterion.PREDICTION, requested=True)


def test_keep_stable_refuses_a_continuous_model() -> None:
    model = StateSpaceModel(-np.eye(1), np.ones((1, 1)), np.ones((1, 1)), np.zeros((1, 1)))
    with pytest.raises(ValidationError, match="model: expected a discrete-time model"):
        keep_stable(model, Criterion.SIMULATION, requested=False)
