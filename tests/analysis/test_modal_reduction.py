import dataclasses

import numpy as np
import pytest
import scipy.sparse.linalg

from fusevib.analysis.modal import modal_analysis
from fusevib.analysis.modal_reduction import modal_state_space
from fusevib.analysis.transient import Hold, discretize
from fusevib.core.fuselage import FUSELAGE_FE_LABELS
from fusevib.identification.simulation import discrete_response
from fusevib.io.aircraft_file import default_aircraft
from fusevib.structure.aircraft import SupportKind
from fusevib.structure.fe.aircraft_model import build_aircraft


@pytest.fixture(scope="module")
def elastic() -> object:
    return build_aircraft(default_aircraft())


def test_static_gain_tends_to_the_direct_solution(elastic: object) -> None:
    # Fixed fuselage (K invertible): the DC gain of the modal model with many modes approaches
    # K^-1 F (direct sparse solve); truncation error falls as modes are added.
    config = default_aircraft()
    fixed = build_aircraft(
        dataclasses.replace(
            config, supports=dataclasses.replace(config.supports, kind=SupportKind.FIXED)
        )
    )
    model = fixed.structural
    force = np.zeros(model.n_dof)
    tip = model.dof_labels.index("R30.uz")
    force[tip] = 1.0
    direct = scipy.sparse.linalg.spsolve(model.K.tocsc(), force)[tip]
    errors = []
    for n_modes in (10, 40, 160):
        system = modal_state_space(
            model, modal_analysis(model, n_modes=n_modes), ["R30.uz"], ["R30.uz"], damping_ratio=0.0
        )
        dc = float((-system.C @ np.linalg.solve(system.A, system.B)).item())
        errors.append(abs(dc - direct) / abs(direct))
    assert errors[2] < errors[1] < errors[0]
    assert errors[2] < 1e-5  # measured: 1.4e-3, 1.2e-4, 2.1e-6


def test_fuselage_moves_in_six_dof_under_asymmetric_wing_loads(elastic: object) -> None:
    model = elastic.structural  # type: ignore[attr-defined]
    system = modal_state_space(
        model, modal_analysis(model, n_modes=30), ["R15.uz", "L30.uz"], list(FUSELAGE_FE_LABELS)
    )
    discrete = discretize(system.replace(dt=None), 2e-3, Hold.ZOH)
    forces = np.tile([-10.0, -20.0], (2500, 1))  # unequal steps on the two wings (thesis Ch. 3)
    y, _ = discrete_response(discrete, forces)
    assert y.shape == (2500, 6)
    final = np.abs(y[-500:]).mean(axis=0)
    assert final[2] > 0.0  # heave
    assert final[3] > 0.0  # roll: the load is asymmetric
    assert system.output_units == ("m", "m", "m", "rad", "rad", "rad")
