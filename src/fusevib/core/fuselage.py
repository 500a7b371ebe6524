"""The fuselage's six degrees of freedom: the one place they are named.

The fuselage is a rigid body; its motion is that of its reference point (the centre, the
origin of the aircraft axes: x forward, y right, z up): three translations (m) and three
rotations (rad). Records and predictors name them by :attr:`FuselageDOF.value` (``"z"``,
``"rx"``); in the finite-element model they are the DOFs of node ``F``
(:attr:`FuselageDOF.fe_label`: ``"F.uz"``, ``"F.rx"``).
"""

from __future__ import annotations

import enum


class FuselageDOF(enum.Enum):
    """A degree of freedom of the fuselage's reference point."""

    X = "x"
    Y = "y"
    Z = "z"
    RX = "rx"
    RY = "ry"
    RZ = "rz"

    @property
    def unit(self) -> str:
        """SI unit: ``"m"`` for a translation, ``"rad"`` for a rotation."""
        return "rad" if self.value.startswith("r") else "m"

    @property
    def fe_label(self) -> str:
        """Its DOF label in the finite-element model (``"F.ux"`` .. ``"F.rz"``)."""
        return f"F.{self.value}" if self.value.startswith("r") else f"F.u{self.value}"

    @property
    def motion(self) -> str:
        """What the motion is called: fore-aft, side, heave, roll, pitch, yaw."""
        return _MOTIONS[self]


_MOTIONS = {
    FuselageDOF.X: "fore-aft",
    FuselageDOF.Y: "side",
    FuselageDOF.Z: "heave",
    FuselageDOF.RX: "roll",
    FuselageDOF.RY: "pitch",
    FuselageDOF.RZ: "yaw",
}

#: Names of the six DOFs in records and predictors, in order.
FUSELAGE_DOFS: tuple[str, ...] = tuple(dof.value for dof in FuselageDOF)
#: Their units (m, m, m, rad, rad, rad).
FUSELAGE_UNITS: tuple[str, ...] = tuple(dof.unit for dof in FuselageDOF)
#: Their labels in the finite-element model (``F.ux`` .. ``F.rz``).
FUSELAGE_FE_LABELS: tuple[str, ...] = tuple(dof.fe_label for dof in FuselageDOF)
