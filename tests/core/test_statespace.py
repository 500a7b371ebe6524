import control
import numpy as np
import pytest
import scipy.signal

from fusevib.core.exceptions import DimensionError, ValidationError
from fusevib.core.statespace import StateSpaceModel


@pytest.fixture
def model(rng):
    return StateSpaceModel(
        A=-np.eye(3) + 0.1 * rng.standard_normal((3, 3)),
        B=rng.standard_normal((3, 2)),
        C=rng.standard_normal((1, 3)),
        D=np.zeros((1, 2)),
        input_names=("F1", "F2"),
        output_names=("z",),
        input_units=("N", "N"),
        output_units=("m",),
    )


def test_shapes_checked_with_names():
    with pytest.raises(DimensionError, match=r"B: expected shape \(2, any\), got \(3, 1\)"):
        StateSpaceModel(A=np.eye(2), B=np.ones((3, 1)), C=np.ones((1, 2)), D=0.0)
    with pytest.raises(DimensionError, match=r"K: expected shape \(2, 1\)"):
        StateSpaceModel(A=np.eye(2), B=np.ones((2, 1)), C=np.ones((1, 2)), D=0.0, K=np.ones((2, 2)))
    with pytest.raises(ValidationError, match="dt: expected a positive number"):
        StateSpaceModel(A=np.eye(1), B=1.0, C=1.0, D=0.0, dt=0.0)


def test_control_round_trip(model):
    sys = model.to_control()
    assert isinstance(sys, control.StateSpace)
    assert sys.input_labels == ["F1", "F2"]
    back = StateSpaceModel.from_control(sys)
    np.testing.assert_array_equal(back.A, model.A)
    np.testing.assert_array_equal(back.B, model.B)
    assert back.dt is None
    assert back.output_names == ("z",)
    discrete = StateSpaceModel.from_control(control.ss(0.5, 1.0, 1.0, 0.0, 0.01))
    assert discrete.dt == 0.01


def test_control_rejects_unspecified_dt():
    with pytest.raises(ValidationError, match="unspecified"):
        StateSpaceModel.from_control(control.ss(0.5, 1.0, 1.0, 0.0, True))


def test_scipy_round_trip(model):
    sys = model.to_scipy()
    back = StateSpaceModel.from_scipy(sys)
    np.testing.assert_array_equal(back.C, model.C)
    tf = scipy.signal.TransferFunction([1.0], [1.0, 2.0, 5.0], dt=0.1)
    from_tf = StateSpaceModel.from_scipy(tf)
    assert from_tf.dt == 0.1
    np.testing.assert_allclose(
        np.sort_complex(from_tf.poles()), np.sort_complex(np.roots([1, 2, 5]))
    )
    with pytest.raises(ValidationError, match=r"expected a scipy\.signal lti"):
        StateSpaceModel.from_scipy("nope")
