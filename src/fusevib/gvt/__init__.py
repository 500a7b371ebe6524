"""Ground vibration testing: FRF estimation, modal parameters, MAC and model updating."""

from fusevib.gvt.modeset import ModeSet, dof_label, mac, parse_dof_label

__all__ = ["ModeSet", "dof_label", "mac", "parse_dof_label"]
