"""Closed-form modal superposition vs independent solutions."""

import numpy as np
import pytest

from fusevib.analysis.state_space import structural_state_space
from fusevib.analysis.superposition import closed_form_response
from fusevib.analysis.transient import Hold, simulate
from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.loads import PointLoads, SineLoad, StepLoad
from fusevib.structure import GROUND, Dashpot, Spring, lumped_model


def _relative_error(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


def test_step_static_limit_is_flexibility_times_force(preset):
    load = preset.load("step")
    t = np.array([0.0, 60.0])  # 60 s is over 100 time constants of the slowest mode
    response = closed_form_response(preset.model, load, t)
    static = np.linalg.solve(preset.model.K, load.forces.force_vector(preset.model.dof_labels))
    np.testing.assert_allclose(response.values[-1], static, rtol=1e-12)
    np.testing.assert_array_equal(response.values[0], 0.0)


@pytest.mark.parametrize(
    ("case", "hold", "dt", "tolerance"),
    [
        # A step is piecewise constant, so the ZOH discretisation is exact: round-off only.
        ("step", Hold.ZOH, 0.0005, 1e-10),
        # FOH is exact for piecewise-linear input; a sine leaves an O(dt^2) error.
        ("sine", Hold.FOH, 1e-4, 1e-6),
    ],
)
def test_closed_form_equals_exact_state_space_simulation(preset, case, hold, dt, tolerance):
    t = dt * np.arange(round(5.0 / dt) + 1)
    load = preset.load(case)
    closed = closed_form_response(preset.model, load, t).values
    system = structural_state_space(preset.model, preset.input_dofs)
    simulated = simulate(system, load.sample(t), dt=dt, hold=hold).outputs.values
    assert _relative_error(simulated, closed) < tolerance


def test_foh_error_on_a_sine_is_second_order(preset):
    # Linear interpolation of sin(W t) averages W^2 dt^2 / 12 low over each step, so the
    # FOH response error should be close to that fraction and fall 4x when dt halves.
    load = preset.load("sine")
    system = structural_state_space(preset.model, preset.input_dofs)
    errors = []
    for dt in (0.002, 0.001):
        t = dt * np.arange(round(5 / dt) + 1)
        closed = closed_form_response(preset.model, load, t).values
        simulated = simulate(system, load.sample(t), dt=dt, hold=Hold.FOH).outputs.values
        errors.append(_relative_error(simulated, closed))
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.02)
    assert errors[1] == pytest.approx((10.0 * 0.001) ** 2 / 12, rel=0.1)


def test_single_dof_sine_against_textbook_solution():
    # m x'' + c x' + k x = F sin(W t) from rest (Rao, Mechanical Vibrations, Eqs. 3.25-3.35).
    m, k, zeta, F, W = 3.0, 1200.0, 0.02, 2.0, 13.0
    wn = np.sqrt(k / m)
    c = 2 * zeta * wn * m
    model = lumped_model(
        masses={"a": m}, springs=[Spring("a", GROUND, k)], dashpots=[Dashpot("a", GROUND, c)]
    )
    t = np.linspace(0.0, 3.0, 3001)
    x = closed_form_response(model, SineLoad(PointLoads(("a",), np.array([F])), W), t).channel("a")
    r = W / wn
    X = F / k / np.sqrt((1 - r**2) ** 2 + (2 * zeta * r) ** 2)
    phi = np.arctan2(2 * zeta * r, 1 - r**2)
    wd = wn * np.sqrt(1 - zeta**2)
    # Homogeneous part fitted to x(0) = 0, x'(0) = 0.
    A = X * np.sin(phi)
    B = (zeta * wn * A - X * W * np.cos(phi)) / wd
    exact = X * np.sin(W * t - phi) + np.exp(-zeta * wn * t) * (
        A * np.cos(wd * t) + B * np.sin(wd * t)
    )
    np.testing.assert_allclose(x, exact, atol=1e-15, rtol=1e-10)


def test_undamped_resonance_limit():
    k, m = 100.0, 1.0
    model = lumped_model(masses={"a": m}, springs=[Spring("a", GROUND, k)])
    t = np.linspace(0.0, 2.0, 201)
    x = closed_form_response(model, SineLoad(PointLoads(("a",), np.array([1.0])), 10.0), t).channel(
        "a"
    )
    w = 10.0
    np.testing.assert_allclose(x, (np.sin(w * t) - w * t * np.cos(w * t)) / (2 * w**2), atol=1e-15)


def test_initial_conditions_free_decay():
    k, m, zeta = 400.0, 1.0, 0.1
    wn = np.sqrt(k / m)
    model = lumped_model(
        masses={"a": m},
        springs=[Spring("a", GROUND, k)],
        dashpots=[Dashpot("a", GROUND, 2 * zeta * wn * m)],
    )
    t = np.linspace(0, 1, 101)
    zero = StepLoad(PointLoads(("a",), np.array([0.0])))
    x = closed_form_response(model, zero, t, initial_displacement=[0.01]).channel("a")
    wd = wn * np.sqrt(1 - zeta**2)
    exact = 0.01 * np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))
    np.testing.assert_allclose(x, exact, atol=1e-16, rtol=1e-12)


def test_rigid_body_mode_integrates_twice():
    model = lumped_model(masses={"a": 2.0, "b": 2.0}, springs=[Spring("a", "b", 50.0)])
    t = np.linspace(0, 1, 11)
    response = closed_form_response(
        model, StepLoad(PointLoads(("a", "b"), np.array([1.0, 1.0]))), t
    )
    # Equal forces on both masses only accelerate the pair: x = F t^2 / (2 m).
    np.testing.assert_allclose(response.values, np.column_stack([t**2 / 4, t**2 / 4]), atol=1e-15)


def test_refuses_non_classical_damping_and_negative_time(preset):
    model = lumped_model(
        masses={"a": 1.0, "b": 1.0},
        springs=[Spring("a", GROUND, 100.0), Spring("a", "b", 100.0)],
        dashpots=[Dashpot("b", GROUND, 1.0)],
    )
    load = StepLoad(PointLoads(("a",), np.array([1.0])))
    with pytest.raises(ModelError, match="classical"):
        closed_form_response(model, load, [0.0, 1.0])
    with pytest.raises(ValidationError, match="expected t >= 0 s"):
        closed_form_response(preset.model, preset.load("step"), [-1.0, 0.0])
    with pytest.raises(ValidationError, match="load dof: unknown name 'x7'"):
        closed_form_response(preset.model, StepLoad(PointLoads(("x7",), np.array([1.0]))), [0.0])
