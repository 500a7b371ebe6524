"""Identify the 3-DOF chain's wing-forces -> fuselage model from noisy data (run: python examples/identify_3dof.py)."""

import numpy as np

from fusevib.analysis.state_space import structural_state_space
from fusevib.analysis.transient import Hold, discretize
from fusevib.identification import SubspaceID, compare, modal_parameters, refine, simulate_model
from fusevib.presets import thesis_3dof

rng = np.random.default_rng(0)
truth = discretize(
    structural_state_space(thesis_3dof().model, ["x1", "x3"], output_dofs=["x2"]), 1e-3, Hold.ZOH
)


def record(n_samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Random wing forces (N) and the fuselage displacement (m) with 1 % measurement noise."""
    forces = rng.standard_normal((n_samples, 2))
    z, _ = simulate_model(truth, forces)
    return forces, z + 0.01 * z.std() * rng.standard_normal(z.shape)


u, y = record(10000)
u_val, y_val = record(10000)
est = SubspaceID(order="auto").fit(u, y, dt=1e-3, input_names=["F1", "F3"], output_names=["z"])
print(
    f"order {est.order_} (the antisymmetric mode is invisible at the fuselage), horizon {est.horizon_}"
)
print("identified modes (Hz):", np.round(modal_parameters(est.model_).natural_frequencies_hz, 4))
print("validation fit (%):", compare(est.model_, u_val, y_val).fit_percent)

# A short horizon gives a biased start; prediction-error refinement removes the bias.
rough = SubspaceID(order=4, horizon=15).fit(u, y, dt=1e-3)
better = refine(rough.model_, u, y, x0=rough.x0_[0])
print(
    f"horizon 15: {compare(rough.model_, u_val, y_val).fit_percent['y1']:.2f} % -> refined "
    f"{compare(better.model, u_val, y_val).fit_percent['y1']:.2f} %"
)
