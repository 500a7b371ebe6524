"""The preset type: a model with its input DOFs and load cases."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from fusevib.core.exceptions import ValidationError
from fusevib.core.structural import StructuralModel
from fusevib.loads.deterministic import DeterministicLoad


@dataclass(frozen=True, eq=False)
class Preset:
    """A built-in structural model with its input DOFs and named load cases.

    Attributes
    ----------
    name : str
        Registry name, e.g. ``"thesis-3dof"``.
    description : str
        One line on what it is and where it comes from.
    model : StructuralModel
        The structure.
    input_dofs : tuple of str
        DOFs where the load cases apply forces; the inputs of its state space.
    loads : mapping of str to StepLoad or SineLoad
        Named load cases (``"step"``, ``"sine"``, ...).
    """

    name: str
    description: str
    model: StructuralModel
    input_dofs: tuple[str, ...]
    loads: Mapping[str, DeterministicLoad]

    def load(self, name: str) -> DeterministicLoad:
        """Return the load case called ``name``."""
        if name not in self.loads:
            raise ValidationError(
                f"load: unknown load case {name!r} for preset {self.name!r}; expected one of: "
                f"{', '.join(self.loads)}"
            )
        return self.loads[name]
