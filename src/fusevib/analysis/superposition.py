"""Modal superposition with the Duhamel integral, in exact closed form for step and sine loads.

With mass-normalised modes ``X`` (``X^T M X = I``) and classical damping, ``q = X eta`` turns
``M q'' + C q' + K q = F w(t)`` into uncoupled modal equations (thesis Eqs. 2.11-2.16)::

    eta_r'' + 2 zeta_r omega_r eta_r' + omega_r^2 eta_r = Q_r w(t),   Q = X^T F

whose Duhamel integral ``eta_r(t) = 1/omega_dr int_0^t Q_r w(tau) e^{-zeta omega (t - tau)}
sin omega_dr (t - tau) dtau`` is evaluated here in closed form (``sigma = zeta omega``,
``omega_d = omega sqrt(1 - zeta^2)``):

* step, ``w = 1``::

    eta = Q / omega^2 [1 - e^{-sigma t} (cos omega_d t + sigma / omega_d sin omega_d t)]

* sine, ``w = sin(Omega t)``: the steady state
  ``Q / D [(omega^2 - Omega^2) sin Omega t - 2 zeta omega Omega cos Omega t]``,
  ``D = (omega^2 - Omega^2)^2 + (2 zeta omega Omega)^2``, plus the free decay that makes the
  total start from rest. The thesis's Eqs. 2.22-2.23 instead multiply the step response by
  ``sin(10 t)``, which is not the Duhamel integral of a sine (see ``docs/thesis-errata.md``).

Rigid-body modes (``omega_r = 0``, undamped) integrate twice: ``Q t^2 / 2`` for a step and
``Q / Omega (t - sin(Omega t) / Omega)`` for a sine. Initial displacements and velocities add
the free response ``e^{-sigma t}[eta0 cos omega_d t + (v0 + sigma eta0) / omega_d sin omega_d t]``.
"""

from __future__ import annotations

import numpy as np

from fusevib.analysis.modal import ModalResult, modal_analysis
from fusevib.core.exceptions import ModelError, ValidationError
from fusevib.core.signals import TimeSignals
from fusevib.core.structural import StructuralModel, dense
from fusevib.core.validation import ArrayInput, FloatArray, as_vector
from fusevib.loads.deterministic import DeterministicLoad, SineLoad, StepLoad

#: Relative distance to exact undamped resonance below which the resonant limit is used.
RESONANCE_RTOL = 1e-12


def _free_response(
    t: FloatArray, omega: float, sigma: float, omega_d: float, eta0: float, v0: float
) -> FloatArray:
    if omega == 0.0:
        return eta0 + v0 * t
    decay = np.exp(-sigma * t)
    return decay * (
        eta0 * np.cos(omega_d * t) + (v0 + sigma * eta0) / omega_d * np.sin(omega_d * t)
    )


def _step_mode(t: FloatArray, Q: float, omega: float, sigma: float, omega_d: float) -> FloatArray:
    if omega == 0.0:
        return 0.5 * Q * t**2
    return Q / omega**2 * (1.0 - _free_response(t, omega, sigma, omega_d, 1.0, 0.0))


def _sine_mode(
    t: FloatArray, Q: float, Omega: float, omega: float, sigma: float, omega_d: float
) -> FloatArray:
    if omega == 0.0:
        return Q / Omega * (t - np.sin(Omega * t) / Omega)
    detuning = omega**2 - Omega**2
    two_zeta_omega_Omega = 2.0 * sigma * Omega
    denominator = detuning**2 + two_zeta_omega_Omega**2
    if denominator <= (RESONANCE_RTOL * omega**2) ** 2:
        # Undamped, exactly at resonance: the amplitude grows linearly.
        return Q / (2.0 * omega**2) * (np.sin(omega * t) - omega * t * np.cos(omega * t))
    steady = (
        Q / denominator * (detuning * np.sin(Omega * t) - two_zeta_omega_Omega * np.cos(Omega * t))
    )
    eta_p0 = -Q * two_zeta_omega_Omega / denominator
    v_p0 = Q * detuning * Omega / denominator
    return steady + _free_response(t, omega, sigma, omega_d, -eta_p0, -v_p0)


def modal_coordinates(
    modal: ModalResult,
    load: DeterministicLoad,
    time: ArrayInput,
    *,
    eta0: ArrayInput | None = None,
    v0: ArrayInput | None = None,
) -> FloatArray:
    """Closed-form modal coordinates ``eta(t)``, shape (n_samples, n_modes).

    Parameters
    ----------
    modal : ModalResult
        Classically damped modal model (all modes of the structure).
    load : StepLoad or SineLoad
        The load; its DOFs must be in ``modal.dof_labels``.
    time : array_like, shape (n_samples,)
        Times (s), ``t >= 0``.
    eta0, v0 : array_like, shape (n_modes,), optional
        Initial modal displacements and velocities (default rest).
    """
    if not modal.classically_damped:
        raise ModelError(
            "model: closed-form modal superposition needs classical (proportional) damping; "
            "this model's X^T C X is not diagonal; use fusevib.analysis.transient.simulate"
        )
    t = as_vector(time, "time")
    if np.any(t < 0.0):
        raise ValidationError(f"time: expected t >= 0 s, got min(time) = {t.min()}")
    n_modes = modal.n_modes
    eta_init = np.zeros(n_modes) if eta0 is None else as_vector(eta0, "eta0", length=n_modes)
    v_init = np.zeros(n_modes) if v0 is None else as_vector(v0, "v0", length=n_modes)
    Q = modal.mode_shapes.T @ load.forces.force_vector(modal.dof_labels)
    eta = np.empty((t.shape[0], n_modes))
    for r in range(n_modes):
        omega = float(modal.natural_frequencies_rad_s[r])
        sigma = 0.5 * float(modal.modal_damping[r])
        omega_d = float(modal.damped_frequencies_rad_s[r])
        if omega == 0.0 and sigma != 0.0:
            raise ModelError(
                f"model: rigid-body mode {r + 1} is damped; its closed form is not implemented, "
                "use fusevib.analysis.transient.simulate"
            )
        if isinstance(load, StepLoad):
            forced = _step_mode(t, float(Q[r]), omega, sigma, omega_d)
        elif isinstance(load, SineLoad):
            forced = _sine_mode(t, float(Q[r]), load.angular_frequency, omega, sigma, omega_d)
        else:
            raise ValidationError(
                f"load: expected a StepLoad or SineLoad, got {type(load).__name__}"
            )
        eta[:, r] = forced + _free_response(
            t, omega, sigma, omega_d, float(eta_init[r]), float(v_init[r])
        )
    return eta


def closed_form_response(
    model: StructuralModel,
    load: DeterministicLoad,
    time: ArrayInput,
    *,
    initial_displacement: ArrayInput | None = None,
    initial_velocity: ArrayInput | None = None,
) -> TimeSignals:
    """Displacements ``q(t) = X eta(t)`` by exact modal superposition.

    Parameters
    ----------
    model : StructuralModel
        Classically damped structure (modal or Rayleigh damping, or proportional dashpots).
    load : StepLoad or SineLoad
        Forces (N) at named DOFs.
    time : array_like, shape (n_samples,)
        Times (s), ``t >= 0``.
    initial_displacement, initial_velocity : array_like, shape (n_dof,), optional
        ``q(0)`` (m or rad) and ``q'(0)`` (m/s or rad/s); rest by default.

    Returns
    -------
    TimeSignals
        Displacement of every DOF, shape (n_samples, n_dof), channels ``model.dof_labels``.
    """
    modal = modal_analysis(model)
    X = modal.mode_shapes
    MX = dense(model.M) @ X
    n = model.n_dof
    q0 = (
        np.zeros(n)
        if initial_displacement is None
        else as_vector(initial_displacement, "initial_displacement", length=n)
    )
    qd0 = (
        np.zeros(n)
        if initial_velocity is None
        else as_vector(initial_velocity, "initial_velocity", length=n)
    )
    # eta = X^T M q, the inverse of q = X eta for mass-normalised modes.
    eta = modal_coordinates(modal, load, time, eta0=MX.T @ q0, v0=MX.T @ qd0)
    return TimeSignals(
        time=as_vector(time, "time"),
        values=eta @ X.T,
        names=model.dof_labels,
        units=model.dof_units,
    )
