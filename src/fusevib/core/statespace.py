"""Linear state-space models, continuous or discrete, in innovation form.

Continuous time (``dt is None``)::

    x'(t) = A x(t) + B u(t) [+ K e(t)]
    y(t)  = C x(t) + D u(t) [+ e(t)]

Discrete time (``dt`` in s)::

    x[k+1] = A x[k] + B u[k] + K e[k]
    y[k]   = C x[k] + D u[k] + e[k]

``K`` is the innovation (Kalman) gain that subspace identification returns; it is ``None``
for a deterministic (output-error) model.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import scipy.signal

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import (
    ComplexArray,
    FloatArray,
    as_labels,
    as_matrix,
    as_scalar,
    default_labels,
)


@dataclass(frozen=True, eq=False)
class StateSpaceModel:
    """A linear time-invariant state-space model.

    Parameters
    ----------
    A : array_like, shape (n_states, n_states)
        State matrix (1/s in continuous time; dimensionless in discrete time).
    B : array_like, shape (n_states, n_inputs)
        Input matrix.
    C : array_like, shape (n_outputs, n_states)
        Output matrix.
    D : array_like, shape (n_outputs, n_inputs)
        Feed-through matrix.
    K : array_like, shape (n_states, n_outputs), optional
        Innovation gain; ``None`` for a deterministic model.
    dt : float, optional
        Sample time (s) of a discrete-time model; ``None`` for continuous time.
    input_names, output_names, state_names : sequence of str, optional
        Channel names. Defaults ``u1..``, ``y1..``, ``x1..``.
    input_units, output_units : sequence of str, optional
        SI unit of each input and output channel (e.g. ``"N"``, ``"m"``, ``"rad"``, ``"V"``).
        Empty strings when unknown.
    """

    A: FloatArray
    B: FloatArray
    C: FloatArray
    D: FloatArray
    K: FloatArray | None = None
    dt: float | None = None
    input_names: tuple[str, ...] = ()
    output_names: tuple[str, ...] = ()
    state_names: tuple[str, ...] = ()
    input_units: tuple[str, ...] = ()
    output_units: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        """Check the shapes and ``dt``; store the matrices as arrays, default names and units."""
        A = as_matrix(self.A, "A")
        n = A.shape[0]
        if A.shape[1] != n:
            raise ValidationError(f"A: expected a square matrix, got shape {A.shape}")
        B = as_matrix(self.B, "B", shape=(n, None)) if np.size(self.B) else np.zeros((n, 0))
        C = as_matrix(self.C, "C", shape=(None, n)) if np.size(self.C) else np.zeros((0, n))
        m, p = B.shape[1], C.shape[0]
        D = as_matrix(self.D, "D", shape=(p, m)) if np.size(self.D) else np.zeros((p, m))
        K = None if self.K is None else as_matrix(self.K, "K", shape=(n, p))
        dt = None if self.dt is None else as_scalar(self.dt, "dt", positive=True, unit="s")
        inputs = (
            as_labels(self.input_names, "input_names", length=m)
            if self.input_names
            else (default_labels("u", m))
        )
        outputs = (
            as_labels(self.output_names, "output_names", length=p)
            if self.output_names
            else default_labels("y", p)
        )
        states = (
            as_labels(self.state_names, "state_names", length=n)
            if self.state_names
            else (default_labels("x", n))
        )
        in_units = _units(self.input_units, m, "input_units")
        out_units = _units(self.output_units, p, "output_units")
        for name, value in (
            ("A", A),
            ("B", B),
            ("C", C),
            ("D", D),
            ("K", K),
            ("dt", dt),
            ("input_names", inputs),
            ("output_names", outputs),
            ("state_names", states),
            ("input_units", in_units),
            ("output_units", out_units),
        ):
            object.__setattr__(self, name, value)

    # ------------------------------------------------------------------ sizes
    @property
    def n_states(self) -> int:
        """Model order."""
        return int(self.A.shape[0])

    @property
    def n_inputs(self) -> int:
        """Number of inputs."""
        return int(self.B.shape[1])

    @property
    def n_outputs(self) -> int:
        """Number of outputs."""
        return int(self.C.shape[0])

    @property
    def is_discrete(self) -> bool:
        """True for a discrete-time model."""
        return self.dt is not None

    def poles(self) -> ComplexArray:
        """Eigenvalues of ``A`` (1/s in continuous time, on the z-plane in discrete time)."""
        return np.asarray(np.linalg.eigvals(self.A))

    def replace(self, **changes: Any) -> StateSpaceModel:
        """Return a copy with some fields changed (validated again)."""
        fields = {
            name: getattr(self, name)
            for name in (
                "A",
                "B",
                "C",
                "D",
                "K",
                "dt",
                "input_names",
                "output_names",
                "state_names",
                "input_units",
                "output_units",
            )
        }
        fields.update(changes)
        return StateSpaceModel(**fields)

    # ------------------------------------------------------------ conversions
    def to_control(self) -> Any:
        """Convert to a python-control ``StateSpace`` (the innovation gain ``K`` is not carried).

        The sample time becomes python-control's ``dt`` (0 for continuous time). Needs the
        optional python-control (``pip install "fusevib[control]"``).
        """
        control = _python_control("to_control")

        return control.ss(
            self.A,
            self.B,
            self.C,
            self.D,
            0 if self.dt is None else self.dt,
            inputs=list(self.input_names),
            outputs=list(self.output_names),
            states=list(self.state_names),
        )

    @classmethod
    def from_control(cls, system: Any) -> StateSpaceModel:
        """Build from a python-control ``StateSpace`` (``K`` is ``None``).

        python-control's ``dt=True`` (discrete with unspecified sample time) is rejected:
        fusevib needs the sample time in seconds. Needs the optional python-control.
        """
        control = _python_control("from_control")

        if not isinstance(system, control.StateSpace):
            raise ValidationError(
                f"system: expected a control.StateSpace, got {type(system).__name__}"
            )
        dt = system.dt
        if dt is True:
            raise ValidationError("system.dt: expected a sample time in s, got True (unspecified)")
        return cls(
            A=system.A,
            B=system.B,
            C=system.C,
            D=system.D,
            dt=None if dt in (0, None) else float(dt),
            input_names=tuple(system.input_labels),
            output_names=tuple(system.output_labels),
            state_names=tuple(system.state_labels),
        )

    def to_scipy(self) -> scipy.signal.StateSpace:
        """Convert to ``scipy.signal.StateSpace`` (continuous or discrete; names and ``K`` dropped)."""
        import scipy.signal

        if self.dt is None:
            return scipy.signal.StateSpace(self.A, self.B, self.C, self.D)
        return scipy.signal.StateSpace(self.A, self.B, self.C, self.D, dt=self.dt)

    @classmethod
    def from_scipy(cls, system: Any) -> StateSpaceModel:
        """Build from any ``scipy.signal`` LTI object (``StateSpace``, ``TransferFunction``, ...)."""
        import scipy.signal

        if not isinstance(system, scipy.signal.lti | scipy.signal.dlti):
            raise ValidationError(
                f"system: expected a scipy.signal lti or dlti object, got {type(system).__name__}"
            )
        ss = system.to_ss()
        dt = getattr(ss, "dt", None)
        return cls(
            A=np.asarray(ss.A, dtype=float),
            B=np.asarray(ss.B, dtype=float),
            C=np.asarray(ss.C, dtype=float),
            D=np.asarray(ss.D, dtype=float),
            dt=None if dt is None else float(dt),
        )


def _units(value: Any, count: int, name: str) -> tuple[str, ...]:
    units = tuple(value) if value else ("",) * count
    if len(units) != count:
        raise ValidationError(f"{name}: expected {count} units, got {len(units)}")
    if not all(isinstance(u, str) for u in units):
        raise ValidationError(f"{name}: expected strings")
    return units


def _python_control(method: str) -> Any:
    """Import python-control, or raise an ImportError that says how to install it."""
    try:
        import control
    except ImportError:
        raise ImportError(
            f"StateSpaceModel.{method} needs python-control, an optional dependency: "
            'pip install "fusevib[control]"'
        ) from None
    return control
