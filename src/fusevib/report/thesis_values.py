"""Numbers printed in the thesis, for side-by-side comparison (literature values, as printed).

R. Thomas, "Prediction of aircraft fuselage vibration", M.S. thesis, University of North
Dakota, May 2015, Chapter 2. Rounded as printed; the equation or table is named on each.
"""

from __future__ import annotations

import numpy as np

# Table 3: theoretical natural frequencies (Hz) and the ANSYS modal analysis (Hz).
TABLE_3_THEORETICAL_HZ = (5.49, 18.55, 19.09)
TABLE_3_ANSYS_HZ = (5.4841, 18.704, 19.233)

# Eq. 2.7 mode shapes as printed (unnormalised, [x1, x2, x3]); the x2/x1 ratios are wrong.
EQ_2_7_MODE_SHAPES = ((1.0, 1.0, 1.0), (1.0, 0.0, -1.0), (1.0, -0.4, 1.0))

# Mass-normalised modes printed after Eq. 2.18, one row per *mode* (transposed w.r.t. fusevib).
MASS_NORMALISED_ROWS_ARE_MODES = (
    (0.1237, 0.3064, 0.1236),
    (0.4997, 0.0, -0.5003),
    (0.4843, -0.0782, 0.4847),
)

# Eq. 2.5: det(K - w M) with w standing for omega^2, highest power first.
EQ_2_5_COEFFICIENTS = (-40.0, 1166796.0, -9155651998.5, 9330513554565.0)

# Generalised forces Q = X^T F after Eq. 2.15 (N kg^-1/2).
Q_STEP = (-1.854, 2.504, -7.268)
Q_SINE_AMPLITUDE = (-1.236, 0.003, -4.845)

# Step response, Eqs. 2.19-2.21: the constant (steady-state) terms (m).
STEP_STEADY_STATE_M = (-3.449e-4, -4.3671e-4, -5.2889e-4)
# Decay rates (1/s) and damped frequencies (rad/s) appearing in Eqs. 2.19-2.21.
STEP_DECAY_RATES = (1.7271, 5.8275, 5.9984)
STEP_DAMPED_FREQUENCIES = (34.499, 116.5511, 119.8178)

# Eq. 2.23: amplitude of its fuselage sine response once the exponentials have decayed (m).
EQ_2_23_STEADY_AMPLITUDE_M = 3.1751e-4 - 2.6325e-7


def eq_2_20_fuselage_step(t: np.ndarray) -> np.ndarray:
    """Evaluate the thesis's closed-form fuselage step response, Eq. 2.20, as printed (m)."""
    return (
        np.exp(-1.7271 * t) * (4.762e-4 * np.cos(34.499 * t) + 2.384e-5 * np.sin(34.499 * t))
        - np.exp(-5.9984 * t)
        * (3.9493e-5 * np.cos(119.8178 * t) + 1.9771e-6 * np.sin(119.8178 * t))
        - 4.3671e-4
    )


def eq_2_23_fuselage_sine(t: np.ndarray) -> np.ndarray:
    """Evaluate the thesis's fuselage sine response, Eq. 2.23, as printed (m).

    It multiplies a step-like response by ``sin(10 t)``, which is not the Duhamel integral of
    a sine load; shown only to compare with the correct closed form.
    """
    s = np.sin(10.0 * t)
    return s * (
        np.exp(-1.7271 * t) * (3.1751e-4 * np.cos(34.499 * t) + 1.5895e-5 * np.sin(34.399 * t))
        - 3.1751e-4
    ) - s * (
        np.exp(-5.9984 * t) * (2.6325e-5 * np.cos(119.8178 * t) + 1.3719e-6 * np.sin(119.8178 * t))
        - 2.6325e-7
    )


# Section "System Identification State Space Model": MATLAB n4sid models from the wing
# displacements to the fuselage displacement (continuous time, as printed), and their fit.
EQ_2_27_A_STEP_MODEL = (
    (-34.91, -134.1, 6.721, 82.42),
    (21.82, 30.33, 7.237, 41.23),
    (202.5, -38.84, -1351.0, -2.524e4),
    (2.411, 1.877, 1410.0, -710.3),
)
EQ_2_28_A_SINE_MODEL = ((-28.57, -56.88), (47.23, 24.63))
IDENTIFIED_FIT_PERCENT = 99.5  # "fits of 99.5% in both cases"

# Eq. 2.31: the frequency-domain model (forces on both wings -> x1, x2, x3), A as printed.
EQ_2_31_A_FRF_MODEL = (
    (-3.185, -35.05, 0.4014, 0.3619, 0.01251, 0.03344),
    (33.39, -0.2711, -0.1433, -0.1273, -0.007432, -0.01493),
    (2.468, -7.582, -10.3, 101.6, -0.9093, 0.9107),
    (12.95, -14.22, -124.1, 0.2526, -1.205, -0.7821),
    (1.396, 7.185, 20.59, 22.06, -10.22, -94.12),
    (14.97, -22.26, -35.05, 2.095, 128.2, -0.02665),
)
