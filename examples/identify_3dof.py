"""Identify the 3-DOF chain's wing-forces -> fuselage model from noisy data.

Run: python examples/identify_3dof.py
"""

import numpy as np

import fusevib as fv

rng = np.random.default_rng(0)
system = fv.structural_state_space(fv.thesis_3dof().model, ["x1", "x3"], output_dofs=["x2"])
truth = fv.discretize(system, 1e-3, fv.Hold.ZOH)


def record(n_samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Random wing forces (N) and the fuselage displacement (m) with 1 % measurement noise."""
    forces = rng.standard_normal((n_samples, 2))
    z = fv.simulate(truth, forces).outputs.values
    return forces, z + 0.01 * z.std() * rng.standard_normal(z.shape)


u, y = record(10000)
u_val, y_val = record(10000)
est = fv.SubspaceID(order="auto").fit(u, y, dt=1e-3, input_names=["F1", "F3"], output_names=["z"])
print(
    f"order {est.order_} (the antisymmetric mode is invisible at the fuselage), horizon {est.horizon_}"
)
print("identified modes (Hz):", np.round(fv.modal_parameters(est.model_).natural_frequencies_hz, 4))
print("validation fit (%):", fv.compare(est.model_, u_val, y_val).fit_percent)

# A short horizon gives a biased start; prediction-error refinement removes the bias.
rough = fv.SubspaceID(order=4, horizon=15).fit(u, y, dt=1e-3)
better = fv.refine(rough.model_, u, y, x0=rough.x0_[0])
print(
    f"horizon 15: {fv.compare(rough.model_, u_val, y_val).fit_percent['y1']:.2f} % -> refined "
    f"{fv.compare(better.model, u_val, y_val).fit_percent['y1']:.2f} %"
)
