"""Time windows for FRF estimation: rectangular, Hann, and the force and exponential windows.

- **Rectangular** (no window): for transients that die out inside the record, or periodic
  signals with an integer number of periods per record.
- **Hann** (random excitation, Welch segments): ``scipy.signal.windows.hann`` in its periodic
  form (``sym=False``), the DFT-even window of spectral analysis.
- **Force** (impact tests, on the hammer's force): 1 over the first ``force_fraction`` of the
  record, 0 after it, which removes the noise of the force channel after the hit. scipy has no
  such window; it is written here (the definition of pyFRF's ``'Force:p'`` window:
  ``round-down(p N)`` ones).
- **Exponential** (impact tests, on the response): ``w[n] = exp(-n dt / tau)`` with ``tau``
  chosen so that the window falls to ``end_value`` at the last sample, ``tau = (N - 1) dt /
  -ln(end_value)``; ``scipy.signal.windows.exponential(N, center=0, tau=(N - 1) /
  -ln(end_value), sym=False)``. It forces a lightly damped response to decay inside the record
  (no leakage) at the price of **added damping**: multiplying ``exp(-sigma t)`` by
  ``exp(-t / tau)`` moves every pole by ``-1/tau`` (rad/s), so a mode of undamped frequency
  ``f_n`` (Hz) appears with damping ratio ``zeta + 1 / (2 pi f_n tau)`` (to first order in
  ``zeta``). :meth:`Window.added_damping_ratio` gives that term and
  :meth:`Window.corrected_damping_ratio` removes it exactly (in pole terms: the damped
  frequency is unchanged and the decay rate is reduced by ``1/tau``).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import ArrayInput, FloatArray


class WindowKind(enum.Enum):
    """The windows :class:`Window` provides."""

    RECTANGULAR = "rectangular"
    HANN = "hann"
    FORCE = "force"
    EXPONENTIAL = "exponential"


@dataclass(frozen=True)
class Window:
    """A time window, its parameters as fields.

    Attributes
    ----------
    kind : WindowKind
        Which window.
    force_fraction : float, default 0.01
        FORCE only: the part of the record (0 < fraction <= 1) the window keeps.
    end_value : float, default 0.01
        EXPONENTIAL only: the window's value at the last sample (0 < end_value < 1).
    """

    kind: WindowKind = WindowKind.RECTANGULAR
    force_fraction: float = 0.01
    end_value: float = 0.01

    def __post_init__(self) -> None:
        """Check the kind and the parameter it uses."""
        if not isinstance(self.kind, WindowKind):
            raise ValidationError(f"kind: expected a WindowKind, got {self.kind!r}")
        if self.kind is WindowKind.FORCE and not 0.0 < float(self.force_fraction) <= 1.0:
            raise ValidationError(
                f"force_fraction: expected a fraction of the record in (0, 1], "
                f"got {self.force_fraction!r}"
            )
        if self.kind is WindowKind.EXPONENTIAL and not 0.0 < float(self.end_value) < 1.0:
            raise ValidationError(
                f"end_value: expected the window's final value in (0, 1), got {self.end_value!r}"
            )

    @classmethod
    def rectangular(cls) -> Window:
        """Return no window (all ones)."""
        return cls(WindowKind.RECTANGULAR)

    @classmethod
    def hann(cls) -> Window:
        """Return the periodic Hann window, for random excitation."""
        return cls(WindowKind.HANN)

    @classmethod
    def force(cls, fraction: float = 0.01) -> Window:
        """Return the force window: ones over the first ``fraction`` of the record, then zeros."""
        return cls(WindowKind.FORCE, force_fraction=fraction)

    @classmethod
    def exponential(cls, end_value: float = 0.01) -> Window:
        """Return the exponential window, falling to ``end_value`` at the last sample."""
        return cls(WindowKind.EXPONENTIAL, end_value=end_value)

    def samples(self, n_samples: int) -> FloatArray:
        """Return the window's values for a record of ``n_samples`` samples.

        Parameters
        ----------
        n_samples : int
            Record (segment) length, at least 2.

        Returns
        -------
        ndarray, shape (n_samples,)
            The weights, dimensionless.
        """
        import scipy.signal

        n = int(n_samples)
        if n < 2:
            raise ValidationError(f"n_samples: expected at least 2 samples, got {n_samples!r}")
        if self.kind is WindowKind.RECTANGULAR:
            return np.ones(n)
        if self.kind is WindowKind.HANN:
            result: FloatArray = scipy.signal.windows.hann(n, sym=False)
            return result
        if self.kind is WindowKind.FORCE:
            w = np.zeros(n)
            w[: max(1, int(self.force_fraction * n))] = 1.0
            return w
        tau = (n - 1) / -math.log(self.end_value)
        decay: FloatArray = scipy.signal.windows.exponential(n, center=0.0, tau=tau, sym=False)
        return decay

    def time_constant_s(self, n_samples: int, dt_s: float) -> float:
        """Decay time ``tau`` (s) of the exponential window over a record; inf for others.

        Parameters
        ----------
        n_samples : int
            Record length.
        dt_s : float
            Sample interval (s).

        Returns
        -------
        float
            ``(n_samples - 1) dt / -ln(end_value)`` for EXPONENTIAL, else ``inf``.
        """
        if self.kind is not WindowKind.EXPONENTIAL:
            return math.inf
        if not dt_s > 0.0 or int(n_samples) < 2:
            raise ValidationError(
                f"dt_s, n_samples: expected dt_s > 0 and n_samples >= 2, got {dt_s!r}, "
                f"{n_samples!r}"
            )
        return (int(n_samples) - 1) * float(dt_s) / -math.log(self.end_value)

    def added_damping_ratio(
        self, natural_frequencies_hz: ArrayInput, n_samples: int, dt_s: float
    ) -> FloatArray:
        """Damping ratio the window adds to modes at these frequencies, ``1 / (omega_n tau)``.

        Parameters
        ----------
        natural_frequencies_hz : array_like, shape (n_modes,)
            Natural frequencies (Hz), > 0.
        n_samples : int
            Record length the window spans.
        dt_s : float
            Sample interval (s).

        Returns
        -------
        ndarray, shape (n_modes,)
            Zero for windows other than EXPONENTIAL.
        """
        f = np.asarray(natural_frequencies_hz, dtype=float)
        if np.any(f <= 0.0):
            raise ValidationError("natural_frequencies_hz: expected frequencies > 0 Hz")
        tau = self.time_constant_s(n_samples, dt_s)
        added: FloatArray = 1.0 / (2.0 * np.pi * f * tau)
        return added

    def corrected_damping_ratio(
        self,
        damping_ratios: ArrayInput,
        natural_frequencies_hz: ArrayInput,
        n_samples: int,
        dt_s: float,
    ) -> tuple[FloatArray, FloatArray]:
        """Remove the window's damping from modes identified on windowed records.

        The identified pole ``-zeta w + i w sqrt(1 - zeta^2)`` is moved by ``+1/tau`` on the
        real axis; the damped frequency stays.

        Parameters
        ----------
        damping_ratios : array_like, shape (n_modes,)
            Identified damping ratios.
        natural_frequencies_hz : array_like, shape (n_modes,)
            Identified undamped natural frequencies (Hz).
        n_samples : int
            Record length the window spans.
        dt_s : float
            Sample interval (s).

        Returns
        -------
        damping_ratios : ndarray, shape (n_modes,)
            Corrected damping ratios (negative if the window's damping exceeds the measured).
        natural_frequencies_hz : ndarray, shape (n_modes,)
            Corrected undamped natural frequencies (Hz).
        """
        zeta = np.asarray(damping_ratios, dtype=float)
        omega = 2.0 * np.pi * np.asarray(natural_frequencies_hz, dtype=float)
        tau = self.time_constant_s(n_samples, dt_s)
        sigma = zeta * omega - 1.0 / tau
        omega_d = omega * np.sqrt(np.clip(1.0 - zeta**2, 0.0, None))
        omega_n = np.hypot(sigma, omega_d)
        return sigma / omega_n, omega_n / (2.0 * np.pi)
