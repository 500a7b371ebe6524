import numpy as np
import pytest
import scipy.sparse as sp

from fusevib.core.exceptions import ValidationError
from fusevib.core.structural import StructuralModel


def test_defaults_and_readonly():
    model = StructuralModel(M=np.eye(2), K=[[2.0, -1.0], [-1.0, 2.0]])
    assert model.dof_labels == ("q1", "q2")
    assert model.dof_units == ("m", "m")
    assert np.all(model.C == 0.0)
    with pytest.raises(ValueError, match="read-only"):
        model.K[0, 0] = 0.0


def test_sparse_storage():
    model = StructuralModel(M=sp.eye(3), K=sp.diags([1.0, 2.0, 3.0]))
    assert model.is_sparse
    assert sp.issparse(model.C)


def test_rejects_asymmetric_damping_like_the_thesis():
    # Thesis Eq. 2.26 implies a damping matrix with b2 = 14.1436 in the wing row and
    # 31.626 N s/m in the fuselage row (Table 4); not symmetric.
    C = np.array([[32.6732, -14.1436, 0.0], [-31.626, 63.252, -31.626], [0.0, -14.1436, 32.6732]])
    with pytest.raises(ValidationError, match="C: expected a symmetric matrix"):
        StructuralModel(M=np.diag([2.0, 10.0, 2.0]), K=np.eye(3), C=C)


def test_errors_name_the_problem():
    with pytest.raises(ValidationError, match=r"M\[1,1\] = 0.0 for DOF 'b'"):
        StructuralModel(M=np.diag([1.0, 0.0]), K=np.eye(2), dof_labels=("a", "b"))
    with pytest.raises(ValidationError, match=r"K: expected shape \(2, 2\)"):
        StructuralModel(M=np.eye(2), K=np.eye(3))
    with pytest.raises(ValidationError, match="dof_units: expected 'm' or 'rad'"):
        StructuralModel(M=np.eye(1), K=np.eye(1), dof_units=("ft",))
    with pytest.raises(ValidationError, match="unknown name 'x9'"):
        StructuralModel(M=np.eye(1), K=np.eye(1), dof_labels=("x1",)).dof_index("x9")
