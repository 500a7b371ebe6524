"""The free-flying aeroelastic aircraft as one linear, continuous state space.

:func:`flying_aircraft` linearises a beam-wing aircraft with ``[supports] kind = "flight"``
about trimmed level flight (:mod:`fusevib.flight.trim`) at its ``[flight]`` condition.

**Frame.** The equations are written in an inertial frame that moves with the trimmed flight
path at the airspeed ``V``; its axes are the FE axes at trim (x forward along the flight path,
z up, y along the wing called "right", ``R1 ..``, which is the pilot's left: the frame is
right-handed). The outputs are the motion of the fuselage node relative to the trimmed path in
these axes. The trim angle of attack is each surface's incidence (rigging) relative to the
path, so the structure is not rotated at trim.

**Structure.** The free-free FE model: the six exact rigid-body motions of the fuselage node
(:func:`fusevib.structure.fe.aircraft_model.rigid_body_modes`: no structural damping) and the
lowest ``n_modes - 6`` elastic modes (unit modal mass, the aircraft's modal or Rayleigh
damping), ``q = [R, Phi] z``. ``rigid=True`` keeps the six rigid-body motions only.

**Wings.** Unsteady strips at every beam node and at the two roots (the roots' half elements,
which :mod:`fusevib.aero.strip` leaves out, move with the fuselage here and carry
``1 / (2 n_elements)`` of the lift): Theodorsen's apparent mass (``apparent_mass``), the
circulatory lift at the quarter chord from the three-quarter-chord downwash through Wagner's
function (R. T. Jones's two lag states per strip) or at once, and the vertical gust through
Küssner's function (Sears & Sparks's two lag states) or at once, exactly as
:mod:`fusevib.aero.strip`. Each strip's plunge and twist are those of the free aircraft, so
heave, roll times the span station, pitch and the wings' bending and torsion all make lift:
aerodynamic damping and stiffness come out of the model.

**Tails and fuselage** (quasi-steady, no apparent mass, no lag, no downwash from the wing at
the tail): the horizontal tail lifts ``q S a alpha`` along z with
``alpha = -ry + (w_gust - v_z) / V`` at its aerodynamic centre (``v = v_F + omega x r``); the
fin pushes ``q S a beta`` along y with ``beta = rz + (v_gust - v_y) / V``; the fuselage's
side force is ``-q S_side C_Y_beta (rz + (v_gust - v_y) / V)`` at the fuselage node.

**Trim loads.** With the trim lift ``L0`` of each strip and of the tail, the drag ``D0 = q S
C_D`` spread uniformly over the wing strips (``q c dy C_D`` each, at their nodes) and the
thrust ``T0 = D0`` (along the body x, at the fuselage node):

- a change of airspeed ``u_rel = v_x - u_gust`` (``v_x`` the surface's own, ``omega x r``
  included) changes each lift by ``2 u_rel / V L0`` and each drag by ``2 u_rel / V D0`` (so a
  tailwind gust ``u_g > 0``, air moving forward, lowers the airspeed and the drag: the held
  aircraft feels ``+2 D0 u_g / V`` along x);
- each trim lift stays perpendicular to its local relative wind: it tilts forward by the
  inflow angle ``(w_gust - v_z) / V`` at its quarter chord, where it acts (the bound vortex:
  ``+L0 (w_gust - v_z) / V`` along x) and rolls with its
  surface (``-L0 rx`` along y); each drag tilts with the wind (``D0 (gust - v) / V`` across
  it: Etkin & Reid's ``C_z_alpha = -(C_L_alpha + C_D)``, and a roll-damping share
  ``-rho V C_D sum c dy y^2 / 2``); the thrust turns with the body (``T0 (0, rz, -ry)``);
- the trim loads' points turn with the aircraft (the weight at the centre of mass): a moment
  ``sum (theta x r_i) x F0_i`` on the fuselage, zero unless lift and weight are offset in z.

Gravity itself is constant in this frame and balanced at trim; what a body-axis formulation
writes as the weight turning with the attitude (``-m g theta`` along x, ``+m g phi`` along
body y) appears here, as it physically is, as the trim lift ``L0 = m g`` tilting with the
flight path and rolling with the wings (``-m g rx`` along FE y), so the phugoid and the spiral
mode exist. The trim lift of each strip is that of the deflected wing (its static twist
redistributes the lift along the span, :mod:`fusevib.flight.trim`). Left out: the trim loads'
geometric stiffness on the elastic wing, the static deflection's change of the geometry, the
lag of the lift change that follows an airspeed change (quasi-steady), induced drag, and the
spanwise induced flow (strip theory: the 2-D slope ``lift_curve_slope`` on every strip, no tip
loss).

**For a rigid-aircraft check** (``rigid=True, lift=QUASI_STEADY, gust=QUASI_STEADY,
apparent_mass=False``): the wing's strips are :func:`fusevib.flight.surfaces.flight_strips`,
i.e. :func:`fusevib.aero.strip.wing_strips` plus the two roots' half elements (both wings
``2 semi_span chord`` in all); each lifts at its quarter chord ``x = (elastic_axis - 1/4)
chord`` from the three-quarter-chord downwash ``V alpha - v_z + b (1/2 - a) alpha'`` (so a
pitch rate lifts each strip a little, and the lift's moment about the elastic axis is kept),
and each drags ``q c dy C_D``.

**Gusts** (inputs ``u_g, v_g, w_g, p_g``: the turbulence generator's ``u, v, w`` in m/s,
forward, right, down, and ``p`` in rad/s, same signs and units): the FE gust velocity at span
station ``y`` is ``(u, v, -(w + p y))`` (:func:`fusevib.flight.assembly.gust_map`, the same
spanwise gust ``w + p y`` as :func:`fusevib.loads.aero.spanwise_vertical_gust`). The wing and
the fuselage see it at once; each tail ``dx = x_ac - x_tail`` behind the wing's quarter chord
sees it ``dx / V`` later, through a Padé delay of order ``delay_order`` on the channels it
uses (``0``: no delay).

**Outputs**, in this order: ``F.ux .. F.rz`` (m, rad: the fuselage node relative to the
trimmed path), ``dF.ux .. dF.rz`` (m/s, rad/s), ``ddF.ux .. ddF.rz`` (m/s^2, rad/s^2:
accelerations in the inertial frame; an accelerometer's specific force along the body axes
adds ``-g (ry, -rx, 0)``), then one per row of ``output_vectors`` (linear readings of the FE
displacement vector, e.g. patch voltages), then ``N.horizontal_tail`` and ``N.vertical_tail``
(N, those present: each tail's own quasi-steady normal force change, along its trim lift
direction, FE ``z`` and ``y``). States: the coordinates ``rigid.ux .. rigid.rz``,
``eta7 ..``, their rates (prefix ``d``), the lag states, the delay states.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from fusevib.aero.strip import GustModel, LiftModel
from fusevib.analysis.modal import modal_analysis
from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.fuselage import FUSELAGE_FE_LABELS
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import FloatArray, as_count, as_enum, as_scalar
from fusevib.flight.assembly import GUST_INPUTS, GUST_UNITS, FlightAssembly
from fusevib.flight.surfaces import flight_strips, rigid_reading, tail_surfaces
from fusevib.flight.trim import Trim
from fusevib.structure.aircraft import AircraftConfig, SupportKind, WingStructure
from fusevib.structure.fe.aircraft_model import AircraftModel, build_aircraft, rigid_body_modes

if TYPE_CHECKING:
    from fusevib.flight.modes import FlightMode

#: Names of the rigid-body coordinates (motions of the fuselage node).
RIGID_COORDINATES = tuple(f"rigid.{label.split('.')[1]}" for label in FUSELAGE_FE_LABELS)
#: Number of rigid-body coordinates.
N_RIGID = 6


@dataclass(frozen=True, eq=False)
class FlyingAircraft:
    """The flying aircraft's state space at its trimmed flight (see the module docstring).

    Attributes
    ----------
    model : AircraftModel
        The free-free FE aircraft.
    trim : Trim
        Its trimmed level flight.
    system : StateSpaceModel
        Continuous: inputs ``u_g, v_g, w_g, p_g``; outputs ``F.*``, ``dF.*``, ``ddF.*``,
        extras, ``N.*`` (the tails' loads).
    assembly : FlightAssembly
        What rebuilds the equations at another airspeed.
    output_vectors : ndarray, shape (n_extra, n_dof)
        The extra outputs' readings of the FE displacements.
    output_names, output_units : tuple of str
        Their names and units.
    """

    model: AircraftModel
    trim: Trim
    system: StateSpaceModel
    assembly: FlightAssembly
    output_vectors: FloatArray
    output_names: tuple[str, ...]
    output_units: tuple[str, ...]

    @property
    def n_modes(self) -> int:
        """Coordinates: six rigid-body motions plus the elastic modes."""
        return self.assembly.n_coordinates

    @property
    def air_density(self) -> float:
        """kg/m^3."""
        return self.trim.density_kg_m3

    @property
    def airspeed_m_s(self) -> float:
        """The trimmed airspeed ``V`` (m/s)."""
        return self.trim.airspeed_m_s

    def state_matrix(self, airspeed_m_s: float) -> FloatArray:
        """Return ``A`` (1/s) of the same aircraft re-trimmed at ``airspeed_m_s`` (m/s)."""
        V = as_scalar(airspeed_m_s, "airspeed_m_s", positive=True, unit="m/s")
        return self.assembly.matrices(V).A

    def at_airspeed(self, airspeed_m_s: float) -> FlyingAircraft:
        """Return the same aircraft re-trimmed and linearised at ``airspeed_m_s`` (m/s)."""
        V = as_scalar(airspeed_m_s, "airspeed_m_s", positive=True, unit="m/s")
        return _assemble(
            self.assembly, V, self.output_vectors, self.output_names, self.output_units
        )

    def flight_modes(self) -> tuple[FlightMode, ...]:
        """Short period, phugoid, roll subsidence, Dutch roll and spiral: see :func:`flight_modes`."""
        from fusevib.flight.modes import flight_modes

        return flight_modes(self)


def _basis(
    model: AircraftModel, n_modes: int, rigid: bool
) -> tuple[FloatArray, FloatArray, FloatArray, tuple[str, ...]]:
    """Rigid-body motions and elastic modes: ``basis``, ``omega``, damping terms, names."""
    R = rigid_body_modes(model)
    M = model.structural.M
    if rigid:
        return R, np.zeros(N_RIGID), np.zeros(N_RIGID), RIGID_COORDINATES
    modes = modal_analysis(model.structural, n_modes=n_modes)
    omega = np.asarray(modes.natural_frequencies_rad_s)
    if omega.size > N_RIGID and omega[N_RIGID - 1] > 1e-3 * omega[N_RIGID]:
        raise ModelError(
            f"model: expected six rigid-body modes of the free aircraft, got the 6th at "
            f"{omega[N_RIGID - 1] / (2 * math.pi):.4g} Hz and the 7th at "
            f"{omega[N_RIGID] / (2 * math.pi):.4g} Hz"
        )
    elastic = np.asarray(modes.mode_shapes)[:, N_RIGID:]
    # Remove round-off rigid-body content, so that the positions stay decoupled.
    rigid_mass = R.T @ (M @ R)
    elastic = elastic - R @ np.linalg.solve(rigid_mass, R.T @ (M @ elastic))
    omega_e = omega[N_RIGID:]
    damping = np.concatenate(
        [np.zeros(N_RIGID), model.config.modal_damping(omega_e) if omega_e.size else []]
    )
    names = RIGID_COORDINATES + tuple(f"eta{r + 1}" for r in range(N_RIGID, omega.size))
    return np.hstack([R, elastic]), np.concatenate([np.zeros(N_RIGID), omega_e]), damping, names


def flying_aircraft(
    aircraft: AircraftConfig,
    *,
    n_modes: int = 30,
    lift: LiftModel = LiftModel.WAGNER,
    gust: GustModel = GustModel.KUSSNER,
    apparent_mass: bool = True,
    rigid: bool = False,
    delay_order: int = 2,
    output_vectors: np.ndarray | None = None,
    output_names: Sequence[str] = (),
    output_units: Sequence[str] = (),
    lift_curve_slope: float = 2.0 * math.pi,
) -> FlyingAircraft:
    """Linearise the flying ``aircraft`` about trimmed level flight (see the module docstring).

    Inputs ``("u_g", "v_g", "w_g", "p_g")`` (m/s, m/s, m/s, rad/s: the turbulence
    generator's ``u, v, w, p``, forward, right, down). Outputs ``F.ux, F.uy, F.uz, F.rx, F.ry,
    F.rz`` (m, rad), ``dF.ux .. dF.rz`` (m/s, rad/s), ``ddF.ux .. ddF.rz`` (m/s^2, rad/s^2),
    then ``output_names``.

    Parameters
    ----------
    aircraft : AircraftConfig
        A beam-wing aircraft with ``supports.kind`` FLIGHT and a ``flight`` condition.
    n_modes : int, default 30
        Lowest modes of the free aircraft kept, the six rigid-body ones included (6 to
        ``n_dof - 1``).
    lift : LiftModel, default WAGNER
        The wings' circulatory lift from the motion.
    gust : GustModel, default KUSSNER
        The wings' circulatory lift from the vertical gust.
    apparent_mass : bool, default True
        Whether the wings carry Theodorsen's non-circulatory (apparent-mass) loads.
    rigid : bool, default False
        Keep the six rigid-body motions only (no elastic mode).
    delay_order : int, default 2
        Order of the Padé delay of the gust from the wing to each tail (0: no delay).
    output_vectors : ndarray, shape (n_extra, n_dof), optional
        Extra outputs, each linear in the FE displacement vector.
    output_names, output_units : sequence of str
        Their names (default ``r1 ..``) and units (default none).
    lift_curve_slope : float, default 2 pi
        The wing strips' section lift slope (1/rad).

    Returns
    -------
    FlyingAircraft

    Raises
    ------
    ValidationError
        If the aircraft is not a flying beam-wing one, cannot trim (a tailless aircraft off its
        aerodynamic centre, a tail ahead of the wing), or an argument is out of range.
    ModelError
        If the free FE model does not have six rigid-body modes, or the elastic wing has no
        static trim (static aeroelastic divergence at that airspeed).

    See Also
    --------
    FlyingAircraft.flight_modes : the named flight modes.
    fusevib.flight.flutter.flight_flutter_sweep : V-g, V-f, flutter and divergence.
    """
    if aircraft.supports.kind is not SupportKind.FLIGHT:
        raise ValidationError(
            f'aircraft.supports.kind: expected "flight" for a flying aircraft, got '
            f'"{aircraft.supports.kind.value}"'
        )
    if aircraft.flight is None:
        raise ValidationError(
            "aircraft.flight: a flying aircraft needs its [flight] condition (airspeed, "
            "altitude or density), got none"
        )
    if aircraft.wing.structure is not WingStructure.BEAM:
        raise ValidationError(
            f'aircraft.wing.structure: flight needs a beam wing, got "'
            f'{aircraft.wing.structure.value}"'
        )
    lift = as_enum(lift, LiftModel, "lift")
    gust = as_enum(gust, GustModel, "gust")
    order = as_count(delay_order, "delay_order")
    slope = as_scalar(lift_curve_slope, "lift_curve_slope", positive=True, unit="1/rad")
    model = build_aircraft(aircraft)
    n_dof = model.structural.n_dof
    if not rigid:
        count = as_count(n_modes, "n_modes", minimum=N_RIGID)
        if count >= n_dof:
            raise ValidationError(f"n_modes: expected 6 to {n_dof - 1}, got {count}")
        n_modes = count
    basis, omega, damping, names = _basis(model, n_modes, bool(rigid))
    extra = np.zeros((0, n_dof)) if output_vectors is None else np.asarray(output_vectors, float)
    if extra.ndim != 2 or extra.shape[1] != n_dof:
        raise ValidationError(
            f"output_vectors: expected shape (n_outputs, {n_dof}), got {extra.shape}"
        )
    extra_names = tuple(output_names) or tuple(f"r{j + 1}" for j in range(extra.shape[0]))
    extra_units = tuple(output_units) or ("",) * extra.shape[0]
    if len(extra_names) != extra.shape[0] or len(extra_units) != extra.shape[0]:
        raise ValidationError(
            f"output_names, output_units: expected {extra.shape[0]} of each (one per row of "
            f"output_vectors), got {len(extra_names)} and {len(extra_units)}"
        )
    assembly = FlightAssembly(
        model=model,
        flight=aircraft.flight,
        basis=basis,
        omega_rad_s=omega,
        mass=np.asarray(basis.T @ (model.structural.M @ basis)),
        damping=damping,
        strips=flight_strips(model, lift_curve_slope=slope),
        tails=tail_surfaces(model),
        lift=lift,
        gust=gust,
        apparent_mass=bool(apparent_mass),
        delay_order=order,
        coordinate_names=names,
    )
    return _assemble(assembly, aircraft.flight.airspeed_m_s, extra, extra_names, extra_units)


def _assemble(
    assembly: FlightAssembly,
    airspeed_m_s: float,
    extra: FloatArray,
    extra_names: tuple[str, ...],
    extra_units: tuple[str, ...],
) -> FlyingAircraft:
    equations = assembly.matrices(airspeed_m_s)
    A, B, trim = equations.A, equations.B, equations.trim
    n = assembly.n_coordinates
    fuselage = rigid_reading(assembly.model, np.zeros(3)) @ assembly.basis  # (6, n)
    readings = extra @ assembly.basis
    size = A.shape[0]
    rate = slice(n, 2 * n)
    displacement = np.zeros((6, size))
    displacement[:, :n] = fuselage
    velocity = np.zeros((6, size))
    velocity[:, rate] = fuselage
    acceleration = fuselage @ A[rate]
    extras = np.zeros((readings.shape[0], size))
    extras[:, :n] = readings
    C = np.vstack([displacement, velocity, acceleration, extras, equations.tail_load_C])
    D = np.zeros((C.shape[0], B.shape[1]))
    D[12:18] = fuselage @ B[rate]
    D[C.shape[0] - len(equations.tail_names) :] = equations.tail_load_D
    tail_names = tuple(f"N.{name}" for name in equations.tail_names)
    dofs = [label.split(".")[1] for label in FUSELAGE_FE_LABELS]
    units = ["m" if d.startswith("u") else "rad" for d in dofs]
    system = StateSpaceModel(
        A=A,
        B=B,
        C=C,
        D=D,
        input_names=GUST_INPUTS,
        input_units=GUST_UNITS,
        output_names=tuple(f"F.{d}" for d in dofs)
        + tuple(f"dF.{d}" for d in dofs)
        + tuple(f"ddF.{d}" for d in dofs)
        + extra_names
        + tail_names,
        output_units=tuple(units)
        + tuple(f"{u}/s" for u in units)
        + tuple(f"{u}/s^2" for u in units)
        + extra_units
        + ("N",) * len(tail_names),
        state_names=equations.state_names,
    )
    return FlyingAircraft(
        model=assembly.model,
        trim=trim,
        system=system,
        assembly=assembly,
        output_vectors=extra,
        output_names=extra_names,
        output_units=extra_units,
    )
