import numpy as np
import pytest
import scipy.signal

from fusevib.analysis.transient import Hold, discretize, simulate, simulate_many
from fusevib.core.exceptions import DimensionError, ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.core.statespace import StateSpaceModel


@pytest.fixture
def system(rng):
    A = np.array([[0.0, 1.0], [-400.0, -4.0]])
    return StateSpaceModel(A=A, B=[[0.0, 0.0], [1.0, 0.5]], C=[[1.0, 0.0]], D=[[0.0, 0.1]])


@pytest.mark.parametrize(("hold", "method"), [(Hold.ZOH, "zoh"), (Hold.FOH, "foh")])
def test_discretize_matches_scipy(system, hold, method):
    dt = 0.01
    ours = discretize(system, dt, hold)
    A, B, _C, D, _ = scipy.signal.cont2discrete(
        (system.A, system.B, system.C, system.D), dt, method=method
    )
    np.testing.assert_allclose(ours.A, A, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(ours.B, B, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(ours.D, D, rtol=1e-10, atol=1e-14)
    assert ours.dt == dt


@pytest.mark.parametrize("hold", [Hold.ZOH, Hold.FOH])
def test_continuous_simulation_equals_simulating_the_discretised_model(system, rng, hold):
    # The FOH discrete model's state is xi = x - Gamma1 u, so it starts from rest like the
    # physical state only when u[0] = 0.
    dt = 0.005
    u = rng.standard_normal((400, 2))
    u[0] = 0.0
    direct = simulate(system, u, dt=dt, hold=hold).outputs.values
    A, B, C, D, _ = scipy.signal.cont2discrete(
        (system.A, system.B, system.C, system.D), dt, method=hold.value
    )
    _, y_ref, _ = scipy.signal.dlsim((A, B, C, D, dt), u)
    np.testing.assert_allclose(direct, y_ref, rtol=1e-9, atol=1e-12)


def test_discrete_model_and_initial_state(rng):
    model = StateSpaceModel(A=[[0.9]], B=[[1.0]], C=[[2.0]], D=[[0.0]], dt=0.1)
    result = simulate(model, np.zeros((4, 1)), x0=[1.0])
    np.testing.assert_allclose(result.states[:, 0], 0.9 ** np.arange(4))
    np.testing.assert_allclose(result.outputs.time, [0.0, 0.1, 0.2, 0.3])


def test_time_signals_input_carries_dt(system, rng):
    t = 0.002 * np.arange(50)
    inputs = TimeSignals(time=t, values=rng.standard_normal((50, 2)))
    result = simulate(system, inputs)
    np.testing.assert_allclose(result.outputs.time, t)


def test_errors(system):
    with pytest.raises(ValidationError, match="dt: expected the sample time"):
        simulate(system, np.zeros((3, 2)))
    with pytest.raises(DimensionError, match="inputs: expected 2 channels"):
        simulate(system, np.zeros((3, 3)), dt=0.1)
    with pytest.raises(ValidationError, match="dt: expected a positive number"):
        simulate(system, np.zeros((3, 2)), dt=-0.1)
    discrete = discretize(system, 0.01)
    with pytest.raises(ValidationError, match="differs from the discrete model's dt"):
        simulate(discrete, np.zeros((3, 2)), dt=0.02)
    with pytest.raises(ValidationError, match="expected a continuous-time model"):
        discretize(discrete, 0.01)


def _modes_and_a_free_body(
    rng: np.random.Generator, omega: list[float], zeta: float, feedthrough: bool
) -> StateSpaceModel:
    """Modal state space of damped modes at ``omega`` (rad/s) plus a free rigid-body mode
    (a defective double pole at 0), two random inputs and outputs."""
    w = np.array([*omega, 0.0])
    n = w.size
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.diag(w**2), -np.diag(2 * zeta * w)]])
    B = np.vstack([np.zeros((n, 2)), rng.standard_normal((n, 2))])
    D = rng.standard_normal((2, 2)) if feedthrough else np.zeros((2, 2))
    return StateSpaceModel(A, B, rng.standard_normal((2, 2 * n)), D)


def test_outputs_only_equal_the_full_simulation() -> None:
    """simulate(states=False) reads the outputs from the modal coordinates: same numbers."""
    rng = np.random.default_rng(5)
    model = _modes_and_a_free_body(rng, [3.0, 11.0], 0.05, feedthrough=False)
    u = rng.standard_normal((3000, 2))
    for hold in (Hold.ZOH, Hold.FOH):
        full = simulate(model, u, dt=1e-2, hold=hold)
        fast = simulate(model, u, dt=1e-2, hold=hold, states=False)
        assert fast.states is None
        assert np.allclose(fast.outputs.values, full.outputs.values, rtol=1e-10, atol=1e-12)


def test_simulate_many_equals_one_record_at_a_time() -> None:
    """A campaign of records (equal and unequal lengths, a defective rigid-body block, both
    holds) gives each record's own simulation."""
    rng = np.random.default_rng(9)
    model = _modes_and_a_free_body(rng, [2.0, 7.0], 0.03, feedthrough=True)
    records = [rng.standard_normal((length, 2)) for length in (500, 500, 321, 500)]
    for hold in (Hold.ZOH, Hold.FOH):
        together = simulate_many(model, records, dt=0.01, hold=hold)
        for u, y in zip(records, together, strict=True):
            alone = simulate(model, u, dt=0.01, hold=hold).outputs.values
            assert np.allclose(y, alone, rtol=1e-10, atol=1e-12)
    with pytest.raises(ValidationError, match=r"records\[1\]: expected 2 channels"):
        simulate_many(model, [records[0], np.ones((10, 3))], dt=0.01)


def test_a_hold_given_by_name_is_that_hold() -> None:
    """'foh' is Hold.FOH (a ramp input is then exact); an unknown name is refused."""
    model = StateSpaceModel(A=[[-1.0]], B=[[1.0]], C=[[1.0]], D=[[0.0]])
    u = np.array([[0.0], [1.0], [2.0]])  # a ramp of slope 10 /s at dt = 0.1 s
    by_name = simulate(model, u, dt=0.1, hold="foh").outputs.values
    by_enum = simulate(model, u, dt=0.1, hold=Hold.FOH).outputs.values
    assert np.array_equal(by_name, by_enum)
    # x' = -x + 10 t from rest: x = 10 (t - 1 + exp(-t)).
    t = np.array([0.0, 0.1, 0.2])
    assert np.allclose(by_name[:, 0], 10 * (t - 1 + np.exp(-t)), rtol=0, atol=1e-12)
    assert np.array_equal(discretize(model, 0.1, "foh").B, discretize(model, 0.1, Hold.FOH).B)
    with pytest.raises(ValidationError, match="hold: expected one of 'zoh', 'foh', got 'linear'"):
        simulate(model, u, dt=0.1, hold="linear")


def test_simulate_many_of_a_modal_model_is_each_record_to_1e_12() -> None:
    """A modal model runs on the stacked-records kernel: each record, from its own initial
    state, equals its own simulation and scipy's dlsim (independent) to 1e-12 of the peak;
    so does a discrete block-diagonal model, run as it is."""
    rng = np.random.default_rng(21)
    model = _modes_and_a_free_body(rng, [4.0, 4.0, 60.0], 0.02, feedthrough=True)
    records = [rng.standard_normal((length, 2)) for length in (700, 700, 1, 300)]
    x0s = [rng.standard_normal(model.n_states) for _ in records]
    discrete = discretize(model, 0.01, Hold.ZOH)
    for system, dt in ((model, 0.01), (discrete, None)):
        together = simulate_many(system, records, dt=dt, x0s=x0s)
        for u, x0, y in zip(records, x0s, together, strict=True):
            assert y.shape == (u.shape[0], 2)
            alone = simulate(system, u, dt=dt, x0=x0).outputs.values
            A, B, C, D, _ = scipy.signal.cont2discrete(
                (model.A, model.B, model.C, model.D), 0.01, method="zoh"
            )
            if u.shape[0] > 1:
                _, reference, _ = scipy.signal.dlsim((A, B, C, D, 0.01), u, x0=x0)
            else:
                reference = C @ x0 + D @ u[0]
            scale = np.abs(reference).max(axis=0)
            assert np.all(np.abs(y - alone).max(axis=0) <= 1e-12 * scale)
            assert np.all(np.abs(y - reference).max(axis=0) <= 1e-12 * scale)
    with pytest.raises(ValidationError, match=r"x0s: expected one initial state per record \(4\)"):
        simulate_many(model, records, dt=0.01, x0s=x0s[:2])
