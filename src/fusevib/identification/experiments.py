"""Identification data: one or several input-output experiments, checked and scaled.

Several experiments (records that are not contiguous in time, e.g. separate load cases) are
identified together: their Hankel Gram matrices and least-squares normal equations are summed,
and each experiment gets its own initial state. No window ever spans two experiments.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import FloatArray, as_signal_array


@dataclass(frozen=True)
class Experiments:
    """Scaled input-output records.

    Attributes
    ----------
    u, y : tuple of ndarray, each (n_samples_e, n_inputs) and (n_samples_e, n_outputs)
        Inputs and outputs divided by ``u_scale`` and ``y_scale``.
    u_scale, y_scale : ndarray, shapes (n_inputs,) and (n_outputs,)
        Root-mean-square of each channel over all experiments (in its physical unit).
    z : tuple of ndarray, each (n_samples_e, n_inputs + n_outputs), optional
        ``[u, y]`` of each experiment, when ``u`` and ``y`` are views of its columns (as
        :func:`as_experiments` makes them): the stacked signals then exist once in memory.
    """

    u: tuple[FloatArray, ...]
    y: tuple[FloatArray, ...]
    u_scale: FloatArray
    y_scale: FloatArray
    z: tuple[FloatArray, ...] = ()

    def part(self, experiments: slice, samples: slice = slice(None)) -> Experiments:
        """Return some experiments, or some samples of them (views, no copy), with the same scales."""
        z = tuple(zi[samples] for zi in self.z[experiments])
        return Experiments(
            tuple(ui[samples] for ui in self.u[experiments]),
            tuple(yi[samples] for yi in self.y[experiments]),
            self.u_scale,
            self.y_scale,
            z,
        )

    @property
    def n_inputs(self) -> int:
        """Number of inputs."""
        return int(self.u_scale.size)

    @property
    def n_outputs(self) -> int:
        """Number of outputs."""
        return int(self.y_scale.size)

    @property
    def n_experiments(self) -> int:
        """Number of experiments."""
        return len(self.u)

    @property
    def n_samples(self) -> tuple[int, ...]:
        """Number of samples of each experiment."""
        return tuple(int(y.shape[0]) for y in self.y)

    def scaled_z(self, index: int) -> FloatArray:
        """``[u, y]`` of one experiment, shape (n_samples, n_inputs + n_outputs)."""
        if self.z:
            return self.z[index]
        return np.hstack([self.u[index], self.y[index]])


def as_records(value: Any, name: str) -> list[Any]:
    """One array or a list of arrays (one per experiment), as a list."""
    if isinstance(value, list | tuple) and value and np.ndim(value[0]) == 2:
        return list(value)
    if isinstance(value, list | tuple) and not value:
        raise ValidationError(f"{name}: expected at least one experiment, got an empty sequence")
    return [value]


def as_experiments(
    u: Any,
    y: Any,
    *,
    input_names: Sequence[str] = (),
    output_names: Sequence[str] = (),
) -> Experiments:
    """Check and scale identification data.

    Parameters
    ----------
    u : array_like (n_samples, n_inputs), or a list of them (one per experiment)
        Inputs. ``n_inputs`` may be 0 (output-only data is not supported: at least one input).
    y : array_like (n_samples, n_outputs), or a list of them
        Outputs; the same number of experiments and samples as ``u``.
    input_names, output_names : sequence of str, optional
        Channel names used in error messages.
    """
    u_list, y_list = as_records(u, "u"), as_records(y, "y")
    if len(u_list) != len(y_list):
        raise ValidationError(
            f"y: expected {len(u_list)} experiments like u, got {len(y_list)} experiments"
        )
    # Views where the data already are float64 arrays: only the scaled copy below is made.
    us = [
        as_signal_array(ui, "u" if len(u_list) == 1 else f"u[{e}]", copy=False)
        for e, ui in enumerate(u_list)
    ]
    m = us[0].shape[1]
    us = [as_signal_array(ui, f"u[{e}]", n_channels=m, copy=False) for e, ui in enumerate(us)]
    ys = [
        as_signal_array(yi, "y" if len(y_list) == 1 else f"y[{e}]", copy=False)
        for e, yi in enumerate(y_list)
    ]
    p = ys[0].shape[1]
    ys = [as_signal_array(yi, f"y[{e}]", n_channels=p, copy=False) for e, yi in enumerate(ys)]
    for e, (ui, yi) in enumerate(zip(us, ys, strict=True)):
        if ui.shape[0] != yi.shape[0]:
            label = "" if len(us) == 1 else f" in experiment {e}"
            raise ValidationError(
                f"y: expected {ui.shape[0]} samples like u{label}, got {yi.shape[0]}"
            )
    if m == 0:
        raise ValidationError("u: expected at least one input channel, got 0")
    if p == 0:
        raise ValidationError("y: expected at least one output channel, got 0")
    u_scale = _rms(us, "u", input_names)
    y_scale = _rms(ys, "y", output_names)
    z = []
    for ui, yi in zip(us, ys, strict=True):  # one scaled copy of each record, [u, y]
        zi = np.empty((ui.shape[0], m + p))
        np.divide(ui, u_scale, out=zi[:, :m])
        np.divide(yi, y_scale, out=zi[:, m:])
        zi.setflags(write=False)
        z.append(zi)
    return Experiments(
        u=tuple(zi[:, :m] for zi in z),
        y=tuple(zi[:, m:] for zi in z),
        u_scale=u_scale,
        y_scale=y_scale,
        z=tuple(z),
    )


def _rms(records: list[FloatArray], name: str, names: Sequence[str]) -> FloatArray:
    # Record by record, without a stacked or squared copy of the data.
    total = sum(np.einsum("ij,ij->j", r, r) for r in records)
    rms = np.sqrt(np.asarray(total, dtype=float) / sum(r.shape[0] for r in records))
    # A channel is "zero" when its RMS is zero or vanishingly small next to the largest.
    dead = np.flatnonzero(rms <= 1e-300)
    if dead.size:
        label = names[dead[0]] if len(names) > dead[0] else f"column {dead[0]}"
        raise ValidationError(f"{name}: channel {label} is identically zero; it cannot be used")
    scale: FloatArray = rms
    return scale
