"""Deterministic point loads: a step and a sine, each a set of forces at named DOFs.

Both share the same spatial part, :class:`PointLoads`: force amplitudes (N) at named DOFs.
The time part is

* :class:`StepLoad`: ``f(t) = F`` for ``t >= 0`` (the system is at rest before);
* :class:`SineLoad`: ``f(t) = F sin(Omega t)`` for ``t >= 0``, ``Omega`` in rad/s.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import (
    ArrayInput,
    FloatArray,
    as_labels,
    as_scalar,
    as_vector,
    index_of,
    readonly,
)


@dataclass(frozen=True, eq=False)
class PointLoads:
    """Force amplitudes (N) at named DOFs.

    Parameters
    ----------
    dofs : sequence of str
        The loaded DOFs; these are the inputs of the load, in this order.
    amplitudes : sequence of float
        Force at each DOF (N). Signs follow the DOF's positive direction.
    """

    dofs: tuple[str, ...]
    amplitudes: FloatArray

    def __post_init__(self) -> None:
        """Check that there is at least one DOF and one amplitude (N) per DOF; store them."""
        dofs = as_labels(self.dofs, "dofs")
        if not dofs:
            raise ValidationError("dofs: expected at least one loaded DOF, got none")
        amplitudes = as_vector(self.amplitudes, "amplitudes", length=len(dofs))
        object.__setattr__(self, "dofs", dofs)
        object.__setattr__(self, "amplitudes", amplitudes)

    @classmethod
    def from_mapping(cls, forces: Mapping[str, float]) -> PointLoads:
        """Build from ``{dof: force_N}``."""
        return cls(dofs=tuple(forces), amplitudes=np.array(list(forces.values()), dtype=float))

    @property
    def n_inputs(self) -> int:
        """Number of loaded DOFs."""
        return len(self.dofs)

    def force_vector(self, dof_labels: Sequence[str]) -> FloatArray:
        """Amplitudes scattered onto a model's DOFs, shape (n_dof,) (N)."""
        vector = np.zeros(len(dof_labels))
        for dof, amplitude in zip(self.dofs, self.amplitudes, strict=True):
            vector[index_of(dof_labels, dof, "load dof")] += amplitude
        return readonly(vector)


@dataclass(frozen=True, eq=False)
class StepLoad:
    """Forces switched on at ``t = 0`` and held: ``f(t) = F H(t)``."""

    forces: PointLoads

    def waveform(self, time: ArrayInput) -> FloatArray:
        """Time factor of the load, shape (n_samples,): 1 for ``t >= 0``, 0 before."""
        t = np.asarray(time, dtype=float)
        return np.where(t >= 0.0, 1.0, 0.0)

    def sample(self, time: ArrayInput) -> FloatArray:
        """Input forces at ``time`` (s), shape (n_samples, n_inputs) (N)."""
        return np.outer(self.waveform(time), self.forces.amplitudes)


@dataclass(frozen=True, eq=False)
class SineLoad:
    """Forces ``f(t) = F sin(Omega t)`` for ``t >= 0``.

    Parameters
    ----------
    forces : PointLoads
        Amplitudes ``F`` (N).
    angular_frequency : float
        ``Omega`` (rad/s). Use :meth:`from_hz` for a frequency in Hz.
    """

    forces: PointLoads
    angular_frequency: float

    def __post_init__(self) -> None:
        """Check that ``angular_frequency`` (rad/s) is positive; store it as a float."""
        object.__setattr__(
            self,
            "angular_frequency",
            as_scalar(self.angular_frequency, "angular_frequency", positive=True, unit="rad/s"),
        )

    @classmethod
    def from_hz(cls, forces: PointLoads, frequency_hz: float) -> SineLoad:
        """Build a sine of ``frequency_hz`` (Hz), i.e. ``Omega = 2 pi frequency_hz``."""
        f = as_scalar(frequency_hz, "frequency_hz", positive=True, unit="Hz")
        return cls(forces=forces, angular_frequency=2.0 * np.pi * f)

    @property
    def frequency_hz(self) -> float:
        """Forcing frequency (Hz)."""
        return self.angular_frequency / (2.0 * np.pi)

    def waveform(self, time: ArrayInput) -> FloatArray:
        """Time factor ``sin(Omega t)`` for ``t >= 0`` (0 before), shape (n_samples,)."""
        t = np.asarray(time, dtype=float)
        return np.where(t >= 0.0, np.sin(self.angular_frequency * t), 0.0)

    def sample(self, time: ArrayInput) -> FloatArray:
        """Input forces at ``time`` (s), shape (n_samples, n_inputs) (N)."""
        return np.outer(self.waveform(time), self.forces.amplitudes)


DeterministicLoad = StepLoad | SineLoad
