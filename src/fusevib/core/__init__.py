"""Plain data types shared by every stage, their validation helpers and the exceptions."""

from fusevib.core.exceptions import (
    DimensionError,
    FusevibError,
    ModelError,
    StageError,
    ValidationError,
)
from fusevib.core.signals import TimeSignals
from fusevib.core.statespace import StateSpaceModel
from fusevib.core.structural import StructuralModel

__all__ = [
    "DimensionError",
    "FusevibError",
    "ModelError",
    "StageError",
    "StateSpaceModel",
    "StructuralModel",
    "TimeSignals",
    "ValidationError",
]
