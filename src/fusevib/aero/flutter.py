"""Flutter and divergence of the aeroelastic wing by the p method: eigenvalues over a speed sweep.

At each airspeed ``V`` the eigenvalues ``lambda`` of the aeroelastic state matrix
(:meth:`~fusevib.aero.strip.AeroelasticWing.state_matrix`) are the exact roots of the
linear model (structure + apparent mass + rational Wagner lift): no iteration on the reduced
frequency is needed, unlike the k and p-k methods with Theodorsen's ``C(k)``.

**Tracking.** Each structural mode is followed from speed to speed: at the first speed it is
the root whose eigenvector's modal part is most that mode's (largest share of ``|eta_r|^2``);
afterwards each mode takes, by a one-to-one assignment, the root of the upper half-plane (or
the real axis) that minimises ``1 - MAC + |lambda - lambda_prev| / |lambda_prev|``, with the
MAC of the modal parts ``eta`` of the eigenvectors. A mode's frequency is ``Im lambda / 2 pi``
(Hz) and its damping ratio ``-Re lambda / |lambda|``.

**Flutter** is the first speed of the sweep, over all modes, where a tracked oscillatory mode's
damping ratio goes from positive to zero or below; the crossing is refined by bisection on
``V`` (the root nearest the one interpolated between the bracketing speeds, to
:data:`SPEED_RTOL`), and the flutter frequency is that root's. Modes whose damping stays at
round-off over the whole sweep (no structural damping and no aerodynamic load, e.g. in-plane
bending) cannot flutter and are not considered. **Divergence** is the first speed where a real
root becomes positive (a static instability: the aeroelastic stiffness loses its
definiteness), refined by bisection in the same way.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
import scipy.linalg
import scipy.optimize

from fusevib.core.exceptions import ValidationError
from fusevib.core.validation import ComplexArray, FloatArray, as_vector, readonly

#: Relative width of the speed bracket at which bisection stops.
SPEED_RTOL = 1e-6
#: A root is real when ``|Im lambda| <= REAL_RTOL |lambda|``.
REAL_RTOL = 1e-9
#: A mode whose damping ratio never exceeds this in magnitude over the sweep is inert.
INERT_DAMPING = 1e-9


class SweptModel(Protocol):
    """What a sweep needs: the state matrix at each airspeed, its first states modal.

    :class:`~fusevib.aero.strip.AeroelasticWing` is one; the flying aircraft's view of
    :mod:`fusevib.flight.flutter` another.
    """

    @property
    def n_modes(self) -> int:
        """The tracked structural modes: the first ``n_modes`` states are their coordinates."""
        ...

    @property
    def air_density(self) -> float:
        """kg/m^3."""
        ...

    def state_matrix(self, airspeed_m_s: float) -> FloatArray:
        """Return the state matrix (1/s) at ``airspeed_m_s`` (m/s)."""
        ...


@dataclass(frozen=True, eq=False)
class FlutterResult:
    """The V-g and V-f data of a speed sweep, and the flutter and divergence points.

    Attributes
    ----------
    speeds_m_s : ndarray, shape (n_speeds,)
        Airspeeds of the sweep (m/s), increasing.
    eigenvalues : ndarray of complex, shape (n_speeds, n_modes)
        The root tracked for each structural mode at each speed (1/s), ``Im >= 0``.
    air_density : float
        kg/m^3.
    flutter_speed_m_s, flutter_frequency_hz : float or None
        The first flutter point in the range (m/s, Hz); None when no mode flutters there.
    flutter_mode : int or None
        Index of the mode that flutters first (0 = lowest structural mode).
    divergence_speed_m_s : float or None
        The first divergence speed in the range (m/s); None when none there.
    """

    speeds_m_s: FloatArray
    eigenvalues: ComplexArray
    air_density: float
    flutter_speed_m_s: float | None
    flutter_frequency_hz: float | None
    flutter_mode: int | None
    divergence_speed_m_s: float | None

    @property
    def frequencies_hz(self) -> FloatArray:
        """Frequency of each tracked mode (Hz), shape (n_speeds, n_modes)."""
        return np.asarray(np.abs(self.eigenvalues.imag) / (2.0 * math.pi))

    @property
    def damping_ratios(self) -> FloatArray:
        """Damping ratio ``-Re lambda / |lambda|`` of each tracked mode (-), shape (n_speeds, n_modes)."""
        magnitude = np.abs(self.eigenvalues)
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.where(magnitude > 0.0, -self.eigenvalues.real / magnitude, 0.0)
        return np.asarray(ratio)

    def summary(self) -> dict[str, Any]:
        """Return the flutter and divergence points as a JSON-ready dict (None where none in range)."""
        return {
            "flutter_speed_m_s": self.flutter_speed_m_s,
            "flutter_frequency_hz": self.flutter_frequency_hz,
            "divergence_speed_m_s": self.divergence_speed_m_s,
        }


def _modal_parts(vectors: np.ndarray, n_modes: int) -> np.ndarray:
    parts = vectors[:n_modes]
    norms = np.linalg.norm(parts, axis=0)
    return np.asarray(parts / np.where(norms > 0.0, norms, 1.0))


def _roots(wing: SweptModel, speed: float) -> tuple[np.ndarray, np.ndarray]:
    """Upper-half-plane and real roots at ``speed``, with their normalised modal parts."""
    values, vectors = scipy.linalg.eig(wing.state_matrix(speed))
    keep = values.imag >= -REAL_RTOL * np.abs(values)
    return values[keep], _modal_parts(vectors[:, keep], wing.n_modes)


def _assign(
    previous: np.ndarray, previous_parts: np.ndarray, values: np.ndarray, parts: np.ndarray
) -> np.ndarray:
    """Index of the root that continues each previous one (a one-to-one assignment)."""
    mac = np.abs(previous_parts.conj().T @ parts) ** 2  # (n_modes, n_roots)
    scale = np.maximum(np.abs(previous), np.finfo(float).tiny)[:, None]
    cost = 1.0 - mac + np.abs(values[None, :] - previous[:, None]) / scale
    rows, cols = scipy.optimize.linear_sum_assignment(cost)
    chosen = np.empty(previous.shape[0], dtype=int)
    chosen[rows] = cols
    return chosen


def is_real_root(value: complex) -> bool:
    """Whether a root is real: ``|Im| <= REAL_RTOL |lambda|``."""
    return abs(value.imag) <= REAL_RTOL * abs(value) + 1e-300


def _bisect(low: float, high: float, unstable: Any) -> float:
    """Return the speed in ``[low, high]`` where ``unstable(V)`` turns True (False at ``low``)."""
    while high - low > SPEED_RTOL * high:
        middle = 0.5 * (low + high)
        if unstable(middle):
            high = middle
        else:
            low = middle
    return 0.5 * (low + high)


def flutter_sweep(
    wing: SweptModel, speeds_m_s: Any, *, diverged: Callable[[float], bool] | None = None
) -> FlutterResult:
    """Sweep the airspeed, track the modes, find flutter and divergence (see the module docstring).

    Parameters
    ----------
    wing : SweptModel
        The aeroelastic wing (:func:`~fusevib.aero.strip.aeroelastic_wing`), or any model with
        ``state_matrix(V)``, ``n_modes`` and ``air_density``.
    speeds_m_s : array_like, shape (n_speeds,)
        Airspeeds (m/s), positive and strictly increasing, at least two.
    diverged : callable, optional
        ``diverged(V)``: whether the model is statically divergent at ``V`` (m/s). Default:
        whether any real root of the state matrix is positive.

    Returns
    -------
    FlutterResult
    """
    speeds = np.array(as_vector(speeds_m_s, "speeds_m_s"), dtype=float)
    if speeds.size < 2 or not np.all(np.isfinite(speeds)) or speeds[0] <= 0.0:
        raise ValidationError(
            f"speeds_m_s: expected at least two positive airspeeds (m/s), got {speeds.size} "
            f"starting at {speeds[0] if speeds.size else 'none'}"
        )
    if np.any(np.diff(speeds) <= 0.0):
        raise ValidationError("speeds_m_s: expected strictly increasing airspeeds (m/s)")
    n = wing.n_modes
    if n < 1:
        raise ValidationError(f"wing: expected structural modes to track, got {n}")

    def any_positive_real(speed: float) -> bool:
        values = np.linalg.eigvals(wing.state_matrix(speed))
        return any(is_real_root(v) and v.real > 0.0 for v in values)

    tracked = np.zeros((speeds.size, n), dtype=complex)
    parts_at: list[np.ndarray] = []
    unstable_real = np.zeros(speeds.size, dtype=bool)
    for i, speed in enumerate(speeds):
        values, parts = _roots(wing, float(speed))
        unstable_real[i] = (
            any(is_real_root(v) and v.real > 0.0 for v in values)
            if diverged is None
            else diverged(float(speed))
        )
        if i == 0:
            share = np.abs(parts) ** 2  # (n_modes, n_roots): share of mode r in each root
            weight = np.array([0.0 if is_real_root(v) else 1.0 for v in values])[None, :]
            chosen = scipy.optimize.linear_sum_assignment(-(share * weight))[1]
        else:
            chosen = _assign(tracked[i - 1], parts_at[-1], values, parts)
        tracked[i] = values[chosen]
        parts_at.append(parts[:, chosen])
    zeta = -tracked.real / np.maximum(np.abs(tracked), np.finfo(float).tiny)
    flutter: tuple[float, float, int] | None = None
    for r in range(n):
        if np.max(np.abs(zeta[:, r])) <= INERT_DAMPING:
            continue
        for i in range(speeds.size - 1):
            a, b = tracked[i, r], tracked[i + 1, r]
            if zeta[i, r] > 0.0 >= zeta[i + 1, r] and not is_real_root(a) and not is_real_root(b):
                speed, root = _refine_flutter(wing, speeds[i], speeds[i + 1], a, b)
                if flutter is None or speed < flutter[0]:
                    flutter = (speed, abs(root.imag) / (2.0 * math.pi), r)
                break
    divergence = None
    hits = np.flatnonzero(unstable_real)
    if hits.size and not unstable_real[0]:  # divergent from the first speed: no crossing
        k = int(hits[0])
        test = any_positive_real if diverged is None else diverged
        divergence = _bisect(float(speeds[k - 1]), float(speeds[k]), test)
    return FlutterResult(
        speeds_m_s=readonly(speeds),
        eigenvalues=readonly(tracked),
        air_density=wing.air_density,
        flutter_speed_m_s=None if flutter is None else float(flutter[0]),
        flutter_frequency_hz=None if flutter is None else float(flutter[1]),
        flutter_mode=None if flutter is None else flutter[2],
        divergence_speed_m_s=divergence,
    )


def _refine_flutter(
    wing: SweptModel, low: float, high: float, root_low: complex, root_high: complex
) -> tuple[float, complex]:
    """Bisect the flutter crossing between two sweep speeds; the speed and its root."""

    def root_at(speed: float) -> complex:
        fraction = (speed - low) / (high - low)
        guess = root_low + fraction * (root_high - root_low)
        values = np.linalg.eigvals(wing.state_matrix(speed))
        values = values[[not is_real_root(v) and v.imag > 0.0 for v in values]]
        root = complex(values[int(np.argmin(np.abs(values - guess)))])
        return root

    speed = _bisect(float(low), float(high), lambda v: root_at(v).real >= 0.0)
    return speed, root_at(speed)
