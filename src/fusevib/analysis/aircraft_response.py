"""Responses of the FE aircraft to point forces on its wings: the thesis's Ch. 3 cases.

The thesis applies its forces on wing faces at five points per wing. Here each load point is a
vertical force (N, positive up) at ``chordwise_offset_m`` ahead of the elastic axis (a quarter
of the chord by default, the aerodynamic centre), with the torque of its offset, at five nodes
evenly along each wing (``k n / 5`` for ``k = 1 .. 5``: the tip is the last). Inputs are named
``F_R<k>`` (right wing, root to tip) then ``F_L<k>``.

The cases (:class:`AircraftLoadCase`), 5 s at the aircraft's damping (5 % modal by default):

- ``step``: -10 N at each of the five points of the right wing, -20 N at those of the left;
- ``sine``: 10 N at 10 Hz at the five points of both wings (``sin(2 pi 10 t)``);
- ``validation-step``: -6 N / -12 N; ``validation-sine``: -6 N at 10 Hz on both wings.

The model is the modal state space of the lowest ``n_modes`` modes
(:func:`fusevib.analysis.modal_reduction.modal_state_space`); outputs are the fuselage's six
DOF (m, rad) then the vertical deflection of every load point (m). Its FRF to 1 N on each
wing, spread evenly over the wing's five points (the thesis's FRF), is
:func:`wing_resultant_frf` of the point FRFs.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg

from fusevib.analysis.frequency import FrequencyResponse
from fusevib.analysis.modal import ModalResult, modal_analysis
from fusevib.analysis.modal_reduction import modal_state_space
from fusevib.analysis.transient import Hold
from fusevib.core.exceptions import ValidationError
from fusevib.core.fuselage import FUSELAGE_FE_LABELS, FuselageDOF
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import FloatArray, as_vector, readonly
from fusevib.structure.fe.aircraft_model import (
    AircraftModel,
    vertical_force_loads,
)

#: Load points per wing in the thesis's Ch. 3.
POINTS_PER_WING = 5
#: Inputs of :func:`wing_resultant_frf`: 1 N on each wing, spread over its load points.
WING_INPUTS = ("F_right_wing", "F_left_wing")


class AircraftLoadCase(enum.Enum):
    """The thesis's Ch. 3 load cases on the FE aircraft."""

    STEP = "step"
    SINE = "sine"
    VALIDATION_STEP = "validation-step"
    VALIDATION_SINE = "validation-sine"


@dataclass(frozen=True)
class CaseDefinition:
    """Force per load point on each wing (N) and its time shape."""

    right_n: float
    left_n: float
    sine_hz: float | None  # None: a step from t = 0
    label: str

    @property
    def hold(self) -> Hold:
        """Exact inter-sample rule: zero-order hold for a step, first-order for a sine."""
        return Hold.ZOH if self.sine_hz is None else Hold.FOH


CASES = {
    AircraftLoadCase.STEP: CaseDefinition(-10.0, -20.0, None, "step -10 N / -20 N"),
    AircraftLoadCase.SINE: CaseDefinition(10.0, 10.0, 10.0, "sine 10 N, 10 Hz"),
    AircraftLoadCase.VALIDATION_STEP: CaseDefinition(
        -6.0, -12.0, None, "validation step -6 N / -12 N"
    ),
    AircraftLoadCase.VALIDATION_SINE: CaseDefinition(
        -6.0, -6.0, 10.0, "validation sine -6 N, 10 Hz"
    ),
}


def load_nodes(model: AircraftModel) -> tuple[int, ...]:
    """Wing node numbers of the five load points, evenly along the span, the tip last."""
    n = model.config.wing.n_elements
    if n < POINTS_PER_WING:
        raise ValidationError(
            f"wing.n_elements: expected at least {POINTS_PER_WING} for the thesis's load "
            f"points, got {n}"
        )
    return tuple(round(k * n / POINTS_PER_WING) for k in range(1, POINTS_PER_WING + 1))


def case_forces(case: AircraftLoadCase, time_s: FloatArray) -> FloatArray:
    """Return the forces of ``case`` at times ``time_s``: shape (n_samples, 10), N, right wing first."""
    t = as_vector(time_s, "time_s")
    definition = CASES[case]
    shape = (
        np.ones_like(t)
        if definition.sine_hz is None
        else np.sin(2 * np.pi * definition.sine_hz * t)
    )
    forces = np.empty((t.size, 2 * POINTS_PER_WING))
    forces[:, :POINTS_PER_WING] = definition.right_n * shape[:, None]
    forces[:, POINTS_PER_WING:] = definition.left_n * shape[:, None]
    return forces


def _excited(modes: ModalResult, loads: FloatArray) -> ModalResult:
    """Keep the modes the loads can excite: a mode with no modal force never moves from rest."""
    modal_force = np.linalg.norm(modes.mode_shapes.T @ loads, axis=1)
    keep = modal_force > 1e-9 * modal_force.max()
    return ModalResult(
        dof_labels=modes.dof_labels,
        natural_frequencies_rad_s=modes.natural_frequencies_rad_s[keep],
        mode_shapes=modes.mode_shapes[:, keep],
        damping_ratios=modes.damping_ratios[keep],
        damped_frequencies_rad_s=modes.damped_frequencies_rad_s[keep],
        classically_damped=modes.classically_damped,
        modal_damping=modes.modal_damping[keep],
    )


def aircraft_state_space(
    model: AircraftModel,
    *,
    n_modes: int = 40,
    chordwise_offset_m: float | None = None,
    modes: ModalResult | None = None,
) -> StateSpaceModel:
    """Continuous modal model from the ten wing point forces to the fuselage and the load points.

    Parameters
    ----------
    model : AircraftModel
        The assembled aircraft; its damping (modal ratio or Rayleigh) is applied to every mode.
    n_modes : int, default 40
        Lowest modes computed; of these, the modes the ten forces cannot excite (no modal
        force: fore-aft, side and yaw motion under vertical forces on the symmetric aircraft,
        in-plane wing bending) are left out, as they never move from rest.
    chordwise_offset_m : float, optional
        Distance of the load points ahead of the elastic axis (m); a quarter chord by default.
    modes : ModalResult, optional
        The model's modes when already computed (``modal_analysis(model.structural, ...)``);
        then ``n_modes`` is not used.

    Returns
    -------
    StateSpaceModel
        Inputs ``F_R<k>``, ``F_L<k>`` (N); outputs ``F.ux .. F.rz`` (m, rad) when the fuselage
        moves, then ``R<k>.uz``, ``L<k>.uz`` (m).
    """
    structural = model.structural
    if modes is None and not 1 <= n_modes <= structural.n_dof:
        raise ValidationError(f"n_modes: expected 1 to {structural.n_dof}, got {n_modes}")
    nodes = load_nodes(model)
    offset = 0.25 * model.config.wing.chord if chordwise_offset_m is None else chordwise_offset_m
    loads, names = vertical_force_loads(model, nodes, offset)
    computed = modal_analysis(structural, n_modes=n_modes) if modes is None else modes
    excited = _excited(computed, loads)
    fuselage = [d for d in FUSELAGE_FE_LABELS if d in structural.dof_labels]
    wing = [f"{side}{k}.uz" for side in ("R", "L") for k in nodes]
    return modal_state_space(
        structural,
        excited,
        [],
        [*fuselage, *wing],
        damping_terms=model.config.modal_damping(excited.natural_frequencies_rad_s),
        load_vectors=loads,
        input_names=names,
    )


def wing_resultant_frf(response: FrequencyResponse) -> FrequencyResponse:
    """Return the FRF to 1 N on each wing, spread evenly over that wing's load points.

    A force ``F`` on a wing puts ``F / n`` on each of its ``n`` points, so the column of a wing
    is the mean of its points' columns.

    Parameters
    ----------
    response : FrequencyResponse
        FRF of :func:`aircraft_state_space` (or any model with its inputs): inputs
        ``F_R<k>`` (right wing) and ``F_L<k>`` (left wing), N.

    Returns
    -------
    FrequencyResponse
        Same frequencies and outputs; ``H`` of shape (n_frequencies, n_outputs, 2), inputs
        ``F_right_wing`` and ``F_left_wing`` (N).
    """
    names = response.input_names
    sides = [
        [j for j, name in enumerate(names) if name.startswith(prefix)] for prefix in ("F_R", "F_L")
    ]
    if not all(sides) or sum(map(len, sides)) != len(names):
        raise ValidationError(
            "response: expected inputs F_R<k> and F_L<k> (the load points of "
            f"aircraft_state_space), got {', '.join(names)}"
        )
    spread = np.zeros((len(names), len(WING_INPUTS)))
    for column, points in enumerate(sides):
        spread[points, column] = 1.0 / len(points)
    return FrequencyResponse(
        frequencies_hz=response.frequencies_hz,
        H=readonly(response.H @ spread),
        output_names=response.output_names,
        input_names=WING_INPUTS,
        output_units=response.output_units,
        input_units=tuple(response.input_units[points[0]] for points in sides)
        if response.input_units
        else (),
    )


def static_response(model: AircraftModel, force: FloatArray) -> FloatArray:
    """Solve ``K x = f`` for the static displacements (m, rad) of the aircraft under nodal loads ``force``.

    On the elastic supports nothing resists fore-aft translation (a rigid-body mode, ``K``
    singular); vertical loads do not excite it, so that DOF is held at zero. A load that does
    push fore-aft has no static answer there.

    Parameters
    ----------
    model : AircraftModel
        The assembled aircraft.
    force : ndarray, shape (n_dof,)
        Nodal forces (N) and moments (N m).
    """
    structural = model.structural
    load = as_vector(force, "force", length=structural.n_dof)
    keep = np.array([label != FuselageDOF.X.fe_label for label in structural.dof_labels])
    if not keep.all() and load[~keep].any():
        raise ValidationError(
            "force: a fore-aft load on the unrestrained fuselage has no static answer"
        )
    K = sp.csc_array(structural.K)[keep][:, keep]
    x = np.zeros(structural.n_dof)
    x[keep] = scipy.sparse.linalg.spsolve(sp.csc_array(K), load[keep])
    return x
