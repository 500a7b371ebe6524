"""Loads: deterministic forces (step, sine) applied at named DOFs."""

from fusevib.loads.deterministic import PointLoads, SineLoad, StepLoad

__all__ = ["PointLoads", "SineLoad", "StepLoad"]
