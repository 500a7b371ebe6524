"""The parametric aircraft: a short TOML description of wings, fuselage and supports.

Defaults are the thesis's BTE Super Hauler-sized UAV (Table 5: span 3.65 m, chord 0.65 m,
fuselage 3.048 m long and 0.323 m wide; Table 1: wings 2 kg each, fuselage 10 kg) and its
elastic foundation (32506 N/m^3 on the fuselage top face, 29818 N/m^3 on one side face).
The thesis's wing material (Table 6) is missing from its extracted text; the default wing is a
solid 0.65 m x 20.6961 mm section (the thickness of its Appendix B script) of a light
composite-like material (E = 2 GPa, nu = 0.3) whose density (90.05 kg/m^3) gives the 2 kg of
Table 1 over the 1.651 m semi-span (the Chapter 4 wing). Its first bending mode as a cantilever
is about 5.8 Hz. The fuselage height, not given either, defaults to its width.

The TOML file is read by :mod:`fusevib.io.aircraft_file` (``read_aircraft``, ``parse_aircraft``,
``default_aircraft``); this module holds the dataclasses it builds.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np

from fusevib.core.validation import ArrayInput, FloatArray


class SupportKind(enum.Enum):
    """How the fuselage is held."""

    FIXED = "fixed"  # clamped: the wings are cantilevers
    ELASTIC = "elastic"  # on the elastic foundation: the fuselage moves in 6 DOF
    FREE = "free"  # free-free: six rigid-body modes
    FLIGHT = "flight"  # free-flying, linearised about trimmed level flight (see FlightCondition)


@dataclass(frozen=True)
class SectionProperties:
    """Beam section of the wing (per unit length), flapwise = out of the wing plane.

    Attributes
    ----------
    EI_flap, EI_chord : float
        Bending stiffness (N m^2) about the chord line and about the normal to it.
    GJ : float
        Torsional stiffness (N m^2).
    EA : float
        Axial stiffness (N).
    mass_per_length : float
        kg/m.
    polar_inertia_per_length : float
        Mass polar moment of inertia per length about the elastic axis (kg m).
    elastic_axis : float
        Position of the elastic axis (the beam's reference line, the shear centre) as a
        fraction of the chord from the leading edge, ``0 < elastic_axis < 1`` (-). Default
        0.5, mid-chord.
    mass_offset_m : float
        Distance of the section's centre of mass aft of the elastic axis (m; negative when it
        lies ahead). The static unbalance per length ``S = mass_per_length * mass_offset_m``
        (kg) couples bending and torsion in the beam's mass matrix. Default 0: the centre of
        mass on the elastic axis. The aircraft file gives it as ``center_of_mass``, a fraction
        of the chord from the leading edge: ``mass_offset_m = (center_of_mass - elastic_axis)
        * chord``.
    """

    EI_flap: float
    EI_chord: float
    GJ: float
    EA: float
    mass_per_length: float
    polar_inertia_per_length: float
    elastic_axis: float = 0.5
    mass_offset_m: float = 0.0

    @property
    def static_unbalance(self) -> float:
        """Static unbalance per length ``S = m d`` (kg m/m = kg), ``d`` = :attr:`mass_offset_m`."""
        return self.mass_per_length * self.mass_offset_m

    def center_of_mass(self, chord: float) -> float:
        """Position of the centre of mass as a fraction of ``chord`` (m) from the leading edge."""
        return self.elastic_axis + self.mass_offset_m / chord

    @classmethod
    def solid(
        cls,
        chord: float,
        thickness: float,
        E: float,
        nu: float,
        rho: float,
        *,
        elastic_axis: float = 0.5,
        mass_offset_m: float = 0.0,
    ) -> SectionProperties:
        """Return the section properties of a solid rectangle ``chord x thickness`` of an isotropic material.

        ``J = c t^3 / 3 (1 - 0.63 t / c)`` (thin-rectangle torsion constant, Roark), ``G = E / (2 (1 + nu))``.
        ``elastic_axis`` and ``mass_offset_m`` are carried over as given (see the attributes).
        """
        c, t = chord, thickness
        G = E / (2.0 * (1.0 + nu))
        J = c * t**3 / 3.0 * (1.0 - 0.63 * t / c)
        return cls(
            EI_flap=E * c * t**3 / 12.0,
            EI_chord=E * t * c**3 / 12.0,
            GJ=G * J,
            EA=E * c * t,
            mass_per_length=rho * c * t,
            polar_inertia_per_length=rho * (c * t**3 + t * c**3) / 12.0,
            elastic_axis=elastic_axis,
            mass_offset_m=mass_offset_m,
        )


class WingStructure(enum.Enum):
    """How the wings are modelled."""

    BEAM = "beam"  # Timoshenko beam stick model along the elastic axis
    PLATE = "plate"  # Quad4 shell (first-order shear) plate: surface strain over the chord


@dataclass(frozen=True)
class SolidSection:
    """A solid wing plate of uniform thickness (m) and isotropic material (Pa, -, kg/m^3)."""

    thickness: float
    E: float
    nu: float
    rho: float


@dataclass(frozen=True)
class WingConfig:
    """One wing (the other is its mirror image).

    Attributes
    ----------
    semi_span : float
        Elastic length of one wing from its root at the fuselage side to its tip (m).
    chord : float
        m.
    n_elements : int
        Elements along the span (nodes at every sensor-patch boundary when equal to the patches).
    section : SectionProperties
        Beam section properties (for a solid section, those of the chord x thickness rectangle).
    solid : SolidSection or None
        The thickness and material when the section is solid (required by plate wings).
    structure : WingStructure
        Beam stick model (default) or Quad4 plate.
    chordwise_elements : int
        Plate elements across the chord (plate wings only; at least 4).
    """

    semi_span: float
    chord: float
    n_elements: int
    section: SectionProperties
    solid: SolidSection | None = None
    structure: WingStructure = WingStructure.BEAM
    chordwise_elements: int = 4


@dataclass(frozen=True)
class FuselageConfig:
    """The (stiff) fuselage, a box ``length x width x height`` of uniform density.

    Attributes
    ----------
    length, width, height : float
        m.
    mass : float
        kg.
    side_force_slope : float
        Side-force slope ``C_Y_beta`` of the fuselage in flight (1/rad, on
        :attr:`side_area_m2`; negative: sideslip to the right pushes it left). Default 0.
    """

    length: float
    width: float
    height: float
    mass: float
    side_force_slope: float = 0.0

    @property
    def side_area_m2(self) -> float:
        """Side area ``length x height`` (m^2), the reference of :attr:`side_force_slope`."""
        return self.length * self.height

    @property
    def inertia(self) -> tuple[float, float, float]:
        """Principal moments of inertia (kg m^2) about x (roll, along the length), y, z."""
        L, w, h, m = self.length, self.width, self.height, self.mass
        return (m * (w**2 + h**2) / 12.0, m * (L**2 + h**2) / 12.0, m * (L**2 + w**2) / 12.0)


@dataclass(frozen=True)
class SupportsConfig:
    """Supports of the fuselage.

    Attributes
    ----------
    kind : SupportKind
    top_face_stiffness : float
        Elastic-foundation stiffness on the top face (N/m^3: pressure per displacement).
    side_face_stiffness : float
        On one side face (N/m^3).
    """

    kind: SupportKind
    top_face_stiffness: float
    side_face_stiffness: float

    def face_springs(self, fuselage: FuselageConfig) -> dict[str, float]:
        """Equivalent springs of the foundation (a uniform k_f over each rectangular face).

        Top face (``length x width``, acting in z): ``k_z = k_f L w`` (N/m), and about the face's
        axes ``k_rx = k_f L w^3 / 12``, ``k_ry = k_f w L^3 / 12`` (N m/rad). Side face
        (``length x height``, acting in y): ``k_y = k_f L h``, ``k_rx = k_f L h^3 / 12``,
        ``k_rz = k_f h L^3 / 12``.
        """
        L, w, h = fuselage.length, fuselage.width, fuselage.height
        kt, ks = self.top_face_stiffness, self.side_face_stiffness
        return {
            "z": kt * L * w,
            "rx_top": kt * L * w**3 / 12.0,
            "ry": kt * w * L**3 / 12.0,
            "y": ks * L * h,
            "rx_side": ks * L * h**3 / 12.0,
            "rz": ks * h * L**3 / 12.0,
        }


@dataclass(frozen=True)
class LiftingSurface:
    """A rigid tail surface fixed to the fuselage: its lift acts at its aerodynamic centre.

    Attributes
    ----------
    area_m2 : float
        Planform area ``S`` (m^2).
    span_m : float
        Span (m): tip to tip for a horizontal tail, root to tip for a fin.
    position_m : tuple of float
        Aerodynamic centre ``(x, y, z)`` (m, aircraft axes from the fuselage centre; a tail
        aft of the wing has ``x < 0``, a fin above the fuselage axis ``z > 0``).
    lift_curve_slope : float
        The surface's own 3-D lift slope ``a`` (1/rad): lift ``q S a alpha``.
    """

    area_m2: float
    span_m: float
    position_m: tuple[float, float, float]
    lift_curve_slope: float


@dataclass(frozen=True)
class FlightCondition:
    """The trimmed level flight a flying aircraft is linearised about.

    Attributes
    ----------
    airspeed_m_s : float
        True airspeed ``V`` (m/s).
    altitude_m : float
        Altitude (m); with ``density_kg_m3`` left out of the file, the ISA density there.
    density_kg_m3 : float
        Air density ``rho`` (kg/m^3).
    drag_coefficient : float
        The aircraft's drag coefficient ``C_D`` at trim, on the wings' planform area (-).
    gravity_m_s2 : float
        Gravitational acceleration (m/s^2), 9.80665 (standard gravity) by default.
    """

    airspeed_m_s: float
    altitude_m: float
    density_kg_m3: float
    drag_coefficient: float = 0.03
    gravity_m_s2: float = 9.80665

    @property
    def dynamic_pressure_pa(self) -> float:
        """``q = rho V^2 / 2`` (Pa)."""
        return 0.5 * self.density_kg_m3 * self.airspeed_m_s**2


@dataclass(frozen=True)
class PointMass:
    """A payload or avionics mass (kg) at ``position`` (m, aircraft axes from the fuselage centre)."""

    name: str
    mass: float
    position: tuple[float, float, float]


@dataclass(frozen=True)
class AircraftConfig:
    """The whole aircraft description.

    Damping is modal: ``damping_ratio`` on every elastic mode, unless ``rayleigh`` gives
    ``(alpha, beta)`` (1/s, s) for ``C = alpha M + beta K``, i.e. the modal damping term
    ``2 zeta_r omega_r = alpha + beta omega_r^2`` (see :meth:`modal_damping`).

    A flying aircraft (``supports.kind`` is :attr:`SupportKind.FLIGHT`) has its trimmed flight
    in ``flight`` and may carry tails, ``horizontal_tail`` and ``vertical_tail``; the other
    configurations ignore the three.
    """

    wing: WingConfig
    fuselage: FuselageConfig
    supports: SupportsConfig
    damping_ratio: float = 0.05
    point_masses: tuple[PointMass, ...] = field(default_factory=tuple)
    rayleigh: tuple[float, float] | None = None
    horizontal_tail: LiftingSurface | None = None
    vertical_tail: LiftingSurface | None = None
    flight: FlightCondition | None = None

    @property
    def tail_names(self) -> tuple[str, ...]:
        """The tails present, ``"horizontal_tail"`` then ``"vertical_tail"`` (field names)."""
        return tuple(
            name for name in ("horizontal_tail", "vertical_tail") if getattr(self, name) is not None
        )

    def modal_damping(self, omega_rad_s: np.ndarray) -> np.ndarray:
        """Return the modal damping terms ``2 zeta_r omega_r`` (1/s) of modes at ``omega_rad_s``.

        A rigid-body mode (``omega = 0``) has none under modal damping, and ``alpha`` under
        Rayleigh damping.
        """
        omega = np.asarray(omega_rad_s, dtype=float)
        if self.rayleigh is None:
            return np.asarray(2.0 * self.damping_ratio * omega)
        alpha, beta = self.rayleigh
        return np.asarray(alpha + beta * omega**2)

    def damping_ratios(self, omega_rad_s: ArrayInput) -> FloatArray:
        """Damping ratios ``zeta_r`` (fraction of critical) of modes at ``omega_rad_s``.

        ``zeta_r = c_r / (2 omega_r)`` with ``c_r`` from :meth:`modal_damping`: the modal ratio
        for every elastic mode, ``(alpha / omega_r + beta omega_r) / 2`` under Rayleigh damping.
        A rigid-body mode (``omega_r = 0``) has no ratio: 0.

        Parameters
        ----------
        omega_rad_s : array_like, shape (n_modes,)
            Undamped natural frequencies (rad/s), ``>= 0``.

        Returns
        -------
        ndarray, shape (n_modes,)
            Damping ratios (-).
        """
        omega = np.asarray(omega_rad_s, dtype=float)
        elastic = omega > 0.0
        zeta = np.zeros_like(omega)
        zeta[elastic] = self.modal_damping(omega[elastic]) / (2.0 * omega[elastic])
        return zeta

    def damped_frequencies(self, omega_rad_s: ArrayInput) -> FloatArray:
        """Damped natural frequencies ``omega_r sqrt(1 - zeta_r^2)`` (rad/s) of modes at ``omega_rad_s``.

        An overdamped mode (``zeta_r >= 1``) does not oscillate: 0.

        Parameters
        ----------
        omega_rad_s : array_like, shape (n_modes,)
            Undamped natural frequencies (rad/s), ``>= 0``.

        Returns
        -------
        ndarray, shape (n_modes,)
            Damped frequencies (rad/s), with the ratios of :meth:`damping_ratios`.
        """
        omega = np.asarray(omega_rad_s, dtype=float)
        zeta = self.damping_ratios(omega)
        return np.asarray(omega * np.sqrt(np.clip(1.0 - zeta**2, 0.0, None)))
