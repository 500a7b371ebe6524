"""The flying aircraft's state space against closed forms: plunge, roll, phugoid, gust delay."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg

from fusevib.aero.strip import GustModel, LiftModel
from fusevib.core.exceptions import ValidationError
from fusevib.flight.aircraft import flying_aircraft
from fusevib.io.aircraft_file import default_aircraft
from fusevib.loads.turbulence import Severity, generate, low_altitude_field
from fusevib.structure.aircraft import PointMass
from fusevib.structure.fe.aircraft_model import build_aircraft, rigid_body_modes
from tests.flight.configs import FLYING, bare_wing

QUASI_STEADY_RIGID = {
    "rigid": True,
    "lift": LiftModel.QUASI_STEADY,
    "gust": GustModel.QUASI_STEADY,
    "apparent_mass": False,
}


def strip_geometry(config) -> tuple[np.ndarray, np.ndarray]:
    """Span stations y (m) and widths dy (m) of every strip, both wings, from the geometry.

    One strip per node, the root's included: half an element at the root and at the tip.
    """
    wing = config.wing
    h = wing.semi_span / wing.n_elements
    y = 0.5 * config.fuselage.width + h * np.arange(wing.n_elements + 1)
    dy = np.full(y.size, h)
    dy[[0, -1]] = h / 2
    return np.concatenate([y, -y]), np.concatenate([dy, dy])


def test_a_rigid_wing_in_plunge_subsides_at_2m_over_rho_v_s_a() -> None:
    # Every strip at the same angle of attack -h'/V: the lift -rho V S a h' / 2 on the mass m
    # gives h'' = -h' / tau, tau = 2 m / (rho V S a). The elastic axis at the quarter chord
    # puts the lift at the centre of mass, so heave does not pitch the aircraft.
    config = bare_wing(elastic_axis=0.25)
    flight = config.flight
    flying = flying_aircraft(config, **QUASI_STEADY_RIGID)
    wing = config.wing
    mass = config.fuselage.mass + 2.0 * wing.section.mass_per_length * wing.semi_span
    area = 2.0 * wing.semi_span * wing.chord
    tau = 2.0 * mass / (flight.density_kg_m3 * flight.airspeed_m_s * area * 2.0 * math.pi)
    roots = np.linalg.eigvals(flying.system.A)
    nearest = roots[np.argmin(np.abs(roots + 1.0 / tau))]
    assert nearest.real == pytest.approx(-1.0 / tau, rel=1e-6)
    assert nearest.imag == 0.0
    # The heave response to a heave velocity: F.uz decays with that time constant alone.
    n = flying.n_modes
    heave = flying.system.state_names.index("drigid.uz")
    rates = scipy.linalg.expm(flying.system.A * tau)[n : 2 * n, heave]
    assert rates[2] == pytest.approx(math.exp(-1.0), rel=1e-9)


def test_roll_subsidence_is_l_p_over_i_xx() -> None:
    # Etkin & Reid, Dynamics of Flight, 3rd ed., 1996, sec. 5.x: strip theory's roll damping.
    # Rolling at p, the strip at y meets the air at -p y / V more incidence: its lift
    # -rho V a c dy p y / 2 rolls the aircraft back by y times that, L_p = -rho V a
    # sum(c dy y^2) / 2, and the roll subsides at L_p / I_xx (roll is uncoupled here: no fin,
    # no drag, the wings in the plane of the centre of mass).
    config = bare_wing()
    flight, wing = config.flight, config.wing
    flying = flying_aircraft(config, **QUASI_STEADY_RIGID)
    y, dy = strip_geometry(config)
    moment = float(np.sum(wing.chord * dy * y**2))
    # Per wing, the integral c (y_tip^3 - y_root^3) / 3 plus the trapezoidal rule's exact
    # excess for a parabola, c h^2 (y_tip - y_root) / 6.
    h = wing.semi_span / wing.n_elements
    y_root = 0.5 * config.fuselage.width
    y_tip = y_root + wing.semi_span
    closed = 2.0 * wing.chord * ((y_tip**3 - y_root**3) / 3.0 + h**2 * (y_tip - y_root) / 6.0)
    assert moment == pytest.approx(closed, rel=1e-12)
    L_p = -flight.density_kg_m3 * flight.airspeed_m_s * 2.0 * math.pi * moment / 2.0
    model = build_aircraft(config)
    roll = rigid_body_modes(model)[:, 3]
    I_xx = float(roll @ (model.structural.M @ roll))
    roots = np.linalg.eigvals(flying.system.A)
    expected = L_p / I_xx
    nearest = roots[np.argmin(np.abs(roots - expected))]
    assert nearest.real == pytest.approx(expected, rel=1e-6)
    assert nearest.imag == 0.0
    modes = {mode.name: mode for mode in flying.flight_modes()}
    assert modes["roll subsidence"].eigenvalue.real == pytest.approx(expected, rel=1e-6)


def test_lanchester_phugoid() -> None:
    # Lanchester (1908; Etkin & Reid 1996, sec. 6.2): at constant angle of attack and without
    # drag, the speed and height trade at omega = sqrt(2) g / V. The approximation neglects
    # the pitch motion the path's rotation needs: the pitch damping then asks for an angle of
    # attack change, whose lift adds an effective mass; relatively (Z_alpha M_q) /
    # (m V M_alpha) ~ rho S a l_t^2 S_t a_t / (2 m (S_t a_t l_t + S a (x_cg - x_ac))), 0.5 % for
    # this heavy, very stable aircraft (a 1000 kg ballast ahead of the wing), plus O(C_D/C_L)^2
    # from the drag (1e-6 here). So the tolerance is 1 %; with the light UAV the same model
    # rightly gives 0.56 of Lanchester's frequency.
    V = 100.0
    config = replace(
        FLYING,
        point_masses=(PointMass("ballast", 1000.0, (0.3, 0.0, 0.0)),),
        flight=replace(FLYING.flight, airspeed_m_s=V, drag_coefficient=0.001),
    )
    flying = flying_aircraft(config, **QUASI_STEADY_RIGID)
    modes = {mode.name: mode for mode in flying.flight_modes()}
    phugoid = modes["phugoid"]
    lanchester = math.sqrt(2.0) * config.flight.gravity_m_s2 / V
    assert abs(phugoid.eigenvalue) == pytest.approx(lanchester, rel=1e-2)
    assert phugoid.damped_frequency_hz > 0.0
    assert abs(phugoid.damping_ratio) < 0.01


def held_vertical_force(flying) -> tuple[np.ndarray, ...]:
    """State space (A, B, C, D) of the vertical force on the held aircraft from the gusts.

    The aircraft does not move; only the lag and delay states do. Output: the total force
    along z (N), the generalised force on the rigid heave coordinate.
    """
    n = flying.n_modes
    A, B = flying.system.A, flying.system.B
    rest = slice(2 * n, A.shape[0])
    force = flying.assembly.mass @ A[n : 2 * n, rest]
    direct = flying.assembly.mass @ B[n : 2 * n]
    return A[rest, rest], B[rest], force[2:3], direct[2:3]


@pytest.mark.parametrize("order", [1, 2, 3])
def test_the_gust_reaches_the_tail_x_over_v_later(order: int) -> None:
    # A step of w_g (down) at t = 0 pushes the held aircraft down at once by the wing's
    # quasi-steady lift and, through the Padé delay, by the tail's. Whatever the Padé order,
    # the mean arrival time of the tail's share, int (F(inf) - F(t)) dt / F_tail, is the
    # delay (x_ac - x_tail) / V exactly (the approximant matches the delay's first moment).
    no_fin = replace(FLYING, vertical_tail=None)
    flying = flying_aircraft(no_fin, delay_order=order, **{**QUASI_STEADY_RIGID, "rigid": True})
    A, B, C, D = held_vertical_force(flying)
    flight, wing, tail = FLYING.flight, FLYING.wing, FLYING.horizontal_tail
    V = flight.airspeed_m_s
    q = 0.5 * flight.density_kg_m3 * V**2
    wing_share = -q * 2.0 * wing.semi_span * wing.chord * 2.0 * math.pi / V
    tail_share = -q * tail.area_m2 * tail.lift_curve_slope / V
    # Plus the drags' tilt with the downward gust: D0 / V of it, along -z, on the wing.
    drag_share = -q * 2.0 * wing.semi_span * wing.chord * flight.drag_coefficient / V
    w = 2  # the w_g input
    steady = D[0, w] - (C @ np.linalg.solve(A, B))[0, w]
    assert steady == pytest.approx(wing_share + tail_share + drag_share, rel=1e-12)
    mean_delay = (C @ np.linalg.solve(A, np.linalg.solve(A, B)))[0, w] / tail_share
    x_ac = (wing.section.elastic_axis - 0.25) * wing.chord
    assert mean_delay == pytest.approx((x_ac - tail.position_m[0]) / V, rel=1e-9)


def test_each_tail_s_load_output_is_its_quasi_steady_lift() -> None:
    # N.horizontal_tail (along FE z) and N.vertical_tail (along FE y), in N, from the tail's
    # own angle of attack: a pitch or yaw angle (alpha = -ry, beta = rz), a plunge or side
    # velocity (-v / V) and the gust, which arrives (x_ac - x_tail) / V late. The horizontal
    # tail's trim lift L_t also changes with the airspeed, 2 u_rel / V L_t.
    flying = flying_aircraft(FLYING, delay_order=2, **QUASI_STEADY_RIGID)
    system = flying.system
    names, states = list(system.output_names), list(system.state_names)
    assert names[-2:] == ["N.horizontal_tail", "N.vertical_tail"]
    assert system.output_units[-2:] == ("N", "N")
    flight, wing = FLYING.flight, FLYING.wing
    V = flight.airspeed_m_s
    q = 0.5 * flight.density_kg_m3 * V**2
    x_ac = (wing.section.elastic_axis - 0.25) * wing.chord
    C, D = system.C, system.D
    rest = [k for k, name in enumerate(states) if name.startswith("delay.")]
    A_d, B_d = system.A[np.ix_(rest, rest)], system.B[rest]
    u, v, w = 0, 1, 2
    for row, tail, angle, velocity, gust, sign in (
        (-2, FLYING.horizontal_tail, "rigid.ry", "drigid.uz", w, -1.0),
        (-1, FLYING.vertical_tail, "rigid.rz", "drigid.uy", v, 1.0),
    ):
        qsa = q * tail.area_m2 * tail.lift_curve_slope
        assert C[row, states.index(angle)] == pytest.approx(sign * qsa, rel=1e-12)
        assert C[row, states.index(velocity)] == pytest.approx(-qsa / V, rel=1e-12)
        c = C[row, rest]
        steady = D[row, gust] - c @ np.linalg.solve(A_d, B_d[:, gust])
        assert steady == pytest.approx(sign * qsa / V, rel=1e-12)
        mean_delay = c @ np.linalg.solve(A_d, np.linalg.solve(A_d, B_d[:, gust])) / steady
        assert mean_delay == pytest.approx((x_ac - tail.position_m[0]) / V, rel=1e-9)
    lift = flying.trim.tail_lift_n
    steady_u = D[-2, u] - C[-2, rest] @ np.linalg.solve(A_d, B_d[:, u])
    assert steady_u == pytest.approx(-2.0 * lift / V, rel=1e-12)
    assert C[-2, states.index("drigid.ux")] == pytest.approx(2.0 * lift / V, rel=1e-12)


def test_without_the_delay_the_tail_lifts_at_once() -> None:
    flying = flying_aircraft(FLYING, delay_order=0, **QUASI_STEADY_RIGID)
    assert not any(name.startswith("delay.") for name in flying.system.state_names)
    A = held_vertical_force(flying)[0]
    assert A.shape == (0, 0)


@pytest.fixture(scope="module")
def unsteady():
    """The UAV in flight, elastic (12 modes), Wagner lift, Küssner gusts, apparent mass."""
    return flying_aircraft(FLYING, n_modes=12)


def test_the_outputs_are_named_and_the_accelerations_are_the_rates_derivatives(unsteady) -> None:
    system = unsteady.system
    dofs = ("ux", "uy", "uz", "rx", "ry", "rz")
    assert system.input_names == ("u_g", "v_g", "w_g", "p_g")
    assert system.input_units == ("m/s", "m/s", "m/s", "rad/s")
    fuselage = tuple(f"{prefix}F.{d}" for prefix in ("", "d", "dd") for d in dofs)
    assert system.output_names == (*fuselage, "N.horizontal_tail", "N.vertical_tail")
    assert system.output_units[:3] == ("m", "m", "m")
    assert system.output_units[9:12] == ("rad/s", "rad/s", "rad/s")
    assert system.output_units[12] == "m/s^2"
    assert system.output_units[17] == "rad/s^2"
    # d/dt of a velocity output is its acceleration output: C_acc = C_vel A, D_acc = C_vel B.
    C, D = system.C, system.D
    np.testing.assert_allclose(C[12:18], C[6:12] @ system.A, atol=1e-12 * np.abs(C[12:18]).max())
    np.testing.assert_allclose(D[12:18], C[6:12] @ system.B, atol=1e-12 * np.abs(D[12:18]).max())
    assert np.all(D[:12] == 0.0)


def test_every_fuselage_dof_moves_in_turbulence(unsteady) -> None:
    # Each ddF.* responds to the gusts (u, v, w, p): the transfer's energy over 0.05 to 50 Hz
    # (its H2 norm over the band; the accelerations have a feed-through, so the full-band
    # norm is infinite), and the RMS under a short moderate Dryden record, are each above 1e-3
    # of the largest. (The spiral mode diverges slowly, so there is no stationary RMS.)
    system = unsteady.system
    A, B = system.A, system.B
    rows = slice(12, 18)
    C, D = system.C[rows], system.D[rows]
    n_a = A.shape[0]
    frequencies = np.geomspace(0.05, 50.0, 80)
    omega = 2.0 * np.pi * frequencies
    power = np.zeros(6)
    for k in range(omega.size - 1):
        H = C @ np.linalg.solve(1j * omega[k] * np.eye(n_a) - A, B) + D
        power += np.sum(np.abs(H) ** 2, axis=1) * (omega[k + 1] - omega[k]) / (2.0 * np.pi)
    norms = np.sqrt(power)
    assert np.all(norms > 1e-3 * norms.max()), dict(
        zip(system.output_names[rows], norms, strict=True)
    )
    field = low_altitude_field(100.0, 25.0, Severity.MODERATE, wingspan_m=3.625)
    dt = 0.01
    record = generate(field, duration_s=10.0, dt=dt, seed=7)
    u = np.column_stack([record.channel(c) for c in ("u", "v", "w", "p")])
    # Zero-order hold, exactly: the exponential of [[A, B], [0, 0]] dt (A is singular).
    block = np.zeros((n_a + 4, n_a + 4))
    block[:n_a, :n_a], block[:n_a, n_a:] = A * dt, B * dt
    hold = scipy.linalg.expm(block)
    Ad, Bd = hold[:n_a, :n_a], hold[:n_a, n_a:]
    x = np.zeros(n_a)
    out = np.empty((u.shape[0], 6))
    for k, uk in enumerate(u):
        out[k] = C @ x + D @ uk
        x = Ad @ x + Bd @ uk
    simulated = out[200:].std(axis=0)
    assert np.all(simulated > 1e-3 * simulated.max()), simulated


def test_an_extra_output_reads_the_fe_displacements(unsteady) -> None:
    labels = unsteady.model.structural.dof_labels
    reading = np.zeros((2, len(labels)))
    reading[0, labels.index("F.uz")] = 1.0
    reading[1, labels.index("R30.uz")] = 1.0
    flying = flying_aircraft(
        FLYING,
        n_modes=12,
        output_vectors=reading,
        output_names=("heave", "tip"),
        output_units=("m", "m"),
    )
    assert flying.system.output_names[18:20] == ("heave", "tip")
    np.testing.assert_allclose(flying.system.C[18], flying.system.C[2], rtol=1e-12, atol=0)
    basis = flying.assembly.basis
    np.testing.assert_allclose(
        flying.system.C[19, : flying.n_modes], basis[labels.index("R30.uz")], rtol=1e-12
    )


def test_the_rigid_body_modes_carry_no_structural_damping(unsteady) -> None:
    assert np.all(unsteady.assembly.damping[:6] == 0.0)
    omega = unsteady.assembly.omega_rad_s
    np.testing.assert_allclose(unsteady.assembly.damping[6:], 2 * 0.05 * omega[6:], rtol=1e-12)
    assert np.all(omega[6:] > 0.0)


def test_the_state_matrix_is_the_system_s_at_its_own_speed(unsteady) -> None:
    np.testing.assert_array_equal(unsteady.state_matrix(25.0), unsteady.system.A)
    faster = unsteady.state_matrix(40.0)
    assert faster.shape == unsteady.system.A.shape
    assert not np.allclose(faster, unsteady.system.A)


def test_bad_aircraft_and_arguments_are_refused() -> None:
    with pytest.raises(ValidationError, match=r'supports\.kind: expected "flight"'):
        flying_aircraft(default_aircraft())
    with pytest.raises(ValidationError, match=r"aircraft\.flight: a flying aircraft needs"):
        flying_aircraft(replace(FLYING, flight=None))
    with pytest.raises(ValidationError, match="n_modes: expected an integer >= 6"):
        flying_aircraft(FLYING, n_modes=3)
    with pytest.raises(ValidationError, match=r"output_vectors: expected shape \(n_outputs"):
        flying_aircraft(FLYING, n_modes=8, output_vectors=np.zeros((1, 5)))
    with pytest.raises(ValidationError, match="lift: expected one of"):
        flying_aircraft(FLYING, lift="fast")


def test_the_trim_loads_give_the_classic_speed_and_attitude_derivatives() -> None:
    # The generalised forces on the rigid coordinates per unit rigid motion, against the
    # classic derivatives (Etkin & Reid 1996, sec. 5.x, constant C_L and C_D, FE axes, z up):
    # X_u = -2 D0 / V and Z_u = 2 W / V (dynamic pressure); X_w = -W / V (the lift tilting
    # with the flight path: the body-axis -m g theta at theta = gamma); Y_phi = -W (the lift
    # rolling with the wings: the body-axis m g phi); L_r = -2 sum L0 y^2 / V and
    # N_p = sum L0 y^2 / V (each strip's airspeed and inflow change, rigid trim lift).
    config = replace(
        FLYING, vertical_tail=None, fuselage=replace(FLYING.fuselage, side_force_slope=0.0)
    )
    flying = flying_aircraft(config, **QUASI_STEADY_RIGID)
    A, mass = flying.system.A, flying.assembly.mass
    force = mass @ A[6:12]  # (6, n_states): per unit state
    names = flying.system.state_names
    trim = flying.trim
    V, W, D0 = trim.airspeed_m_s, trim.weight_n, trim.drag_n
    u, w, p, r = (names.index(f"drigid.{d}") for d in ("ux", "uz", "rx", "rz"))
    phi = names.index("rigid.rx")
    assert force[0, u] == pytest.approx(-2.0 * D0 / V, rel=1e-12)
    assert force[2, u] == pytest.approx(2.0 * W / V, rel=1e-12)
    assert force[0, w] == pytest.approx(-W / V, rel=1e-12)
    assert force[1, phi] == pytest.approx(-W, rel=1e-12)
    y, _ = strip_geometry(config)
    lift = trim.strip_lifts_n  # uniform: the rigid wing's
    np.testing.assert_allclose(
        lift,
        lift[1] * flying.assembly.strips.widths_m / flying.assembly.strips.widths_m[1],
        rtol=1e-12,
    )
    moment = float(np.sum(lift * y**2))
    assert force[3, r] == pytest.approx(-2.0 * moment / V, rel=1e-12)
    assert force[5, p] == pytest.approx(moment / V, rel=1e-12)
