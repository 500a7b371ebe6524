"""The free-flight scenario: its exact simulation, and the flying aircraft's sensors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.signal

from fusevib.analysis.transient import Hold, discretize
from fusevib.core.exceptions import ValidationError
from fusevib.core.statespace import StateSpaceModel
from fusevib.io.aircraft_file import default_aircraft
from fusevib.scenario.free_flight import FreeFlight, run_discrete


def _free_body_like(n_extra: int = 6, seed: int = 0) -> StateSpaceModel:
    """A continuous system with what a free aircraft has: neutral states in a Jordan block.

    A double integrator (position from velocity, the velocity driven by a lag state), a
    single integrator (heading), coupled through the velocity to damped oscillators; outputs
    read the positions, the rates and the oscillators; a direct term.
    """
    rng = np.random.default_rng(seed)
    n = 4 + n_extra
    A = np.zeros((n, n))
    A[0, 1] = 1.0  # x' = v
    A[1, 2] = 0.7  # v' = 0.7 lag (the velocity keeps what it gets: no damping of v)
    A[2, 2] = -3.0  # the lag
    A[3, 1] = 0.05  # heading' = 0.05 v
    for k in range(4, n, 2):  # oscillators 1 .. 12 Hz, damping 2 %
        w = 2 * np.pi * (1.0 + 2.0 * (k - 4))
        A[k, k + 1] = 1.0
        A[k + 1, k] = -(w**2)
        A[k + 1, k + 1] = -2 * 0.02 * w
        A[k + 1, 2] = rng.normal()  # the lag drives them
        A[2, k] = 0.1 * rng.normal()  # and they feed back into it
    B = rng.normal(size=(n, 3))
    B[0] = 0.0
    C = rng.normal(size=(5, n))
    D = rng.normal(size=(5, 3))
    return StateSpaceModel(A, B, C, D)


@pytest.mark.parametrize("dt", [0.005, 0.02])
def test_discretisation_and_recursion_match_scipy(dt: float) -> None:
    system = _free_body_like()
    discrete = discretize(system, dt, Hold.ZOH)
    Ad, Bd, Cd, Dd, _ = scipy.signal.cont2discrete(
        (system.A, system.B, system.C, system.D), dt, method="zoh"
    )
    np.testing.assert_allclose(discrete.A, Ad, rtol=0, atol=1e-12)
    np.testing.assert_allclose(discrete.B, Bd, rtol=0, atol=1e-12)
    u = np.random.default_rng(1).normal(size=(3000, 3))
    ours = run_discrete(discrete, u)
    _, reference, _ = scipy.signal.dlsim((Ad, Bd, Cd, Dd, dt), u)
    peak = np.max(np.abs(reference))
    assert peak > 10.0  # the neutral states have drifted well away
    np.testing.assert_allclose(ours, reference, rtol=0, atol=1e-10 * peak)


def test_recursion_with_a_defective_pole_away_from_one() -> None:
    # A repeated, defective pole away from 1 as well (a Jordan block at 0.9).
    A = np.array(
        [[1.0, 0.01, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.9, 1.0], [0.0, 0.0, 0.0, 0.9]]
    )
    B = np.array([[0.0], [0.01], [0.0], [1.0]])
    C = np.array([[1.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, 1.0]])
    D = np.array([[0.0], [0.5]])
    model = StateSpaceModel(A, B, C, D, dt=0.01)
    u = np.random.default_rng(2).normal(size=(1500, 1))
    _, reference, _ = scipy.signal.dlsim((A, B, C, D, 0.01), u)
    np.testing.assert_allclose(
        run_discrete(model, u), reference, rtol=0, atol=1e-10 * np.max(np.abs(reference))
    )


def test_refuses_an_aircraft_on_supports() -> None:
    with pytest.raises(ValidationError, match=r"supports\.kind 'flight'"):
        FreeFlight(default_aircraft())
    with pytest.raises(ValidationError, match="discrete-time"):
        run_discrete(_free_body_like(), np.zeros((3, 3)))


# ----------------------------------------------------------------------- the flying aircraft
@pytest.fixture(scope="module")
def flown():
    from importlib.resources import files

    from fusevib.io.aircraft_file import read_aircraft
    from fusevib.sensing.imu import Imu
    from fusevib.sensing.piezo import PatchLayout
    from fusevib.sensing.tail_gauge import TailGauges

    aircraft = read_aircraft(Path(str(files("fusevib.io") / "flight.toml")))
    flight = FreeFlight(
        aircraft,
        chordwise=PatchLayout.uniform(0.0, 0.3, 2, h_b=1.0),
        tail_gauges=TailGauges(),
        imu=Imu(),
        n_modes=10,
    )
    return flight, flight.fly("moderate", duration_s=4.0, dt=0.01, seed=5)


def test_record_equals_an_independent_simulation(flown) -> None:
    flight, record = flown
    system = flight.system
    Ad, Bd, Cd, Dd, _ = scipy.signal.cont2discrete(
        (system.A, system.B, system.C, system.D), 0.01, method="zoh"
    )
    _, y, _ = scipy.signal.dlsim((Ad, Bd, Cd, Dd, 0.01), record.disturbance.values)
    motion = np.hstack([record.fuselage.values, record.rates.values, record.accelerations.values])
    for ours, theirs in ((motion, y[:, :18]), (record.open_circuit.values, y[:, 18:])):
        scale = np.max(np.abs(theirs), axis=0)
        assert np.all(np.abs(ours - theirs) <= 1e-10 * scale + 1e-300)
    assert record.disturbance.names == ("u", "v", "w", "p")
    assert np.all(np.max(np.abs(motion), axis=0) > 0.0)  # all 18 move


def test_imu_reads_specific_force_and_rates(flown) -> None:
    # An IMU at the reference point reads f = a + theta x (0, 0, -g) and the body rates: the
    # flight's IMU channels (a matrix of the system's outputs) against the formula.
    flight, record = flown
    g = flight.aircraft.flight.gravity_m_s2
    a, theta = record.accelerations.values, record.fuselage.values
    expected = np.column_stack(
        [a[:, 0] - g * theta[:, 4], a[:, 1] + g * theta[:, 3], a[:, 2], record.rates.values[:, 3:]]
    )
    ideal = record.open_circuit.select(flight.imu.names).values
    np.testing.assert_allclose(ideal, expected, rtol=0, atol=1e-12 * np.max(np.abs(expected)))
    noise = record.sensors.select(flight.imu.names).values - ideal
    # A standard deviation from N white samples scatters by 1 / sqrt(2 N): four times that
    scatter = 1.0 / np.sqrt(2.0 * noise.shape[0])
    np.testing.assert_allclose(noise.std(axis=0), flight.imu.noise_rms(0.01), rtol=4 * scatter)


def test_patches_are_recorded_through_the_chain(flown) -> None:
    flight, record = flown
    names = flight.patch_names
    assert names[:2] == ("V_R1", "V_R2")
    assert names[60:62] == ("V_RLE1", "V_RLE2")
    assert len(names) == 60 + 8
    assert record.sensors.names == (*names, "M_HT", "M_VT", *flight.imu.names)
    chord = record.open_circuit.select(["V_RLE1", "V_RTE1"]).values
    np.testing.assert_allclose(chord[:, 0], -chord[:, 1], rtol=1e-12)  # opposite edges
    assert np.max(np.abs(chord)) > 0.0
    assert not np.allclose(record.sensors.values[:, :60], record.open_circuit.values[:, :60])


def test_tail_gauges_read_each_tail_s_root_moment_down_to_dc(flown) -> None:
    # The fin's root moment is its normal force times half its span, the horizontal tail's
    # half-span root moment its normal force times an eighth of its span (uniform lift); the
    # bridge's chain has no high-pass, so the recorded moment keeps the ideal one's mean, and
    # its noise is 40 dB (1 %) below the gauges' own signal.
    flight, record = flown
    aircraft, flying = flight.aircraft, flight.flying.system
    names = list(flying.output_names)
    x = [names.index("N.horizontal_tail"), names.index("N.vertical_tail")]
    arms = np.array([aircraft.horizontal_tail.span_m / 8.0, aircraft.vertical_tail.span_m / 2.0])
    rows = [flight.system.output_names.index(name) for name in ("M_HT", "M_VT")]
    np.testing.assert_allclose(flight.system.C[rows], arms[:, None] * flying.C[x], rtol=1e-15)
    np.testing.assert_allclose(flight.system.D[rows], arms[:, None] * flying.D[x], rtol=1e-15)
    assert flight.system.output_units[rows[0]] == "N m"
    ideal = record.open_circuit.select(["M_HT", "M_VT"]).values
    noise = record.sensors.select(["M_HT", "M_VT"]).values - ideal
    assert np.all(np.std(ideal, axis=0) > 0.0)
    # Each gauge its own amplifier: N white samples, the std within four times its scatter
    # 1 / sqrt(2 N) of 1 % of that gauge's own std, the mean within five standard errors of 0
    scatter = 1.0 / np.sqrt(2.0 * noise.shape[0])
    np.testing.assert_allclose(noise.std(axis=0), 0.01 * ideal.std(axis=0), rtol=4 * scatter)
    assert np.all(np.abs(noise.mean(axis=0)) < 5.0 * noise.std(axis=0) / np.sqrt(noise.shape[0]))


def test_tail_gauges_refuse_a_high_pass() -> None:
    from fusevib.sensing.electronics import MeasurementChain
    from fusevib.sensing.tail_gauge import TailGauges

    with pytest.raises(ValidationError, match="chain: expected no high-pass"):
        TailGauges(chain=MeasurementChain(time_constant_s=10.0))
    with pytest.raises(ValidationError, match="chain: expected a MeasurementChain"):
        TailGauges(chain="dc")  # type: ignore[arg-type]
    from dataclasses import replace

    tailless = replace(flown_aircraft(), horizontal_tail=None, vertical_tail=None)
    with pytest.raises(ValidationError, match="tail_gauges: expected an aircraft with a"):
        FreeFlight(tailless, tail_gauges=TailGauges())
    with pytest.raises(ValidationError, match="n_modes"):
        FreeFlight(flown_aircraft(), n_modes=3)  # fewer than the six rigid-body modes
    with pytest.raises(ValidationError, match="tail_gauges: expected a TailGauges"):
        FreeFlight(flown_aircraft(), tail_gauges=MeasurementChain())  # type: ignore[arg-type]


def flown_aircraft():
    from importlib.resources import files

    from fusevib.io.aircraft_file import read_aircraft

    return read_aircraft(Path(str(files("fusevib.io") / "flight.toml")))


def test_fly_checks_its_arguments(flown) -> None:
    flight, _ = flown
    with pytest.raises(ValidationError, match="severity"):
        flight.fly("stormy", duration_s=1.0, dt=0.01, seed=1)
    with pytest.raises(ValidationError, match="dt: expected at most"):
        flight.fly(duration_s=0.01, dt=0.02, seed=1)
    with pytest.raises(ValidationError, match="seed"):
        flight.fly(duration_s=1.0, dt=0.01, seed=-3)
    with pytest.raises(ValidationError, match="names: no channel"):
        flown[1].channels(["nope"])


def test_memory_is_checked_before_the_turbulence_is_drawn(flown, monkeypatch) -> None:
    flight, _ = flown
    monkeypatch.setenv("FUSEVIB_MAX_MEMORY", "1M")
    with pytest.raises(
        ValidationError, match=r"duration_s, dt: 100001 samples .* choose a larger dt"
    ):
        flight.fly(duration_s=1000.0, dt=0.01, seed=1)


def test_lead_in_is_flown_and_left_out(flown) -> None:
    flight, _ = flown
    long = flight.fly(duration_s=3.0, dt=0.01, seed=9)
    late = flight.fly(duration_s=2.0, dt=0.01, seed=9, lead_in_s=1.0)
    assert late.n_samples == 201
    assert late.attributes["lead_in_s"] == pytest.approx(1.0)
    np.testing.assert_array_equal(late.fuselage.time, long.fuselage.time[:201])
    # the same air and the same flight, the first second dropped
    np.testing.assert_array_equal(late.disturbance.values, long.disturbance.values[100:])
    np.testing.assert_array_equal(late.accelerations.values, long.accelerations.values[100:])
    np.testing.assert_array_equal(late.sensors.values, long.sensors.values[100:])
