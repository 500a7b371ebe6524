import numpy as np
import pytest

from fusevib.core.exceptions import ValidationError
from fusevib.structure import GROUND, Dashpot, ModalDamping, Spring, lumped_model
from tests.conftest import BEAM_N_PER_M, SPRING_N_PER_M


def test_thesis_matrices_eq_2_2():
    # The thesis prints K = [[27169.5, -10002, 0], [-10002, 20004, -10002], [0, -10002, 27169.5]].
    k, s = BEAM_N_PER_M, SPRING_N_PER_M
    model = lumped_model(
        masses={"x1": 2.0, "x2": 10.0, "x3": 2.0},
        springs=[
            Spring("x1", GROUND, s),
            Spring("x1", "x2", k),
            Spring("x3", "x2", k),
            Spring(GROUND, "x3", s),
        ],
    )
    np.testing.assert_array_equal(model.M, np.diag([2.0, 10.0, 2.0]))
    np.testing.assert_array_equal(
        model.K, [[27169.5, -10002.0, 0.0], [-10002.0, 20004.0, -10002.0], [0.0, -10002.0, 27169.5]]
    )


def test_dashpots_assemble_like_springs():
    model = lumped_model(
        masses={"a": 1.0, "b": 1.0},
        springs=[Spring("a", GROUND, 1.0)],
        dashpots=[Dashpot("a", "b", 3.0), Dashpot("b", GROUND, 2.0)],
    )
    np.testing.assert_array_equal(model.C, [[3.0, -3.0], [-3.0, 5.0]])


def test_errors():
    with pytest.raises(ValidationError, match="spring end: unknown name 'x9'"):
        lumped_model(masses={"x1": 1.0}, springs=[Spring("x1", "x9", 1.0)])
    with pytest.raises(ValidationError, match="both ends are 'x1'"):
        lumped_model(masses={"x1": 1.0}, springs=[Spring("x1", "x1", 1.0)])
    with pytest.raises(ValidationError, match=r"masses\['x1'\]: expected a positive number"):
        lumped_model(masses={"x1": -1.0}, springs=[])
    with pytest.raises(ValidationError, match="stiffness: expected a non-negative number"):
        Spring("x1", GROUND, -5.0)
    with pytest.raises(ValidationError, match="either dashpots or a damping model"):
        lumped_model(
            masses={"x1": 1.0},
            springs=[Spring("x1", GROUND, 1.0)],
            dashpots=[Dashpot("x1", GROUND, 1.0)],
            damping=ModalDamping(0.05),
        )
    with pytest.raises(ValidationError, match="reserved"):
        lumped_model(masses={GROUND: 1.0}, springs=[])
