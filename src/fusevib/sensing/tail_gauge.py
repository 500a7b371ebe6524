"""Load gauges at the tails' roots: strain-gauge bridges that read each tail's bending moment.

The wing's patches see the wing's loads; the tails carry the rest of the aircraft's
aerodynamic pitching and yawing moment, and the fin most of its side force (the fuselage's
side force, the rest, no sensor here sees). A strain-
gauge bridge at a tail's root (a foil-gauge bridge down to DC,
:class:`~fusevib.sensing.strain_gauge.StrainGaugeBridge`) is calibrated, as load gauges are,
in the root bending moment ``M`` (N m) it reads (the chain's volts are newton metres here:
its gain is the calibration, 1 by default). The tails of the flying aircraft are rigid
and massless (:mod:`fusevib.flight.aircraft`) and their lift is the quasi-steady strip lift,
uniform over the span (strip theory, no tip loss), so

- the fin, one surface of span ``b_v`` from its root: ``M = N_v b_v / 2``;
- the horizontal tail, two halves of span ``b_h / 2``, each with half the load (the model's
  tail lift is symmetric): the gauge at one half's root reads ``M = (N_h / 2)(b_h / 4)``,

with ``N`` the tail's normal force (the flying model's ``N.horizontal_tail`` and
``N.vertical_tail`` outputs). The bridge's electronics are a
:class:`~fusevib.sensing.electronics.MeasurementChain` without a high-pass; by default its noise
is 40 dB below the gauges' own signal, as the patches' (:data:`DEFAULT_GAUGE_CHAIN`). Left
out: the tails' inertia (a massless tail), their elasticity, and a gauge's thermal output.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import FloatArray
from fusevib.sensing.electronics import MeasurementChain
from fusevib.structure.aircraft import AircraftConfig

#: A bridge's electronics: DC-coupled, noise 40 dB below the gauges' signal.
DEFAULT_GAUGE_CHAIN = MeasurementChain(time_constant_s=None, snr_db=40.0)
#: The channel of each tail's gauge, by the flying model's name of the tail.
GAUGE_NAMES = {"horizontal_tail": "M_HT", "vertical_tail": "M_VT"}
#: Root moment per newton of the tail's normal force, per metre of its span (uniform lift).
ARM_PER_SPAN = {"horizontal_tail": 0.125, "vertical_tail": 0.5}


@dataclass(frozen=True)
class TailGauges:
    """A root bending-moment gauge on each tail of the aircraft (see the module docstring).

    Attributes
    ----------
    chain : MeasurementChain, default :data:`DEFAULT_GAUGE_CHAIN`
        The bridges' electronics (no high-pass: a strain-gauge bridge holds a static load).
    """

    chain: MeasurementChain = field(default_factory=lambda: DEFAULT_GAUGE_CHAIN)

    def __post_init__(self) -> None:
        """Check the chain: a strain-gauge bridge is read down to DC."""
        if not isinstance(self.chain, MeasurementChain):
            raise ValidationError(
                f"chain: expected a MeasurementChain, got {type(self.chain).__name__}"
            )
        if self.chain.time_constant_s is not None:
            raise ValidationError(
                "chain: expected no high-pass (time_constant_s None) for a strain-gauge "
                f"bridge, got time_constant_s {self.chain.time_constant_s} s"
            )

    @staticmethod
    def names(tails: tuple[str, ...]) -> tuple[str, ...]:
        """Return the gauges' channels (``M_HT``, ``M_VT``) for the tails present, in order.

        Parameters
        ----------
        tails : tuple of str
            ``"horizontal_tail"`` and/or ``"vertical_tail"``.

        Returns
        -------
        tuple of str
        """
        unknown = [tail for tail in tails if tail not in GAUGE_NAMES]
        if unknown:
            raise ValidationError(f"tails: expected {' or '.join(GAUGE_NAMES)}, got {unknown[0]!r}")
        return tuple(GAUGE_NAMES[tail] for tail in tails)

    @staticmethod
    def moment_arms_m(aircraft: AircraftConfig, tails: tuple[str, ...]) -> FloatArray:
        """Return each gauge's root moment per newton of its tail's normal force (m).

        Parameters
        ----------
        aircraft : AircraftConfig
            The aircraft whose tails carry the gauges.
        tails : tuple of str
            The tails present, ``"horizontal_tail"`` and/or ``"vertical_tail"``, in the flying
            model's order.

        Returns
        -------
        ndarray, shape (n_tails,)
            ``b_h / 8`` for the horizontal tail, ``b_v / 2`` for the fin (m).
        """
        arms = []
        for tail in tails:
            surface = getattr(aircraft, tail, None)
            if tail not in GAUGE_NAMES:
                raise ValidationError(f"tails: expected {' or '.join(GAUGE_NAMES)}, got {tail!r}")
            if surface is None:
                raise ValidationError(f"tails: the aircraft has no {tail}")
            arms.append(ARM_PER_SPAN[tail] * surface.span_m)
        return np.asarray(arms, dtype=float)
