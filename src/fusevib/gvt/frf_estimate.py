"""FRF estimation from measured excitation and response records: H1, H2 and Hv with coherence.

Each record (one hammer hit, or one block of a random test) is cut into segments of
``segment_samples`` samples (the whole record by default) overlapping by ``overlap``; every
segment is windowed (``excitation_window`` on the inputs, ``response_window`` on the outputs),
Fourier transformed (``scipy.fft.rfft``) and its cross-products averaged over all segments of
all records (linear averaging, ``n_averages`` segments in all). With ``X`` (inputs) and ``Y``
(outputs) the spectra of one segment, and ``E`` the average:

- ``Gxx = E[X X^H]`` (n_inputs x n_inputs), ``Gyx = E[Y X^H]``, ``Gyy = E[Y Y^H]``;
- **H1** ``= Gyx Gxx^-1``: unbiased by noise on the outputs, biased low by noise on the inputs
  (by ``Guu / (Guu + Gmm)`` for one input);
- **H2**: for one input, per output ``Gyy_ii / Gxy_i``, unbiased by input noise, biased high by
  output noise; for several inputs ``Gyy Gxy^-1``, defined only with as many outputs as
  inputs (else a :class:`~fusevib.core.exceptions.ValidationError`);
- **Hv** (total least squares, noise of equal variance on every channel): per output ``i`` the
  eigenvector ``v`` of the smallest eigenvalue of ``[[Gxx, Gxy_i], [Gyx_i, Gyy_ii]]`` gives
  ``H_i = -conj(v[:q]) / conj(v[q])``; for one input this is the closed form
  ``(Gyy - Gxx + sqrt((Gyy - Gxx)^2 + 4 |Gyx|^2)) / (2 Gxy)`` (evaluated as
  ``2 Gyx / (sqrt(...) - (Gyy - Gxx))`` where ``Gyy < Gxx``, to avoid cancellation).

Coherence: the ordinary coherence ``|Gyx_ij|^2 / (Gxx_jj Gyy_ii)`` of each pair and the
multiple coherence ``Gyx_i Gxx^-1 Gxy_i / Gyy_ii`` of each output (equal for one input). The
normalised random error of ``|H1|`` for one input is ``sqrt((1 - g^2) / (2 n_avg g^2))``
(Bendat & Piersol, *Random Data*, 4th ed., 2010, Table 9.6), the same number bounding the
phase error in radians: :meth:`EstimatedFrf.random_error`.

No spectral-density scaling is applied: it cancels in every estimator and in the coherence.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from fusevib.analysis.frequency import FrequencyResponse
from fusevib.core.exceptions import ValidationError
from fusevib.core.memory import check_memory
from fusevib.core.validation import ArrayInput, ComplexArray, FloatArray, as_labels, readonly
from fusevib.gvt.windows import Window

#: Peak bytes per sample of one record's segments: the stacked copy (8), the windowed copy (8)
#: and the complex spectra (16, half the samples, twice for the FFT's work space).
SEGMENT_BYTES_PER_VALUE = 32


class FrfEstimator(enum.Enum):
    """FRF estimators (see the module docstring)."""

    H1 = "h1"
    H2 = "h2"
    HV = "hv"


@dataclass(frozen=True, eq=False)
class EstimatedFrf:
    """An FRF estimated from records, with its coherence and how it was averaged.

    Attributes
    ----------
    frf : FrequencyResponse
        Frequencies (Hz) ``k / (segment_samples dt)``, shape (n_f,), and ``H``, shape
        (n_f, n_outputs, n_inputs), in response units per excitation unit.
    coherence : ndarray, shape (n_f, n_outputs)
        Multiple coherence of each output with all inputs (the ordinary coherence for one input).
    ordinary_coherence : ndarray, shape (n_f, n_outputs, n_inputs)
        Ordinary coherence of each (output, input) pair.
    n_averages : int
        Segments averaged (over all records).
    estimator : FrfEstimator
        Which estimator ``frf.H`` is.
    excitation_window, response_window : Window
        The windows applied to each segment.
    segment_samples : int
        Samples per segment.
    dt_s : float
        Sample interval (s).
    """

    frf: FrequencyResponse
    coherence: FloatArray
    ordinary_coherence: FloatArray
    n_averages: int
    estimator: FrfEstimator
    excitation_window: Window = field(default_factory=Window.rectangular)
    response_window: Window = field(default_factory=Window.rectangular)
    segment_samples: int = 0
    dt_s: float = 0.0

    def random_error(self) -> FloatArray:
        """Normalised random error of ``|H1|`` per output, one input (B&P Table 9.6).

        Returns
        -------
        ndarray, shape (n_f, n_outputs)
            ``sqrt((1 - g^2) / (2 n_averages g^2))``; ``inf`` where the coherence is 0.
        """
        if self.frf.H.shape[2] != 1:
            raise ValidationError(
                "random_error: the closed form used here is for one input; this FRF has "
                f"{self.frf.H.shape[2]}"
            )
        g2 = np.clip(self.coherence, 0.0, 1.0)
        with np.errstate(divide="ignore"):
            result: FloatArray = np.sqrt((1.0 - g2) / (2.0 * self.n_averages * g2))
        return result


def _records(value: ArrayInput | Sequence[ArrayInput], name: str) -> list[FloatArray]:
    if isinstance(value, np.ndarray) and value.ndim <= 2:
        items: list[ArrayInput] = [value]
    elif (isinstance(value, np.ndarray) and value.ndim == 3) or (
        isinstance(value, Sequence) and value and not np.isscalar(value[0])
    ):  # a 3-D array or a list: one record per item
        items = list(value)
    else:
        items = [value]  # type: ignore[list-item]
    records = []
    for k, item in enumerate(items):
        array = np.asarray(item, dtype=float)
        if array.ndim == 1:
            array = array[:, np.newaxis]
        if array.ndim != 2 or array.shape[0] < 2 or array.shape[1] < 1:
            raise ValidationError(
                f"{name}: record {k}: expected shape (n_samples, n_channels) with at least 2 "
                f"samples, got shape {np.shape(item)}"
            )
        if not np.all(np.isfinite(array)):
            raise ValidationError(f"{name}: record {k} has NaN or infinite values")
        records.append(array)
    if not records:
        raise ValidationError(f"{name}: expected at least one record")
    return records


def estimate_frf(
    excitation: ArrayInput | Sequence[ArrayInput],
    response: ArrayInput | Sequence[ArrayInput],
    *,
    dt_s: float,
    estimator: FrfEstimator = FrfEstimator.H1,
    excitation_window: Window | None = None,
    response_window: Window | None = None,
    segment_samples: int | None = None,
    overlap: float = 0.5,
    remove_mean: bool = False,
    excitation_names: Sequence[str] | None = None,
    response_names: Sequence[str] | None = None,
    excitation_units: Sequence[str] | None = None,
    response_units: Sequence[str] | None = None,
) -> EstimatedFrf:
    """Estimate the FRF matrix and coherence from excitation and response records.

    Parameters
    ----------
    excitation : ndarray, shape (n_samples, n_inputs) or (n_samples,), or a sequence of them
        Excitation (e.g. force, N). One array is one record; a list (or a 3-D array,
        records first) holds one record per hammer hit, averaged over records.
    response : array_like, shape (n_samples, n_outputs), or a sequence of them
        Response (e.g. acceleration, m/s^2), one array per record, as long as its excitation.
    dt_s : float
        Sample interval (s).
    estimator : FrfEstimator, default H1
        Which estimate ``frf.H`` holds.
    excitation_window, response_window : Window, optional
        Windows per segment; rectangular by default. Impact tests: ``Window.force(...)`` and
        ``Window.exponential(...)``; random tests: ``Window.hann()`` on both.
    segment_samples : int, optional
        Welch segment length; by default each record is one segment. Every record must hold
        at least one segment.
    overlap : float, default 0.5
        Overlap of consecutive segments, as a fraction of ``segment_samples`` in [0, 1).
    remove_mean : bool, default False
        Subtract each segment's mean before windowing (scipy's ``detrend='constant'``).
    excitation_names, response_names : sequence of str, optional
        Channel names (default ``u0, u1, ...`` and ``y0, y1, ...``).
    excitation_units, response_units : sequence of str, optional
        Channel units.

    Returns
    -------
    EstimatedFrf
        The FRF, both coherences and the number of averages. Where the excitation has no
        energy (``Gxx = 0``, e.g. at DC with ``remove_mean``) the FRF is NaN and the
        coherence 0.

    Raises
    ------
    ValidationError
        On mismatched records, too short records, a singular input spectrum (fewer averages
        than inputs) for H1 with several inputs, or H2 with several inputs and a different
        number of outputs.
    """
    if not isinstance(estimator, FrfEstimator):
        raise ValidationError(f"estimator: expected an FrfEstimator, got {estimator!r}")
    if not (isinstance(dt_s, int | float) and np.isfinite(dt_s) and dt_s > 0.0):
        raise ValidationError(f"dt_s: expected a sample interval > 0 s, got {dt_s!r}")
    if not 0.0 <= float(overlap) < 1.0:
        raise ValidationError(f"overlap: expected a fraction in [0, 1), got {overlap!r}")
    x_records = _records(excitation, "excitation")
    y_records = _records(response, "response")
    if len(x_records) != len(y_records):
        raise ValidationError(
            f"response: expected {len(x_records)} records, one per excitation record, "
            f"got {len(y_records)}"
        )
    n_in, n_out = x_records[0].shape[1], y_records[0].shape[1]
    for k, (x, y) in enumerate(zip(x_records, y_records, strict=True)):
        if x.shape[1] != n_in or y.shape[1] != n_out:
            raise ValidationError(
                f"record {k}: expected {n_in} excitation and {n_out} response channels, as in "
                f"record 0, got {x.shape[1]} and {y.shape[1]}"
            )
        if x.shape[0] != y.shape[0]:
            raise ValidationError(
                f"record {k}: excitation has {x.shape[0]} samples, response {y.shape[0]}"
            )
    length = _segment_length(segment_samples, min(x.shape[0] for x in x_records))
    w_x = (excitation_window or Window.rectangular()).samples(length)
    w_y = (response_window or Window.rectangular()).samples(length)
    step = max(1, length - round(float(overlap) * length))
    n_f = length // 2 + 1
    Gxx = np.zeros((n_f, n_in, n_in), dtype=complex)
    Gyx = np.zeros((n_f, n_out, n_in), dtype=complex)
    Gyy_diag = np.zeros((n_f, n_out))
    longest = max(x.shape[0] for x in x_records)
    n_segments = (longest - length) // step + 1
    check_memory(
        n_segments * length * (n_in + n_out) * SEGMENT_BYTES_PER_VALUE,
        f"segment_samples, overlap: {n_segments} segments of {length} samples of "
        f"{n_in + n_out} channels in one record",
        advice="less overlap, or records cut into several files",
    )
    need_full_gyy = estimator is FrfEstimator.H2 and n_in > 1
    Gyy = np.zeros((n_f, n_out, n_out), dtype=complex) if need_full_gyy else None
    n_avg = 0
    for x, y in zip(x_records, y_records, strict=True):
        X = _segment_spectra(x, length, step, w_x, remove_mean)
        Y = _segment_spectra(y, length, step, w_y, remove_mean)
        n_avg += X.shape[0]
        Gxx += np.einsum("sfi,sfj->fij", X, X.conj())
        Gyx += np.einsum("sfo,sfi->foi", Y, X.conj())
        Gyy_diag += np.einsum("sfo,sfo->fo", Y.real, Y.real) + np.einsum(
            "sfo,sfo->fo", Y.imag, Y.imag
        )
        if Gyy is not None:
            Gyy += np.einsum("sfo,sfp->fop", Y, Y.conj())
    Gxx /= n_avg
    Gyx /= n_avg
    Gyy_diag /= n_avg
    if Gyy is not None:
        Gyy /= n_avg
    H, multiple = _estimate(estimator, Gxx, Gyx, Gyy_diag, Gyy)
    gxx_diag = np.real(np.einsum("fii->fi", Gxx))
    with np.errstate(divide="ignore", invalid="ignore"):
        ordinary = np.abs(Gyx) ** 2 / (Gyy_diag[:, :, np.newaxis] * gxx_diag[:, np.newaxis, :])
    ordinary = np.nan_to_num(ordinary, nan=0.0)
    frequencies = np.fft.rfftfreq(length, float(dt_s))
    frf = FrequencyResponse(
        frequencies_hz=readonly(frequencies),
        H=readonly(H),
        output_names=_names(response_names, "response_names", "y", n_out),
        input_names=_names(excitation_names, "excitation_names", "u", n_in),
        output_units=_units(response_units, "response_units", n_out),
        input_units=_units(excitation_units, "excitation_units", n_in),
    )
    return EstimatedFrf(
        frf=frf,
        coherence=readonly(np.clip(multiple, 0.0, 1.0)),
        ordinary_coherence=readonly(np.clip(ordinary, 0.0, 1.0)),
        n_averages=n_avg,
        estimator=estimator,
        excitation_window=excitation_window or Window.rectangular(),
        response_window=response_window or Window.rectangular(),
        segment_samples=length,
        dt_s=float(dt_s),
    )


def _segment_length(segment_samples: int | None, shortest: int) -> int:
    if segment_samples is None:
        return shortest
    if isinstance(segment_samples, bool) or not isinstance(segment_samples, int | np.integer):
        raise ValidationError(f"segment_samples: expected an integer, got {segment_samples!r}")
    if not 2 <= int(segment_samples) <= shortest:
        raise ValidationError(
            f"segment_samples: expected 2 to {shortest} (the shortest record), "
            f"got {segment_samples}"
        )
    return int(segment_samples)


def _segment_spectra(
    signal: FloatArray, length: int, step: int, window: FloatArray, remove_mean: bool
) -> ComplexArray:
    """Spectra of the windowed segments of one record, shape (n_segments, n_f, n_channels)."""
    import scipy.fft

    starts = range(0, signal.shape[0] - length + 1, step)
    segments = np.stack([signal[s : s + length] for s in starts])
    if remove_mean:
        segments = segments - segments.mean(axis=1, keepdims=True)
    result: ComplexArray = scipy.fft.rfft(segments * window[np.newaxis, :, np.newaxis], axis=1)
    return result


def _solve_right(A: ComplexArray, B: ComplexArray, what: str) -> ComplexArray:
    """Solve ``A B^-1`` for stacks (n_f, m, q) and (n_f, q, q), refusing singular ``B``."""
    try:
        # A B^-1 = (B^-H A^H)^H
        solved = np.linalg.solve(np.conj(np.swapaxes(B, 1, 2)), np.conj(np.swapaxes(A, 1, 2)))
    except np.linalg.LinAlgError:
        raise ValidationError(
            f"{what} is singular at some frequency: average more records or segments than "
            "there are inputs, with uncorrelated excitations"
        ) from None
    result: ComplexArray = np.conj(np.swapaxes(solved, 1, 2))
    return result


def _estimate(
    estimator: FrfEstimator,
    Gxx: ComplexArray,
    Gyx: ComplexArray,
    Gyy_diag: FloatArray,
    Gyy: ComplexArray | None,
) -> tuple[ComplexArray, FloatArray]:
    n_in = Gyx.shape[2]
    if n_in == 1:
        gxx = np.real(Gxx[:, 0, 0])[:, np.newaxis]
        with np.errstate(divide="ignore", invalid="ignore"):
            H1 = Gyx[:, :, 0] / gxx
            multiple = np.nan_to_num(np.abs(Gyx[:, :, 0]) ** 2 / (gxx * Gyy_diag), nan=0.0)
    else:
        H1 = _solve_right(Gyx, Gxx, "the input cross-spectral matrix Gxx")
        with np.errstate(divide="ignore", invalid="ignore"):
            explained = np.real(np.einsum("foi,foi->fo", H1, Gyx.conj()))
            multiple = np.nan_to_num(explained / Gyy_diag, nan=0.0)
    if estimator is FrfEstimator.H1:
        H = H1 if n_in > 1 else H1[:, :, np.newaxis]
    elif estimator is FrfEstimator.H2:
        H = _h2(Gyx, Gyy_diag, Gyy)
    else:
        H = _hv(Gxx, Gyx, Gyy_diag)
    return np.asarray(H, dtype=complex), np.asarray(multiple, dtype=float)


def _h2(Gyx: ComplexArray, Gyy_diag: FloatArray, Gyy: ComplexArray | None) -> ComplexArray:
    _, n_out, n_in = Gyx.shape
    if n_in == 1:
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = Gyy_diag / np.conj(Gyx[:, :, 0])
        H: ComplexArray = np.asarray(ratio, dtype=complex)[:, :, np.newaxis]
        return H
    if n_out != n_in or Gyy is None:
        raise ValidationError(
            f"estimator: H2 with {n_in} inputs needs as many outputs ({n_in}), got {n_out}; "
            "use H1 or Hv, or estimate one input at a time"
        )
    Gxy = np.conj(np.swapaxes(Gyx, 1, 2))
    return _solve_right(Gyy, Gxy, "the cross-spectral matrix Gxy")


def _hv(Gxx: ComplexArray, Gyx: ComplexArray, Gyy_diag: FloatArray) -> ComplexArray:
    n_f, n_out, n_in = Gyx.shape
    H = np.empty((n_f, n_out, n_in), dtype=complex)
    if n_in == 1:  # closed form, equal noise ratio k = 1
        gxx = np.real(Gxx[:, 0, 0])[:, np.newaxis]
        gyx = Gyx[:, :, 0]
        d = Gyy_diag - gxx
        root = np.sqrt(d**2 + 4.0 * np.abs(gyx) ** 2)
        with np.errstate(divide="ignore", invalid="ignore"):
            # (d + r) / (2 conj(Gyx)) = 2 Gyx / (r - d): the form without cancellation
            H[:, :, 0] = np.where(
                d >= 0.0, (d + root) / (2.0 * np.conj(gyx)), 2.0 * gyx / (root - d)
            )
        return H
    C = np.zeros((n_f, n_in + 1, n_in + 1), dtype=complex)
    C[:, :n_in, :n_in] = Gxx
    for i in range(n_out):
        C[:, n_in, :n_in] = Gyx[:, i, :]
        C[:, :n_in, n_in] = np.conj(Gyx[:, i, :])
        C[:, n_in, n_in] = Gyy_diag[:, i]
        _, vectors = np.linalg.eigh(C)
        v = vectors[:, :, 0]  # eigenvalues ascending: the smallest
        with np.errstate(divide="ignore", invalid="ignore"):
            H[:, i, :] = -np.conj(v[:, :n_in]) / np.conj(v[:, n_in : n_in + 1])
    return H


def _names(value: Sequence[str] | None, name: str, prefix: str, count: int) -> tuple[str, ...]:
    if value is None:
        return tuple(f"{prefix}{k}" for k in range(count))
    return as_labels(value, name, length=count)


def _units(value: Sequence[str] | None, name: str, count: int) -> tuple[str, ...]:
    if value is None:
        return ("",) * count
    units = tuple(str(u) for u in value)
    if len(units) != count:
        raise ValidationError(f"{name}: expected {count} units, got {len(units)}")
    return units
