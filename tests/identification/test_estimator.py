"""SubspaceID against systems with a known answer, each validated on a separate realisation."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from fusevib.core.exceptions import NotFittedError, ValidationError
from fusevib.identification.conversion import modal_parameters
from fusevib.identification.estimator import OrderCriterion, OrderLimitWarning, SubspaceID
from fusevib.identification.metrics import compare
from fusevib.identification.subspace import StabilityWarning, SubspaceMethod
from fusevib.presets import thesis_3dof

from ..conftest import FUSELAGE_KG, symmetric_3dof_eigenvalues
from .conftest import DT_3DOF_S, match_poles, noisy, random_modal_system, three_dof

METHODS = list(SubspaceMethod)


@pytest.mark.parametrize("method", METHODS)
def test_random_lightly_damped_mimo_system(
    method: SubspaceMethod, rng: np.random.Generator
) -> None:
    system = random_modal_system(3, 2, 3, rng)
    u, u_val = rng.standard_normal((10000, 2)), rng.standard_normal((10000, 2))
    y, y_val = noisy(system.simulate(u), 40, rng), noisy(system.simulate(u_val), 40, rng)
    est = SubspaceID(method=method).fit(u, y, dt=system.dt)
    assert est.order_ == 6
    assert match_poles(est.model_.poles(), system.poles) < 2e-4
    # 40 dB of white noise on the validation outputs caps the fit at 100 (1 - 0.01) = 99 %.
    assert min(compare(est.model_, u_val, y_val).fit_percent.values()) > 98.5


@pytest.fixture(scope="module")
def force_to_fuselage() -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(7)
    system = three_dof(outputs=(1,))
    u, u_val = rng.standard_normal((20000, 2)), rng.standard_normal((20000, 2))
    return u, noisy(system.simulate(u), 40, rng), u_val, noisy(system.simulate(u_val), 40, rng)


@pytest.mark.parametrize("method", METHODS)
def test_three_dof_forces_to_fuselage_is_fourth_order(
    method: SubspaceMethod, force_to_fuselage: tuple[np.ndarray, ...]
) -> None:
    # The antisymmetric mode (x2 = 0) is unobservable at the fuselage: 2 of 3 modes remain.
    u, y, u_val, y_val = force_to_fuselage
    est = SubspaceID(method=method).fit(u, y, dt=DT_3DOF_S)
    assert est.order_ == 4
    lam = symmetric_3dof_eigenvalues()
    wn = np.sqrt(lam[[0, 2]])  # the symmetric modes (closed form, tests/conftest.py)
    zeta = 0.05
    s = -zeta * wn + 1j * wn * np.sqrt(1 - zeta**2)
    true = np.exp(np.concatenate([s, np.conj(s)]) * DT_3DOF_S)
    # 5e-5 on the z-plane is 0.05 rad/s on the s-plane (dt = 1 ms): the estimate's scatter.
    assert match_poles(est.model_.poles(), true) < 5e-5
    identified = modal_parameters(est.model_)
    assert np.allclose(identified.natural_frequencies_hz, wn / (2 * np.pi), rtol=3e-4)
    assert np.allclose(identified.damping_ratios, zeta, atol=2e-3)
    assert compare(est.model_, u_val, y_val).fit_percent["y1"] > 97.0


@pytest.mark.parametrize("method", [SubspaceMethod.MOESP, SubspaceMethod.CVA])
def test_wing_displacements_to_fuselage_is_exactly_second_order(
    method: SubspaceMethod, rng: np.random.Generator
) -> None:
    # With the wing displacements x1, x3 as inputs, the fuselage obeys one equation,
    # m2 x2'' + c22 x2' + k22 x2 = -(k21 x1 + k23 x3 + c21 x1' + c23 x3'), whose pole has
    # |s| = sqrt(k22 / m2) = sqrt(2 k / m2) = sqrt(20004 / 10) rad/s (thesis Table 1).
    model = thesis_3dof().model
    k22, m2, c22 = model.K[1, 1], model.M[1, 1], np.asarray(model.C)[1, 1]
    assert (k22, m2) == (20004.0, FUSELAGE_KG)
    system = three_dof(outputs=(0, 1, 2))
    forces, forces_val = rng.standard_normal((20000, 2)), rng.standard_normal((20000, 2))
    x, x_val = system.simulate(forces), system.simulate(forces_val)
    est = SubspaceID(method=method, feedthrough=True).fit(
        x[:, [0, 2]], noisy(x[:, [1]], 40, rng), dt=DT_3DOF_S
    )
    assert est.order_ == 2
    identified = modal_parameters(est.model_)
    assert identified.natural_frequencies_hz[0] * 2 * np.pi == pytest.approx(
        np.sqrt(20004 / 10), rel=2e-4
    )
    assert identified.damping_ratios[0] == pytest.approx(c22 / (2 * np.sqrt(k22 * m2)), abs=1e-3)
    assert compare(est.model_, x_val[:, [0, 2]], x_val[:, [1]]).fit_percent["y1"] > 99.5


def test_several_experiments_are_identified_together(rng: np.random.Generator) -> None:
    system = random_modal_system(2, 1, 2, rng)
    records_u = [rng.standard_normal((3000, 1)) for _ in range(3)]
    starts = [rng.standard_normal(4) for _ in range(3)]
    records_y = [
        noisy(system.simulate(u, x0), 40, rng) for u, x0 in zip(records_u, starts, strict=True)
    ]
    est = SubspaceID(order=4).fit(records_u, records_y, dt=1.0)
    assert match_poles(est.model_.poles(), system.poles) < 1e-3
    assert len(est.x0_) == 3
    # Each record's estimated initial state reproduces its transient.
    for u, y, x0 in zip(records_u, records_y, est.x0_, strict=True):
        fit = compare(est.model_, u, y, x0=x0).fit_percent
        assert min(fit.values()) > 98.5


def test_validation_order_criterion_agrees_on_the_fuselage_case(
    force_to_fuselage: tuple[np.ndarray, ...],
) -> None:
    u, y, _, _ = force_to_fuselage
    est = SubspaceID(order_criterion=OrderCriterion.VALIDATION, max_order=8).fit(u, y, dt=DT_3DOF_S)
    assert est.order_ == 4
    assert est.validation_fit_percent_ is not None
    assert set(est.validation_fit_percent_) == set(range(1, 9))


def test_k_step_prediction_uses_the_noise_model(rng: np.random.Generator) -> None:
    # Coloured output noise (a slow random walk): prediction with K beats simulation.
    system = random_modal_system(2, 1, 1, rng)
    u = rng.standard_normal((8000, 1))
    drift = np.cumsum(rng.standard_normal((8000, 1)), axis=0) * 0.02
    y = system.simulate(u) + drift
    est = SubspaceID(order=6, horizon=20).fit(u, y, dt=1.0)
    assert est.model_.K is not None
    simulated = compare(est.model_, u, y, estimate_x0=True).fit_percent["y1"]
    predicted = compare(est.model_, u, y, steps=1, estimate_x0=True).fit_percent["y1"]
    assert predicted > simulated


def test_parameters_and_fitted_attributes(rng: np.random.Generator) -> None:
    est = SubspaceID(order=2, method="cva", horizon=(8, 6))
    assert est.get_params()["horizon"] == (8, 6)
    with pytest.raises(NotFittedError, match="not fitted yet"):
        est.predict(np.zeros((10, 1)))
    system = random_modal_system(1, 1, 1, rng)
    u = rng.standard_normal((2000, 1))
    returned = est.fit(u, system.simulate(u), dt=0.01, input_names=["F"], output_names=["z"])
    assert returned is est
    assert est.horizon_ == (8, 6)
    assert est.model_.dt == 0.01
    assert est.model_.input_names == ("F",)
    assert est.singular_values_.shape == (6,)
    assert est.score(u, system.simulate(u)) > 99.9


@pytest.mark.parametrize(
    ("params", "message"),
    [
        ({"order": 0}, "order: expected a positive integer, got 0"),
        ({"order": "four"}, "order: expected a positive integer, got 'four'"),
        ({"method": "pca"}, "method: expected one of 'moesp', 'n4sid', 'cva', got 'pca'"),
        ({"horizon": (3, 4, 5)}, r"horizon: expected an int or \(past, future\)"),
        ({"horizon": -2}, "horizon: expected a positive integer, got -2"),
        ({"feedthrough": "yes"}, "feedthrough: expected True, False or 'auto', got"),
        ({"order": 5, "horizon": 2}, r"horizon: expected future \* n_outputs > order \(5\)"),
    ],
)
def test_bad_parameters_are_named(
    params: dict[str, object], message: str, rng: np.random.Generator
) -> None:
    u = rng.standard_normal((500, 1))
    with pytest.raises(ValidationError, match=message):
        SubspaceID(**params).fit(u, np.cumsum(u, axis=0), dt=1.0)  # type: ignore[arg-type]


def test_bad_data_gets_a_clear_error(rng: np.random.Generator) -> None:
    u = rng.standard_normal((400, 2))
    y = np.cumsum(u[:, :1], axis=0)
    with pytest.raises(ValidationError, match="y: expected 400 samples like u, got 399"):
        SubspaceID(order=2).fit(u, y[:-1], dt=1.0)
    with pytest.raises(ValidationError, match="u: contains NaN"):
        SubspaceID(order=2).fit(np.where(u > 2.5, np.nan, u), y, dt=1.0)
    with pytest.raises(ValidationError, match="u: channel F2 is identically zero"):
        SubspaceID(order=2).fit(u * [1.0, 0.0], y, dt=1.0, input_names=["F1", "F2"])
    with pytest.raises(ValidationError, match="data matrix is singular"):
        SubspaceID(order=2, horizon=5).fit(u[:, [0, 0]], y, dt=1.0)
    with pytest.raises(ValidationError, match="too few samples for horizons past=30, future=30"):
        SubspaceID(order=2, horizon=30).fit(u[:100], y[:100], dt=1.0)
    with pytest.raises(ValidationError, match="dt: expected a positive number"):
        SubspaceID(order=2).fit(u, y, dt=0.0)


def test_unstable_estimate_is_reflected_with_a_warning(rng: np.random.Generator) -> None:
    system = random_modal_system(2, 1, 1, rng)
    u = rng.standard_normal((60, 1))
    y = noisy(system.simulate(u), 0, rng)  # 0 dB: noise as large as the signal, few samples
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for order in range(1, 6):
            est = SubspaceID(order=order, horizon=6, stable=True).fit(u, y, dt=1.0)
            assert np.all(np.abs(est.model_.poles()) < 1.0)
    assert any(issubclass(w.category, StabilityWarning) for w in caught)


def test_noise_free_data_give_the_system_to_rounding(rng: np.random.Generator) -> None:
    system = random_modal_system(2, 2, 2, rng)
    u = rng.standard_normal((3000, 2))
    est = SubspaceID(order=4, horizon=10, noise_model=False).fit(u, system.simulate(u), dt=1.0)
    assert match_poles(est.model_.poles(), system.poles) < 1e-8
    u_val = rng.standard_normal((1000, 2))
    assert min(compare(est.model_, u_val, system.simulate(u_val)).fit_percent.values()) > 99.9999


def test_an_automatic_order_at_its_cap_warns(rng: np.random.Generator) -> None:
    """Six true states, at most two allowed: the cap is said, not passed over in silence."""
    system = random_modal_system(3, 2, 3, rng)
    u = rng.standard_normal((4000, 2))
    y = noisy(system.simulate(u), 40, rng)
    with pytest.warns(OrderLimitWarning, match=r"reached its limit \(max_order = 2\)"):
        est = SubspaceID(max_order=2).fit(u, y, dt=system.dt)
    assert est.order_ == 2
    # Given the order, or with room above the true order, nothing is said.
    with warnings.catch_warnings():
        warnings.simplefilter("error", OrderLimitWarning)
        assert SubspaceID(order=2).fit(u, y, dt=system.dt).order_ == 2
        assert SubspaceID(max_order=12).fit(u, y, dt=system.dt).order_ == 6


def test_order_is_the_number_of_states_or_an_error():
    """An explicit order gives exactly that many states; one the horizon cannot hold is refused.

    With m + p = 3 channels and past = 2 the projection has rank at most 6, so order 10 could
    only ever have been a silently truncated model.
    """
    rng = np.random.default_rng(3)
    u = rng.standard_normal((2000, 2))
    y = rng.standard_normal((2000, 1))
    with warnings.catch_warnings():  # white noise: spurious poles are reflected inside
        warnings.simplefilter("ignore", StabilityWarning)
        est = SubspaceID(order=30, noise_model=False, stable=True).fit(u, y, dt=1.0)
    assert est.order_ == 30
    assert est.model_.A.shape == (30, 30)
    with pytest.raises(ValidationError, match=r"order: expected at most 6 states, .* got 10"):
        SubspaceID(order=10, horizon=(2, 50)).fit(u, y, dt=1.0)
