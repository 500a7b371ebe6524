"""The thesis's wing-fuselage-wing lumped model (Ch. 2, Fig. 6, Table 1).

Three point masses move vertically: wing 1 (``x1``, 2 kg), the fuselage (``x2``, 10 kg)
and wing 2 (``x3``, 2 kg). Each wing hangs from a spring to ground, ``k1 = k4 = 17167.5 N/m``
(standing for the aerodynamic support), and is tied to the fuselage by a beam,
``k2 = k3 = 10002 N/m``. Damping is modal, 5 % on every mode.

Load cases (thesis Ch. 2):

* ``step``: -5 N on wing 1 and -10 N on wing 2 from ``t = 0``;
* ``sine``: -5 sin(10 t) N on both wings. The thesis's text calls this "10 Hz" but every
  equation uses ``sin(10 t)`` with ``t`` in s, i.e. 10 rad/s (1.59 Hz). fusevib follows the
  equations by default; ``SineReading.TEXT`` gives the 10 Hz reading of the text.

What fusevib does differently from the thesis is listed in ``docs/thesis-errata.md``.
"""

from __future__ import annotations

import enum

import numpy as np

from fusevib.core.statespace import StateSpaceModel
from fusevib.core.validation import as_scalar
from fusevib.loads.deterministic import DeterministicLoad, PointLoads, SineLoad, StepLoad
from fusevib.presets.registry import Preset
from fusevib.structure.damping import ModalDamping
from fusevib.structure.lumped import GROUND, Spring, lumped_model

#: Table 1 of the thesis.
WING_MASS_KG = 2.0
FUSELAGE_MASS_KG = 10.0
BEAM_STIFFNESS_N_PER_M = 10002.0
SPRING_STIFFNESS_N_PER_M = 17167.5

#: The nominal forcing number of the sine case: ``sin(10 t)``.
SINE_NUMBER = 10.0
SINE_AMPLITUDE_N = -5.0


class SineReading(enum.Enum):
    """How to read the thesis's "10 Hz" sine."""

    #: ``sin(10 t)`` as in its Eqs. 2.18, 2.22-2.23 and Sec. "Theoretical State Space Model": 10 rad/s.
    EQUATIONS = "equations"
    #: "10 Hz" as its text says: ``sin(2 pi 10 t)``, 62.8 rad/s.
    TEXT = "text"


def thesis_3dof(
    *, damping_ratio: float = 0.05, sine_reading: SineReading = SineReading.EQUATIONS
) -> Preset:
    """Build the ``thesis-3dof`` preset.

    Parameters
    ----------
    damping_ratio : float, default 0.05
        Modal damping ratio applied to every mode.
    sine_reading : SineReading, default EQUATIONS
        10 rad/s (the thesis's equations) or 10 Hz (its text) for the ``sine`` load.
    """
    zeta = as_scalar(damping_ratio, "damping_ratio", nonnegative=True)
    model = lumped_model(
        masses={"x1": WING_MASS_KG, "x2": FUSELAGE_MASS_KG, "x3": WING_MASS_KG},
        springs=[
            Spring("x1", GROUND, SPRING_STIFFNESS_N_PER_M),
            Spring("x1", "x2", BEAM_STIFFNESS_N_PER_M),
            Spring("x2", "x3", BEAM_STIFFNESS_N_PER_M),
            Spring("x3", GROUND, SPRING_STIFFNESS_N_PER_M),
        ],
        damping=ModalDamping(zeta),
        description=(
            "Thesis Ch. 2 wing-fuselage-wing lumped model: x1 wing 1, x2 fuselage, x3 wing 2 "
            f"(vertical, m); Table 1 values; modal damping {zeta:g} on every mode"
        ),
    )
    inputs = ("x1", "x3")
    omega = SINE_NUMBER if sine_reading is SineReading.EQUATIONS else 2.0 * np.pi * SINE_NUMBER
    loads: dict[str, DeterministicLoad] = {
        "step": StepLoad(PointLoads(dofs=inputs, amplitudes=np.array([-5.0, -10.0]))),
        "sine": SineLoad(
            PointLoads(dofs=inputs, amplitudes=np.array([SINE_AMPLITUDE_N, SINE_AMPLITUDE_N])),
            angular_frequency=omega,
        ),
    }
    return Preset(
        name="thesis-3dof",
        description="Thesis Ch. 2 3-DOF wing-fuselage-wing lumped model (Table 1, 5 % modal damping)",
        model=model,
        input_dofs=inputs,
        loads=loads,
    )


def thesis_eq_2_26_state_space() -> StateSpaceModel:
    """Return the thesis's Eq. 2.26 state space, as printed, with the two wing forces as inputs.

    For comparison only. Its damping rows come from Table 4's dashpot values, which are
    inconsistent (``b2`` is 14.1436 N s/m in the wing rows and 31.626 N s/m in the fuselage
    row), so the implied damping matrix ``C = -M A[3:, 3:]`` is not symmetric: no set of
    dashpots produces it. States ``x1, x2, x3`` (m) then their velocities (m/s); output ``x2``.
    """
    A = np.array(
        [
            [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            [-13584.7, 5001.0, 0.0, -16.3366, 7.0718, 0.0],
            [1000.2, -2000.4, 1000.2, 3.1626, -6.3258, 3.1626],
            [0.0, 5001.0, -13584.7, 0.0, 7.0718, -16.3366],
        ]
    )
    B = np.zeros((6, 2))
    B[3, 0] = B[5, 1] = 0.5
    C = np.array([[0.0, 1.0, 0.0, 0.0, 0.0, 0.0]])
    return StateSpaceModel(
        A=A,
        B=B,
        C=C,
        D=np.zeros((1, 2)),
        input_names=("F_x1", "F_x3"),
        output_names=("x2",),
        state_names=("q_x1", "q_x2", "q_x3", "v_x1", "v_x2", "v_x3"),
        input_units=("N", "N"),
        output_units=("m",),
    )
