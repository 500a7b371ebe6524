"""The thesis's 3-DOF wing-fuselage-wing model in a few lines (run: python examples/thesis_3dof.py)."""

import numpy as np

from fusevib.analysis.frequency import frf_modal
from fusevib.analysis.modal import modal_analysis
from fusevib.analysis.state_space import structural_state_space
from fusevib.analysis.superposition import closed_form_response
from fusevib.analysis.transient import Hold, simulate
from fusevib.presets import thesis_3dof

preset = thesis_3dof()
modal = modal_analysis(preset.model)
print("natural frequencies (Hz):", np.round(modal.natural_frequencies_hz, 4))

# Step load: -5 N on wing 1, -10 N on wing 2, 5 s from rest.
t = np.linspace(0.0, 5.0, 10001)
load = preset.load("step")
exact = closed_form_response(preset.model, load, t)
system = structural_state_space(preset.model, preset.input_dofs)
discrete = simulate(system, load.sample(t), dt=t[1] - t[0], hold=Hold.ZOH)
gap = np.max(np.abs(exact.values - discrete.outputs.values))
print(
    f"fuselage steady state: {exact.channel('x2')[-1] * 1e3:.5f} mm (closed form vs state space: {gap:.2e} m)"
)

# Fuselage receptance at 0 Hz equals the static flexibility K^-1.
frf = frf_modal(modal, preset.input_dofs, [0.0])
print("x2/F_x1 at 0 Hz (m/N):", frf.pair("x2", "F_x1")[0].real)
