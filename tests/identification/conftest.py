"""Known systems for identification tests, simulated independently of fusevib's simulator.

Truths come from construction (poles chosen by hand, then hidden by a random similarity
transform) or from the thesis 3-DOF chain's closed-form eigenvalues; data are simulated with
``scipy.signal.dlsim`` and discretised with ``scipy.signal.cont2discrete``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
import scipy.signal

from fusevib.analysis.state_space import structural_state_space
from fusevib.presets import thesis_3dof

DT_3DOF_S = 1e-3


@dataclass(frozen=True)
class System:
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    dt: float
    poles: np.ndarray  # true discrete poles (z-plane)

    def simulate(self, u: np.ndarray, x0: np.ndarray | None = None) -> np.ndarray:
        _, y, _ = scipy.signal.dlsim((self.A, self.B, self.C, self.D, self.dt), u, x0=x0)
        return np.asarray(y).reshape(u.shape[0], -1)


def noisy(y: np.ndarray, snr_db: float, rng: np.random.Generator) -> np.ndarray:
    """``y`` plus white noise ``snr_db`` below each channel's RMS."""
    rms = np.sqrt(np.mean(y**2, axis=0))
    return y + rng.standard_normal(y.shape) * rms * 10 ** (-snr_db / 20)


def three_dof(outputs: tuple[int, ...] = (1,), zeta: float = 0.05) -> System:
    """Thesis 3-DOF chain: forces on both wings (x1, x3) -> displacements ``outputs``, ZOH 1 kHz."""
    model = structural_state_space(thesis_3dof(damping_ratio=zeta).model, ["x1", "x3"])
    A, B, C, D, _ = scipy.signal.cont2discrete(
        (model.A, model.B, model.C[list(outputs)], model.D[list(outputs)]), DT_3DOF_S, "zoh"
    )
    return System(A, B, C, D, DT_3DOF_S, np.linalg.eigvals(A))


def random_modal_system(
    n_modes: int, n_inputs: int, n_outputs: int, rng: np.random.Generator
) -> System:
    """Stable, lightly damped (1-5 %) MIMO system with chosen poles and dense B, C (dt = 1 s)."""
    wn = np.sort(rng.uniform(0.1, 2.0, n_modes))
    zeta = rng.uniform(0.01, 0.05, n_modes)
    s = -zeta * wn + 1j * wn * np.sqrt(1 - zeta**2)
    z = np.exp(s)
    n = 2 * n_modes
    A_modal = np.zeros((n, n))
    for k, pole in enumerate(z):
        A_modal[2 * k : 2 * k + 2, 2 * k : 2 * k + 2] = [
            [pole.real, pole.imag],
            [-pole.imag, pole.real],
        ]
    T = rng.standard_normal((n, n))
    A = T @ A_modal @ np.linalg.inv(T)
    B = rng.standard_normal((n, n_inputs))
    C = rng.standard_normal((n_outputs, n))
    D = np.zeros((n_outputs, n_inputs))
    return System(A, B, C, D, 1.0, np.concatenate([z, np.conj(z)]))


def match_poles(estimated: np.ndarray, true: np.ndarray) -> float:
    """Largest distance from each true pole to its nearest estimated pole."""
    return float(max(np.min(np.abs(estimated - t)) for t in true))


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(1994)
