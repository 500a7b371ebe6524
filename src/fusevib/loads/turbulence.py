"""Atmospheric turbulence: Dryden and von Karman models of MIL-F-8785C (and MIL-HDBK-1797).

Low-altitude model (altitude h from 10 ft to 1000 ft, i.e. 3.048 m to 304.8 m), h in ft inside
the formulas:

- scale lengths (ft): ``L_w = h``, ``L_u = L_v = h / (0.177 + 0.000823 h)^1.2``
  (MIL-HDBK-1797 writes ``L_w = h / 2`` and ``L_v = L_u / 2`` and doubles them back inside its
  spectra: at low altitude the two specifications give the same turbulence);
- intensities: ``sigma_w = 0.1 W20``, ``sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4``
  with ``W20`` the wind speed at 20 ft: 15 kt (light), 30 kt (moderate), 45 kt (severe).

One-sided spectra in angular frequency ``omega`` (rad/s) at airspeed ``V`` (m/s), with
``int_0^inf Phi(omega) d omega = sigma^2``:

- Dryden:
  - ``Phi_u = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u omega / V)^2)``;
  - ``Phi_v = sigma_v^2 (L_v / (pi V)) (1 + 3 (L_v omega / V)^2) / (1 + (L_v omega / V)^2)^2``;
  - ``Phi_w`` is ``Phi_v`` with ``L_w``, ``sigma_w``.
- von Karman: ``a = 1.339``;
  - ``Phi_u = sigma_u^2 (2 L_u / (pi V)) / (1 + (a L_u omega / V)^2)^(5/6)``;
  - ``Phi_v = sigma_v^2 (L_v / (pi V)) (1 + 8/3 (a L_v omega / V)^2) / (1 + (a L_v omega / V)^2)^(11/6)``;
  - ``Phi_w`` is ``Phi_v`` with ``L_w``, ``sigma_w``.
- rotational (both models, wing span ``b``):
  - ``Phi_p = sigma_w^2 0.8 / (V L_w) (pi L_w / (4 b))^(1/3) / (1 + (4 b omega / (pi V))^2)``;
  - ``q = (s / V) / (1 + 4 b s / (pi V)) w`` and ``r = -(s / V) / (1 + 3 b s / (pi V)) v``:
    q is correlated with w and r with v, as the specification requires.

Generation: each component is the output of a forming filter driven by its own unit white
noise (u, v, w, p: four channels; q and r reuse w's and v's). The Dryden filters are exact.
The von Karman spectra are irrational; their filters are rational fits of the dimensionless
spectrum (8 poles, 7 zeros, fitted once over five decades of ``L omega / V`` to a few
hundredths of a dB, then scaled to the exact variance). The continuous filters are sampled
exactly: ``x[k+1] = expm(A dt) x[k] + w[k]`` with ``w`` Gaussian of the covariance
``int_0^dt expm(A t) B B^T expm(A^T t) dt = P - Phi P Phi^T`` (``P`` the stationary
covariance), starting from the stationary distribution, so the samples have the continuous
process's autocovariance at every lag for any ``dt``.
"""

from __future__ import annotations

import enum
import functools
import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from fusevib.core.exceptions import ValidationError
from fusevib.core.memory import check_memory
from fusevib.core.recursion import linear_scan
from fusevib.core.signals import TimeSignals
from fusevib.core.validation import ArrayInput, FloatArray, as_scalar, as_vector

FT = 0.3048  # m per ft
KT = 1852.0 / 3600.0  # m/s per knot
VON_KARMAN_A = 1.339
LOW_ALTITUDE_MIN_M = 10 * FT
LOW_ALTITUDE_MAX_M = 1000 * FT
COMPONENTS = ("u", "v", "w", "p", "q", "r")
UNITS = ("m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s")


class Severity(enum.Enum):
    """Turbulence severity by the wind speed at 20 ft (MIL-F-8785C)."""

    LIGHT = "light"
    MODERATE = "moderate"
    SEVERE = "severe"

    @property
    def wind_speed_20ft_m_s(self) -> float:
        """W20 (m/s): 15, 30, 45 kt."""
        return {"light": 15.0, "moderate": 30.0, "severe": 45.0}[self.value] * KT


class SpectrumModel(enum.Enum):
    """Shape of the turbulence spectra."""

    DRYDEN = "dryden"
    VON_KARMAN = "vonkarman"


class Specification(enum.Enum):
    """Which document's conventions (identical turbulence at low altitude)."""

    MIL_F_8785C = "mil-f-8785c"
    MIL_HDBK_1797 = "mil-hdbk-1797"


@dataclass(frozen=True)
class TurbulenceField:
    """Turbulence intensities and scale lengths at one flight condition.

    Attributes
    ----------
    sigma_u, sigma_v, sigma_w : float
        Intensities (m/s).
    length_u, length_v, length_w : float
        Scale lengths (m) in the MIL-F-8785C convention (the spectra's ``L``).
    airspeed_m_s : float
    wingspan_m : float
    model : SpectrumModel
    """

    sigma_u: float
    sigma_v: float
    sigma_w: float
    length_u: float
    length_v: float
    length_w: float
    airspeed_m_s: float
    wingspan_m: float
    model: SpectrumModel

    @property
    def sigma_p(self) -> float:
        """Standard deviation of the roll rate p (rad/s): the integral of ``Phi_p``."""
        V, L, b = self.airspeed_m_s, self.length_w, self.wingspan_m
        t_p = 4.0 * b / (math.pi * V)
        level = self.sigma_w**2 * 0.8 / (V * L) * (math.pi * L / (4.0 * b)) ** (1.0 / 3.0)
        return math.sqrt(level * math.pi / (2.0 * t_p))


def low_altitude_field(
    altitude_m: float,
    airspeed_m_s: float,
    severity: Severity,
    *,
    wingspan_m: float,
    model: SpectrumModel = SpectrumModel.DRYDEN,
    specification: Specification = Specification.MIL_F_8785C,
) -> TurbulenceField:
    """Low-altitude turbulence at one flight condition (module docstring for the formulas).

    Parameters
    ----------
    altitude_m : float
        Height above ground, 3.048 m to 304.8 m (10 ft to 1000 ft).
    airspeed_m_s : float
        True airspeed (m/s), positive.
    severity : Severity
        Light, moderate or severe (sets W20).
    wingspan_m : float
        Wing span ``b`` (m) for the rotational components.
    model : SpectrumModel
        Dryden or von Karman spectra.
    specification : Specification
        Conventions only; the returned lengths are always the spectra's ``L`` of MIL-F-8785C.
    """
    h_m = as_scalar(altitude_m, "altitude", positive=True, unit="m")
    if not LOW_ALTITUDE_MIN_M <= h_m <= LOW_ALTITUDE_MAX_M:
        raise ValidationError(
            f"altitude: expected {LOW_ALTITUDE_MIN_M:.3f} m to {LOW_ALTITUDE_MAX_M:.1f} m "
            f"(10 ft to 1000 ft, the low-altitude model), got {h_m} m"
        )
    V = as_scalar(airspeed_m_s, "airspeed", positive=True, unit="m/s")
    b = as_scalar(wingspan_m, "wingspan", positive=True, unit="m")
    severity, model, specification = (
        Severity(severity),
        SpectrumModel(model),
        Specification(specification),
    )
    h = h_m / FT
    factor = 0.177 + 0.000823 * h
    length_u_ft = h / factor**1.2
    if specification is Specification.MIL_HDBK_1797:
        # 1797 states L_w = h/2, L_v = L_u/2 and uses 2 L in its spectra: same turbulence.
        lengths_ft = (length_u_ft, 2.0 * (length_u_ft / 2.0), 2.0 * (h / 2.0))
    else:
        lengths_ft = (length_u_ft, length_u_ft, h)
    sigma_w = 0.1 * severity.wind_speed_20ft_m_s
    sigma_uv = sigma_w / factor**0.4
    return TurbulenceField(
        sigma_u=sigma_uv,
        sigma_v=sigma_uv,
        sigma_w=sigma_w,
        length_u=lengths_ft[0] * FT,
        length_v=lengths_ft[1] * FT,
        length_w=lengths_ft[2] * FT,
        airspeed_m_s=V,
        wingspan_m=b,
        model=model,
    )


# --------------------------------------------------------------------------- spectra
def _shape_u(x: FloatArray, model: SpectrumModel) -> FloatArray:
    """``|G(ix)|^2`` of the unit-variance longitudinal filter, ``x = L omega / V``."""
    if model is SpectrumModel.DRYDEN:
        return 2.0 / (1.0 + x**2)
    result: FloatArray = 2.0 / (1.0 + (VON_KARMAN_A * x) ** 2) ** (5.0 / 6.0)
    return result


def _shape_v(x: FloatArray, model: SpectrumModel) -> FloatArray:
    """``|G(ix)|^2`` of the unit-variance lateral/vertical filter."""
    if model is SpectrumModel.DRYDEN:
        return (1.0 + 3.0 * x**2) / (1.0 + x**2) ** 2
    ax2 = (VON_KARMAN_A * x) ** 2
    result: FloatArray = (1.0 + 8.0 / 3.0 * ax2) / (1.0 + ax2) ** (11.0 / 6.0)
    return result


def spectrum(field: TurbulenceField, component: str, frequency_hz: FloatArray) -> FloatArray:
    """Analytic one-sided PSD of a component per Hz: ((m/s)^2 or (rad/s)^2) / Hz.

    ``Phi_Hz(f) = 2 pi Phi(omega = 2 pi f)``, so that ``int_0^inf Phi_Hz df = sigma^2``.
    """
    f = np.asarray(frequency_hz, dtype=float)
    omega = 2.0 * math.pi * f
    V, b = field.airspeed_m_s, field.wingspan_m
    translational = {
        "u": (field.sigma_u, field.length_u, _shape_u),
        "v": (field.sigma_v, field.length_v, _shape_v),
        "w": (field.sigma_w, field.length_w, _shape_v),
    }
    if component in translational:
        sigma, L, shape = translational[component]
        T = L / V
        # |H|^2 = pi Phi and H = sigma sqrt(T) G(T s):  Phi = sigma^2 T |G|^2 / pi.
        per_rad: FloatArray = sigma**2 * T * shape(T * omega, field.model) / math.pi
    elif component == "p":
        t_p = 4.0 * b / (math.pi * V)
        level = field.sigma_w**2 * 0.8 / (V * field.length_w)
        per_rad = (
            level
            * (math.pi * field.length_w / (4.0 * b)) ** (1.0 / 3.0)
            / (1.0 + (t_p * omega) ** 2)
        )
    elif component == "q":
        t_q = 4.0 * b / (math.pi * V)
        per_rad = (
            (omega / V) ** 2 / (1.0 + (t_q * omega) ** 2) * spectrum(field, "w", f) / (2 * math.pi)
        )
    elif component == "r":
        t_r = 3.0 * b / (math.pi * V)
        per_rad = (
            (omega / V) ** 2 / (1.0 + (t_r * omega) ** 2) * spectrum(field, "v", f) / (2 * math.pi)
        )
    else:
        raise ValidationError(
            f"component: expected one of {', '.join(COMPONENTS)}, got {component!r}"
        )
    result: FloatArray = 2.0 * math.pi * per_rad
    return result


# ------------------------------------------------------------------ forming filters
@functools.cache
def _von_karman_filter(kind: str) -> tuple[np.ndarray, np.ndarray, float]:
    """Poles, zeros and gain of a rational fit of the von Karman shape ``kind`` ('u' or 'v').

    ``G(s) = k prod(1 + s / z_i) / prod(1 + s / p_i)`` with 8 real poles and 7 real zeros,
    minimum phase and stable, fitted in dB over ``x = 1e-3 .. 1e5`` (least squares), then
    scaled to unit variance. Deterministic: fixed initial guess, no random start.
    """
    import scipy.optimize

    shape = _shape_u if kind == "u" else _shape_v
    x = np.logspace(-3, 5, 600)
    target = 10.0 * np.log10(shape(x, SpectrumModel.VON_KARMAN))
    n_poles = 8
    start = np.concatenate(
        [np.linspace(-0.3, 4.7, n_poles), np.linspace(0.0, 4.4, n_poles - 1), [0.0]]
    )

    def model_db(theta: np.ndarray) -> np.ndarray:
        poles = 10.0 ** theta[:n_poles]
        zeros = 10.0 ** theta[n_poles : 2 * n_poles - 1]
        k2 = 10.0 ** theta[-1]
        num = np.sum(np.log10(1.0 + (x[:, None] / zeros) ** 2), axis=1)
        den = np.sum(np.log10(1.0 + (x[:, None] / poles) ** 2), axis=1)
        db: np.ndarray = 10.0 * (np.log10(k2) + num - den)
        return db

    def misfit(theta: np.ndarray) -> np.ndarray:
        return model_db(theta) - target

    fit = scipy.optimize.least_squares(misfit, start, method="lm")
    poles = 10.0 ** fit.x[:n_poles]
    zeros = 10.0 ** fit.x[n_poles : 2 * n_poles - 1]
    gain = math.sqrt(10.0 ** fit.x[-1])
    # Exact unit variance: scale by the rational model's own variance (Lyapunov).
    A, B, C = _zpk_states(poles, zeros, gain)
    P = scipy.linalg.solve_continuous_lyapunov(A, -B @ B.T)
    variance = float((C @ P @ C.T).item())
    return poles, zeros, gain / math.sqrt(variance)


def _zpk_states(
    poles: np.ndarray, zeros: np.ndarray, gain: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Build a cascade realisation of ``k prod(1 + s/z) / prod(1 + s/p)`` (one state per pole)."""
    n = poles.size
    A = np.zeros((n, n))
    B = np.zeros((n, 1))
    # Section i: x_i' = p_i (u_i - x_i), y_i = x_i + (u_i - x_i) p_i / z_i ... built as
    # lead-lag stages (1 + s/z)/(1 + s/p) followed by a final 1/(1 + s/p).
    # Stage output y = (p/z) u + (1 - p/z) x with x' = p (u - x).
    input_row = np.zeros(n + 1)  # expresses the current stage input in terms of [states, u]
    input_row[n] = gain
    for i in range(n):
        p = poles[i]
        A[i, :] += p * (-np.eye(n)[i] + input_row[:n])
        B[i, 0] += p * input_row[n]
        if i < zeros.size:
            ratio = p / zeros[i]
            output = ratio * input_row.copy()
            output[i] += 1.0 - ratio
            input_row = output
        else:
            input_row = np.zeros(n + 1)
            input_row[i] = 1.0
    C = input_row[:n][None, :]
    return A, B, C


def _unit_filter(shape: str, model: SpectrumModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Dimensionless unit-variance filter ``G(s~)`` (states, input, output), ``s~ = s L / V``."""
    if model is SpectrumModel.DRYDEN:
        if shape == "u":  # sqrt(2) / (1 + s)
            return np.array([[-1.0]]), np.array([[1.0]]), np.array([[math.sqrt(2.0)]])
        # (1 + sqrt(3) s) / (1 + s)^2: x1' = -x1 + x2, x2' = -x2 + n, y = x1 + sqrt(3) x1'
        A = np.array([[-1.0, 1.0], [0.0, -1.0]])
        B = np.array([[0.0], [1.0]])
        C = np.array([[1.0 - math.sqrt(3.0), math.sqrt(3.0)]])
        return A, B, C
    poles, zeros, gain = _von_karman_filter(shape)
    return _zpk_states(poles, zeros, gain)


def forming_filter(field: TurbulenceField) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Continuous state space ``x' = A x + B n``, ``[u, v, w, p, q, r] = C x``.

    ``n`` is 4 independent unit white noises (u, v, w, p); q is driven through w, r through v.
    """
    V, b = field.airspeed_m_s, field.wingspan_m
    blocks = []
    for shape, sigma, L in (
        ("u", field.sigma_u, field.length_u),
        ("v", field.sigma_v, field.length_v),
        ("v", field.sigma_w, field.length_w),
    ):
        a, bb, c = _unit_filter(shape, field.model)
        T = L / V
        # H = sigma sqrt(T) G(T s), realised as (A/T, B/sqrt(T), sigma C): the states keep the
        # unit filter's stationary covariance whatever T is, so a flight condition that
        # changes over time changes the turbulence without a jump in its states.
        blocks.append((a / T, bb / math.sqrt(T), sigma * c))
    t_p = 4.0 * b / (math.pi * V)
    # Unit-variance first-order state, scaled by sigma_p at the output.
    blocks.append(
        (np.array([[-1.0 / t_p]]), np.array([[math.sqrt(2.0 / t_p)]]), np.array([[field.sigma_p]]))
    )
    n = sum(blk[0].shape[0] for blk in blocks) + 2  # + q and r filter states
    A = np.zeros((n, n))
    B = np.zeros((n, 4))
    C = np.zeros((6, n))
    offset = 0
    spans = []
    for channel, (a, bb, c) in enumerate(blocks):
        k = a.shape[0]
        A[offset : offset + k, offset : offset + k] = a
        B[offset : offset + k, channel] = bb[:, 0]
        C[channel, offset : offset + k] = c[0]
        spans.append((offset, k))
        offset += k
    # q = (s/V)/(1 + t_q s) w: z' = (w - z)/t_q, q = (w - z)/(V t_q); r likewise from v, negated.
    for row, source, t_f, sign in (
        (4, 2, 4.0 * b / (math.pi * V), 1.0),
        (5, 1, 3.0 * b / (math.pi * V), -1.0),
    ):
        z = offset
        A[z, :] += C[source] / t_f
        A[z, z] -= 1.0 / t_f
        C[row, :] = sign * C[source] / (V * t_f)
        C[row, z] -= sign / (V * t_f)
        offset += 1
    return A, B, C


def _discretise(A: np.ndarray, B: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact sampling of ``x' = A x + B n`` (unit white noise): ``Phi`` and the noise covariance.

    ``Q = int_0^dt expm(A t) B B^T expm(A^T t) dt = P - Phi P Phi^T`` with ``P`` the stationary
    covariance (``A P + P A^T + B B^T = 0``); unlike Van Loan's block exponential this stays
    finite for stiff filters (fast von Karman poles) at large ``dt``.
    """
    Phi = scipy.linalg.expm(A * dt)
    P = scipy.linalg.solve_continuous_lyapunov(A, -B @ B.T)
    Q = P - Phi @ P @ Phi.T
    return Phi, 0.5 * (Q + Q.T)


def generate(field: TurbulenceField, *, duration_s: float, dt: float, seed: int) -> TimeSignals:
    """Generate a seeded realisation of the six turbulence components at one flight condition.

    Parameters
    ----------
    field : TurbulenceField
        Flight condition (:func:`low_altitude_field`).
    duration_s : float
        Length (s).
    dt : float
        Sample time (s); any value (the sampling is exact).
    seed : int
        Seed of ``numpy.random.default_rng``.

    Returns
    -------
    TimeSignals
        Channels ``u, v, w`` (m/s, body axes: forward, right, down) and ``p, q, r`` (rad/s).
    """
    T = as_scalar(duration_s, "duration", positive=True, unit="s")
    step = as_scalar(dt, "dt", positive=True, unit="s")
    if step > T:
        raise ValidationError(f"dt: expected at most the duration ({T} s), got {step} s")
    n_samples = math.floor(T / step + 1e-9) + 1
    _check_samples(n_samples, [field], f"dt: {n_samples} samples of {T:g} s")
    return _simulate([field], np.zeros(n_samples, dtype=int), step, seed)


def generate_profile(
    altitude_m: ArrayInput,
    airspeed_m_s: ArrayInput,
    severity: Severity,
    *,
    dt: float,
    seed: int,
    wingspan_m: float,
    model: SpectrumModel = SpectrumModel.DRYDEN,
    specification: Specification = Specification.MIL_F_8785C,
) -> TimeSignals:
    """Turbulence along a flight whose altitude and airspeed vary over time.

    The flight condition is held over runs of samples in which altitude and airspeed stay
    within 0.1 % (quantised on a logarithmic grid), and the exactly sampled filter of each run
    continues from the states the previous run left: the states are normalised so that their
    stationary statistics do not depend on the condition, and the turbulence follows the
    changing scale lengths and intensities without jumps.

    Parameters
    ----------
    altitude_m, airspeed_m_s : array_like, shape (n_samples,)
        Height above ground (m) and true airspeed (m/s) at each sample.
    severity : Severity
        Light, moderate or severe.
    dt : float
        Sample time (s).
    seed : int
        Seed of ``numpy.random.default_rng``.
    wingspan_m : float
        Wing span (m).
    model, specification
        As :func:`low_altitude_field`.
    """
    h = np.array(as_vector(altitude_m, "altitude"), dtype=float)
    V = np.array(as_vector(airspeed_m_s, "airspeed", length=h.size), dtype=float)
    step = as_scalar(dt, "dt", positive=True, unit="s")
    if np.any(V <= 0.0):
        raise ValidationError("airspeed: expected positive airspeeds (m/s)")
    if np.any(h <= 0.0):
        raise ValidationError("altitude: expected positive altitudes (m)")
    grid = np.round(np.log(np.column_stack([h, V])) / math.log(1.001)).astype(int)
    change = np.concatenate([[True], np.any(np.diff(grid, axis=0) != 0, axis=1)])
    run_index = np.cumsum(change) - 1
    starts = np.flatnonzero(change)
    fields = [
        low_altitude_field(
            float(h[i]),
            float(V[i]),
            severity,
            wingspan_m=wingspan_m,
            model=model,
            specification=specification,
        )
        for i in starts
    ]
    return _simulate(fields, run_index, step, seed)


#: Arrays of (n_samples, n_states) alive at once while a record is drawn: the normal draws,
#: the noise and the states.
_STATE_ARRAYS = 3


def _check_samples(n_samples: int, fields: list[TurbulenceField], what: str) -> None:
    """Refuse a record whose arrays would not fit the memory budget, before drawing it."""
    n_states = max(forming_filter(field)[0].shape[0] for field in fields)
    per_sample = 8.0 * (_STATE_ARRAYS * n_states + len(COMPONENTS) + 2)
    check_memory(n_samples * per_sample, what, advice="a larger dt or a shorter duration")


def _simulate(
    fields: list[TurbulenceField], run_index: np.ndarray, dt: float, seed: int
) -> TimeSignals:
    """Run the exactly sampled forming filters, one flight condition per run of samples."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValidationError(f"seed: expected a non-negative integer, got {seed!r}")
    rng = np.random.default_rng(seed)
    n_samples = run_index.size
    outputs = np.empty((n_samples, len(COMPONENTS)))
    state: np.ndarray | None = None
    bounds = np.flatnonzero(np.diff(run_index)) + 1
    for run, (first, last) in enumerate(
        zip(np.concatenate([[0], bounds]), np.concatenate([bounds, [n_samples]]), strict=True)
    ):
        A, B, C = forming_filter(fields[run])
        Phi, Q = _discretise(A, B, dt)
        if state is None:
            stationary = scipy.linalg.solve_continuous_lyapunov(A, -B @ B.T)
            state = _gaussian(stationary, rng, 1)[0]
        noise = _gaussian(Q, rng, last - first)
        states = linear_scan(Phi, noise, state)
        outputs[first:last] = states @ C.T
        state = Phi @ states[-1] + noise[-1]
    time = dt * np.arange(n_samples, dtype=float)
    return TimeSignals(time=time, values=outputs, names=COMPONENTS, units=UNITS)


def _gaussian(covariance: np.ndarray, rng: np.random.Generator, count: int) -> np.ndarray:
    """``count`` draws of N(0, covariance) (covariance may be singular)."""
    values, vectors = np.linalg.eigh(0.5 * (covariance + covariance.T))
    root = vectors * np.sqrt(np.clip(values, 0.0, None))
    draws: np.ndarray = rng.standard_normal((count, covariance.shape[0])) @ root.T
    return draws
