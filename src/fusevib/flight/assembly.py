"""The linear equations of the flying aircraft at one airspeed: ``x' = A x + B u``.

See :func:`fusevib.flight.aircraft.flying_aircraft` for the physics; this module adds up the
loads. Generalised coordinates ``z``: the six rigid-body motions of the fuselage node (the
exact rigid-body modes, so that nothing depends on the three positions) and the elastic
modes. Every load is a linear function of ``z``, ``z'``, the lag states and the gusts; each
surface contributes

- ``K`` (N per coordinate) and ``C`` (N per coordinate rate): the generalised force
  ``K z + C z'`` it makes from the motion;
- ``E`` (N per m/s of each gust channel), undelayed (wing, fuselage, drag) or delayed
  (``E_d``, one per tail, fed by its Padé block);
- the wing's circulatory lift, ``G Q_eff``, through the Wagner and Küssner lag states.

Each tail's own normal force (N, along its lift direction at trim) is also returned as a row
over the states and the gusts (:attr:`FlightEquations.tail_load_C`, ``tail_load_D``): what a
load gauge at the tail's root reads (:mod:`fusevib.sensing.tail_gauge`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from fusevib.aero.indicial import KUSSNER_SEARS_SPARKS, WAGNER_JONES, IndicialApproximation
from fusevib.aero.strip import GustModel, LiftModel
from fusevib.core.validation import FloatArray
from fusevib.flight.gust_delay import delay_block
from fusevib.flight.surfaces import FlightStrips, TailSurface, rigid_reading
from fusevib.flight.trim import MassProperties, Trim, mass_properties, solve_trim
from fusevib.structure.aircraft import FlightCondition
from fusevib.structure.fe.aircraft_model import AircraftModel

#: The gust inputs, the turbulence generator's ``u, v, w`` (m/s) and ``p`` (rad/s).
GUST_INPUTS = ("u_g", "v_g", "w_g", "p_g")
GUST_UNITS = ("m/s", "m/s", "m/s", "rad/s")


@dataclass(frozen=True, eq=False)
class FlightEquations:
    """The flying aircraft's equations at one airspeed: ``x' = A x + B u``, and its tails' loads.

    Attributes
    ----------
    A : ndarray, shape (n_states, n_states)
        State matrix (1/s).
    B : ndarray, shape (n_states, 4)
        Input matrix, per unit of each gust input (:data:`GUST_INPUTS`).
    trim : Trim
        The trimmed level flight linearised about.
    state_names : tuple of str
    tail_names : tuple of str
        The tails present, in the order of :func:`fusevib.flight.surfaces.tail_surfaces`.
    tail_load_C : ndarray, shape (n_tails, n_states)
        Each tail's normal force change (N) per unit of each state: the quasi-steady lift
        along its trim lift direction (FE ``z`` for the horizontal tail, ``y`` for the fin).
    tail_load_D : ndarray, shape (n_tails, 4)
        The same per unit of each gust input (N per m/s or per rad/s).
    """

    A: FloatArray
    B: FloatArray
    trim: Trim
    state_names: tuple[str, ...]
    tail_names: tuple[str, ...]
    tail_load_C: FloatArray
    tail_load_D: FloatArray


def gust_map(y_m: float) -> FloatArray:
    """Gust velocity (m/s, FE axes) at span station ``y_m`` per unit gust input: shape (3, 4).

    The turbulence generator's body axes are forward, right, down, and the existing wing
    loads take its spanwise vertical gust ``w + p y`` (down) with ``y`` the FE span station
    (:func:`fusevib.loads.aero.spanwise_vertical_gust`). To drive both models with the same
    record the same way, the FE gust velocity is ``(u, v, -(w + p y))``: ``u`` along FE ``x``,
    ``v`` along FE ``y`` and the vertical one upward. (FE ``y`` points to the pilot's left,
    so this reflects the record's ``v`` and ``p`` in the aircraft's plane of symmetry: an
    isotropic turbulence field's statistics do not change.)
    """
    return np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, -1.0, -y_m]])


def _outer(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.asarray(np.outer(a, b))


def _lag(
    model: IndicialApproximation | None, n: int, speed: float, semichord: float
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    if model is None:
        return np.zeros((0, 0)), np.zeros((0, n)), np.zeros((n, 0)), np.eye(n)
    eye = np.eye(n)
    a, b, c, d = (
        np.asarray(np.kron(eye, m), dtype=float)
        for m in model.lag_states(speed_m_s=speed, semichord_m=semichord)
    )
    return a, b, c, d


@dataclass(frozen=True, eq=False)
class FlightAssembly:
    """Everything the equations need but the airspeed (built by ``flying_aircraft``).

    Attributes
    ----------
    model : AircraftModel
    flight : FlightCondition
        The reference flight condition (the airspeed is replaced by :meth:`matrices`'s).
    basis : ndarray, shape (n_dof, n_coordinates)
        ``q = basis z``: the six rigid-body motions, then the elastic modes.
    omega_rad_s : ndarray, shape (n_coordinates,)
        Natural frequencies (0 for the rigid-body motions).
    mass : ndarray, shape (n_coordinates, n_coordinates)
        ``basis^T M basis``.
    damping : ndarray, shape (n_coordinates,)
        Modal damping terms ``2 zeta omega`` (1/s): none on the rigid-body motions.
    strips : FlightStrips
    tails : tuple of TailSurface
    lift, gust : LiftModel, GustModel
    apparent_mass : bool
    delay_order : int
    coordinate_names : tuple of str
    """

    model: AircraftModel
    flight: FlightCondition
    basis: FloatArray
    omega_rad_s: FloatArray
    mass: FloatArray
    damping: FloatArray
    strips: FlightStrips
    tails: tuple[TailSurface, ...]
    lift: LiftModel
    gust: GustModel
    apparent_mass: bool
    delay_order: int
    coordinate_names: tuple[str, ...]

    @property
    def n_coordinates(self) -> int:
        """Rigid-body motions plus elastic modes."""
        return int(self.basis.shape[1])

    def trim(self, airspeed_m_s: float) -> Trim:
        """Trimmed level flight at ``airspeed_m_s`` (m/s)."""
        flight = replace(self.flight, airspeed_m_s=airspeed_m_s)
        elastic = (self.basis[:, 6:], self.omega_rad_s[6:])
        return solve_trim(
            self.model,
            self.strips,
            flight,
            self.model.config.horizontal_tail,
            elastic=elastic,
            mass=self._mass_properties,
        )

    @cached_property
    def _mass_properties(self) -> MassProperties:
        return mass_properties(self.model)

    @cached_property
    def _strip_motions(self) -> FloatArray:
        """Each strip's six motions on the coordinates: shape (6, n_strips, n_coordinates)."""
        return np.asarray(np.einsum("jkd,dc->kjc", self.strips.readings, self.basis))

    def matrices(self, airspeed_m_s: float) -> FlightEquations:
        """Return the equations (``A`` in 1/s, ``B`` per gust input) and tail loads at ``V``."""
        trim = self.trim(airspeed_m_s)
        V, rho, q = trim.airspeed_m_s, trim.density_kg_m3, trim.dynamic_pressure_pa
        n = self.n_coordinates
        s = self.strips
        b, a, slope, d = s.semichord_m, s.theodorsen_a, s.lift_curve_slope, s.ac_ahead_m
        K = np.zeros((n, n))
        Cm = np.zeros((n, n))
        E = np.zeros((n, 4))
        gx = np.array([1.0, 0.0, 0.0, 0.0])
        gy = np.array([0.0, 1.0, 0.0, 0.0])
        # Wing strips: Theodorsen's strip loads plus the trim lift's dynamic pressure and tilt.
        # Each strip's motions, rows (n_strips, n): Ux, Uy, Uz, Rx, Ry, Rz.
        Ux, Uy, Uz, Rx, Ry, Rz = self._strip_motions
        dy = np.asarray(s.widths_m)
        mass_a = np.zeros((n, n))
        if self.apparent_mass:
            k = (math.pi * rho * b**2 * dy)[:, None]
            mass_a = (
                Uz.T @ (k * Uz)
                - b * a * (Uz.T @ (k * Ry) + Ry.T @ (k * Uz))
                + b**2 * (0.125 + a**2) * (Ry.T @ (k * Ry))
            )
            Cm -= V * (Uz.T @ (k * Ry) + b * (0.5 - a) * (Ry.T @ (k * Ry)))
        Qd = -V * Ry
        Qv = -Uz - b * (0.5 - a) * Ry
        at_ac = Uz - d * Ry  # a force up at the quarter chord, on the coordinates
        G = at_ac.T * (rho * V * b * slope * dy)[None, :]
        Wu = np.stack([gust_map(float(y))[2] for y in s.span_positions_m])
        L0 = np.asarray(trim.strip_lifts_n)[:, None]
        Cm += 2.0 / V * (at_ac.T @ (L0 * Ux))  # lift x 2 u_rel / V
        E -= 2.0 / V * _outer(at_ac.T @ L0[:, 0], gx)
        Cm -= 1.0 / V * (Ux.T @ (L0 * at_ac))  # the lift tilts with the inflow at its AC
        E += 1.0 / V * (Ux.T @ (L0 * Wu))
        K -= (Uy + d * Rz).T @ (L0 * Rx)  # and rolls with the strip (at the AC)
        # Each strip's drag: along the local wind, 2 u_rel / V more of it.
        D0 = np.asarray(trim.strip_drags_n)[:, None]
        Cm -= 1.0 / V * (2.0 * Ux.T @ (D0 * Ux) + Uy.T @ (D0 * Uy) + Uz.T @ (D0 * Uz))
        E += 1.0 / V * (2.0 * _outer(Ux.T @ D0[:, 0], gx) + _outer(Uy.T @ D0[:, 0], gy))
        E += 1.0 / V * (Uz.T @ (D0 * Wu))
        # Tails and fuselage: quasi-steady, at their aerodynamic centres.
        # Per tail: its delay, E_d, and its own normal force on z, z' and the delayed gust.
        delayed: list[tuple[float, FloatArray, FloatArray, FloatArray, FloatArray]] = []
        for tail in self.tails:
            Ux, Uy, Uz, Rx, Ry, Rz = tail.reading @ self.basis
            n0 = tail.normal
            Un = n0[1] * Uy + n0[2] * Uz
            r_alpha = -(n0[2] * Ry - n0[1] * Rz)
            qsa = q * tail.surface.area_m2 * tail.surface.lift_curve_slope
            gust = gust_map(float(tail.position_m[1]))
            gn = n0 @ gust
            Ed = np.zeros((n, 4))
            K += qsa * _outer(Un, r_alpha)
            Cm -= qsa / V * _outer(Un, Un)
            Ed += qsa / V * _outer(Un, gn)
            on_z, on_rate, on_gust = qsa * r_alpha, -qsa / V * Un, qsa / V * gn
            lift = trim.tail_lift_n if tail.name == "horizontal_tail" else 0.0
            if lift != 0.0:
                Cm += 2.0 * lift / V * _outer(Uz, Ux)
                Ed -= 2.0 * lift / V * _outer(Uz, gx)
                on_rate = on_rate + 2.0 * lift / V * Ux
                on_gust = on_gust - 2.0 * lift / V * gx
                Cm -= lift / V * _outer(Ux, Uz)
                Ed += lift / V * _outer(Ux, gust[2])
                K -= lift * _outer(Uy, Rx)
            tau = max(0.0, (d - float(tail.position_m[0])) / V)
            delayed.append((tau, Ed, on_z, on_rate, on_gust))
        fuselage = self.model.config.fuselage
        Ux, Uy, Uz, Rx, Ry, Rz = rigid_reading(self.model, np.zeros(3)) @ self.basis
        gust0 = gust_map(0.0)
        if fuselage.side_force_slope != 0.0:
            qsa = -q * fuselage.side_area_m2 * fuselage.side_force_slope
            K += qsa * _outer(Uy, Rz)
            Cm -= qsa / V * _outer(Uy, Uy)
            E += qsa / V * _outer(Uy, gust0[1])
        # The thrust that balances the drag turns with the body (at the fuselage node).
        K += trim.drag_n * (_outer(Uy, Rz) - _outer(Uz, Ry))
        # The trim loads' moment about the fuselage node as their points turn with it.
        K += np.vstack([Rx, Ry, Rz]).T @ _lever_stiffness(trim, s) @ np.vstack([Rx, Ry, Rz])
        return self._state_space(V, mass_a, K, Cm, E, G, Qd, Qv, Wu, delayed, trim)

    def _state_space(
        self,
        V: float,
        mass_a: FloatArray,
        K: FloatArray,
        Cm: FloatArray,
        E: FloatArray,
        G: FloatArray,
        Qd: FloatArray,
        Qv: FloatArray,
        Wu: FloatArray,
        delayed: list[tuple[float, FloatArray, FloatArray, FloatArray, FloatArray]],
        trim: Trim,
    ) -> FlightEquations:
        n, m = self.n_coordinates, Qd.shape[0]
        b = self.strips.semichord_m
        wagner = WAGNER_JONES if self.lift is LiftModel.WAGNER else None
        kussner = KUSSNER_SEARS_SPARKS if self.gust is GustModel.KUSSNER else None
        Al, Bl, Cl, Dl = _lag(wagner, m, V, b)
        Ak, Bk, Ck, Dk = _lag(kussner, m, V, b)
        blocks = []
        direct = E + G @ Dk @ Wu
        names: list[str] = []
        loads: list[tuple[FloatArray, FloatArray, FloatArray, FloatArray]] = []
        for tail, (tau, Ed, on_z, on_rate, on_gust) in zip(self.tails, delayed, strict=True):
            used = np.flatnonzero(np.any(Ed != 0.0, axis=0))
            Ad, Bd, Cd, Dd = delay_block(tau, self.delay_order, int(used.size))
            select = np.eye(4)[used]
            direct = direct + Ed[:, used] @ Dd @ select
            blocks.append((Ad, Bd @ select, Ed[:, used] @ Cd))
            loads.append((on_z, on_rate, on_gust[used] @ Cd, on_gust[used] @ Dd @ select))
            order = Ad.shape[0] // max(int(used.size), 1)
            names += [
                f"delay.{tail.name}.{GUST_INPUTS[c]}.{k + 1}" for c in used for k in range(order)
            ]
        nl, nk = Al.shape[0], Ak.shape[0]
        nd = sum(block[0].shape[0] for block in blocks)
        size = 2 * n + nl + nk + nd
        A = np.zeros((size, size))
        B = np.zeros((size, 4))
        z, rate = slice(0, n), slice(n, 2 * n)
        lags = slice(2 * n, 2 * n + nl)
        gusts = slice(2 * n + nl, 2 * n + nl + nk)
        Minv = np.linalg.inv(self.mass + mass_a)
        A[z, rate] = np.eye(n)
        A[rate, z] = Minv @ (-np.diag(self.omega_rad_s**2) + K + G @ Dl @ Qd)
        A[rate, rate] = Minv @ (-np.diag(self.damping) + Cm + G @ Dl @ Qv)
        A[rate, lags] = Minv @ G @ Cl
        A[rate, gusts] = Minv @ G @ Ck
        A[lags, z] = Bl @ Qd
        A[lags, rate] = Bl @ Qv
        A[lags, lags] = Al
        A[gusts, gusts] = Ak
        B[rate] = Minv @ direct
        B[gusts] = Bk @ Wu
        start = 2 * n + nl + nk
        load_C = np.zeros((len(loads), size))
        load_D = np.zeros((len(loads), 4))
        for j, ((Ad, Bd, force), (on_z, on_rate, on_delay, feed)) in enumerate(
            zip(blocks, loads, strict=True)
        ):
            block = slice(start, start + Ad.shape[0])
            A[block, block] = Ad
            B[block] = Bd
            A[rate, block] = Minv @ force
            load_C[j, z], load_C[j, rate], load_C[j, block] = on_z, on_rate, on_delay
            load_D[j] = feed
            start += Ad.shape[0]
        lag_names = [
            f"{kind}.{strip}.{i + 1}"
            for kind, count in (("wagner", nl), ("kussner", nk))
            for strip in (self.strips.names if count else ())
            for i in range(count // m)
        ]
        state_names = (
            list(self.coordinate_names)
            + [f"d{name}" for name in self.coordinate_names]
            + lag_names
            + names
        )
        return FlightEquations(
            A=A,
            B=B,
            trim=trim,
            state_names=tuple(state_names),
            tail_names=tuple(tail.name for tail in self.tails),
            tail_load_C=load_C,
            tail_load_D=load_D,
        )


def _lever_stiffness(trim: Trim, strips: FlightStrips) -> FloatArray:
    """``sum_i [F0_i x][r_i x]`` (N m/rad): the trim loads' moment change as the body turns.

    A trim load ``F0_i`` at ``r_i`` (m from the fuselage node) whose point turns with the
    aircraft by ``theta`` moves to ``r_i + theta x r_i`` and adds the moment
    ``(theta x r_i) x F0_i = [F0_i x][r_i x] theta``. The loads: each strip's lift at its
    quarter chord and its drag, the tail's lift, the weight at the centre of mass (the thrust
    acts at the node itself).
    """

    def cross(v: FloatArray) -> FloatArray:
        return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])

    total = np.zeros((3, 3))
    y = np.asarray(strips.span_positions_m)
    lift = np.asarray(trim.strip_lifts_n)
    drag = np.asarray(trim.strip_drags_n)
    # [F x][r x] summed: for F = (0, 0, L) at (d, y, 0), and F = (-D, 0, 0) at (0, y, 0).
    total += cross(np.array([0.0, 0.0, 1.0])) @ cross(
        np.array([strips.ac_ahead_m * lift.sum(), float(lift @ y), 0.0])
    )
    total += cross(np.array([-1.0, 0.0, 0.0])) @ cross(np.array([0.0, float(drag @ y), 0.0]))
    if trim.tail_position_m is not None:
        total += cross(np.array([0.0, 0.0, trim.tail_lift_n])) @ cross(trim.tail_position_m)
    total += cross(np.array([0.0, 0.0, -trim.weight_n])) @ cross(trim.center_of_mass_m)
    return total
